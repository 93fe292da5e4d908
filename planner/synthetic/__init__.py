"""Synthetic people: demonstrators the tests, the benchmarks and the simulated study teach with.

``PRESETS`` are via-point demonstrators (a preferred side, clearance, height and speeds); ``PEOPLE``
move like people do (submovements with tremor on an irregular sensor clock), so they differ from
the planner's own model family, including preferences the arm cannot fully follow.
"""

from planner.synthetic import demonstrators
from planner.synthetic.demonstrators import PEOPLE, PRESETS, Demonstrator, HumanDemonstrator, mean_demonstration

__all__ = ["PEOPLE", "PRESETS", "Demonstrator", "HumanDemonstrator", "demonstrators", "mean_demonstration"]
