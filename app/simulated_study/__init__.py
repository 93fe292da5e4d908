"""The paper's studies re-run with simulated participants: experiments 1 and 2, the comparison
with the DMP and PHI baselines, and the report (``prefteach study``)."""
