"""Experiment 2 (predefined preferences): the paper's table of distance errors and spider plot.

Per participant: four ground-truth demonstrations per scenario of "pass on the close side, stay
far from the obstacle, keep high above the table" (as they interpret it); the learner is trained
once on the mean of the four in the training scenario (1 or 3); then per scenario the optimised
trajectory and two dummies (planner.reward.dummies: ``low`` breaks "high", ``far_side`` breaks "close
side") are compared with that scenario's ground-truth mean.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from app.domain.protocol import DUMMY_SOURCES, GROUND_TRUTH_PER_SCENARIO, SCENARIOS
from app.simulated_study.participants import SimulatedParticipant
from planner import Trajectory, Weights, feature_counts, learn, load_scenario, plan
from planner.reward import distance_error, dummy_trajectory
from planner.synthetic import mean_demonstration

# The paper's two dummies (the protocol's DUMMY_SOURCES), spelt as ``prefteach study --json`` has
# always spelt them: "dummy1", "dummy2" where the store and the export write "dummy-1", "dummy-2".
DUMMIES = {source.replace("-", ""): kind for source, kind in DUMMY_SOURCES.items()}
KINDS = ("optimized", *DUMMIES)
# Also reported: ours with exactly the paper's three path features (no height/clearance RBFs).
PAPER_KIND = "optimized_paper"
# And the learner side by side: our features with the paper's own update rule (learner="paper")
# instead of the default projected one (planner.learning.incremental).
PAPER_RULE_KIND = "optimized_paper_rule"
COMPARED = (PAPER_KIND, PAPER_RULE_KIND)
# The spider plot's axes: the three predefined path preferences, as the paper's features count them.
PREFERENCES = ("height", "obstacle_distance", "obstacle_side")


def preference_errors(context: Any, trajectory: Trajectory, reference: Trajectory) -> dict[str, float]:
    """|Φ_f(trajectory) − Φ_f(reference)| for each preference feature f (paper's feature set)."""
    a = feature_counts(context, trajectory, "paper")["path"]
    b = feature_counts(context, reference, "paper")["path"]
    return {f: abs(float(a[f]) - float(b[f])) for f in PREFERENCES}


def run_experiment2(participant: SimulatedParticipant) -> dict[str, Any]:
    """One participant's experiment 2: per scenario and trajectory kind, the errors and the paths.

    Returns ``{"training_scenario", "weights", "scenarios": {name: {kind: {"distance_error",
    "feature_errors", "trajectory"}, "ground_truth": trajectory}}}`` (trajectories as dicts).
    """
    rng = participant.rng("exp2")
    truth = {
        s: mean_demonstration(participant.predefined.ground_truth(load_scenario(s), GROUND_TRUTH_PER_SCENARIO, rng))
        for s in SCENARIOS
    }
    train = participant.training_scenario
    weights = learn(load_scenario(train), truth[train], Weights(), part="path")
    paper_weights = learn(load_scenario(train), truth[train], Weights("paper"), part="path")
    rule_weights = learn(load_scenario(train), truth[train], Weights(), part="path", learner="paper")
    scenarios: dict[str, Any] = {}
    for name in SCENARIOS:
        ctx = load_scenario(name)
        reference = truth[name]
        candidates = {
            "optimized": plan(ctx, weights).trajectory,
            PAPER_KIND: plan(ctx, paper_weights).trajectory,
            PAPER_RULE_KIND: plan(ctx, rule_weights).trajectory,
        }
        for label, kind in DUMMIES.items():
            candidates[label] = dummy_trajectory(ctx, kind, reference=reference)
        scenarios[name] = {
            label: {
                "distance_error": distance_error(ctx, traj, reference),
                "feature_errors": preference_errors(ctx, traj, reference),
                "trajectory": traj.to_dict(),
            }
            for label, traj in candidates.items()
        }
        scenarios[name]["ground_truth"] = reference.to_dict()
    return {
        "participant": participant.id,
        "training_scenario": train,
        "weights": weights.to_dict(),
        "scenarios": scenarios,
    }


def summarise_experiment2(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """The contract's table: per scenario and kind, mean [min, max] over participants; plus the
    spider data (mean feature-count error per preference) and the per-participant values."""
    table: dict[str, Any] = {}
    for name in SCENARIOS:
        row: dict[str, Any] = {}
        for kind in (*KINDS, *COMPARED):
            errors = np.array([run["scenarios"][name][kind]["distance_error"] for run in runs])
            feats = {
                f: float(np.mean([run["scenarios"][name][kind]["feature_errors"][f] for run in runs]))
                for f in PREFERENCES
            }
            row[kind] = {
                "mean": float(errors.mean()),
                "min": float(errors.min()),
                "max": float(errors.max()),
                "per_participant": errors.round(5).tolist(),
                "feature_errors": feats,
            }
        table[name] = row
    return table
