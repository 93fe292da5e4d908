"""Experiment 2's measures: the ground-truth mean, the trajectories shown, and their errors.

Per the paper (Sec. "Pre-Defined Preferences"): the ground truth of a scenario is the mean of the
participant's four demonstrations there; the model is trained on the mean of scenario 1 or 3; each
shown trajectory is scored by its distance error (mean distance of N = 80 arc-length samples to
the ground-truth mean, divided by the start–goal distance) and by its feature-count error per path
preference, |Φ(ξ) − Φ(ξ_GT)|, with the paper's three features (height, obstacle distance, side).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import planner
from app.domain.protocol import DUMMY_SOURCES, PRESENTED, presentation_order
from planner import Context, Trajectory, Weights
from planner.reward import distance_error, dummy_trajectory
from planner.synthetic import mean_demonstration

# feature-count errors use the paper's exact features: one axis per predefined preference
ERROR_FEATURE_SET = "paper"


@dataclass(frozen=True)
class Composed:
    """A trajectory about to be shown: its plan ``document`` (JSON), where it came from, and
    — in experiment 2 — its errors against the participant's ground truth.

    ``source`` is ``optimized``, ``dummy-1`` or ``dummy-2``; ``position`` is its 0-based place in
    the counterbalanced order; ``distance_error`` is the mean distance to the ground-truth mean
    over the start–goal distance (unitless); ``feature_errors`` are |Φ(ξ) − Φ(ξ_GT)| per path
    preference (feature counts, unitless).

    Example:
        >>> context, weights = planner.load_scenario("scenario-1"), Weights()
        >>> truth = planner.plan(context, weights).trajectory   # someone who wants exactly the plan
        >>> shown = [compose_shown(0, "scenario-1", k, context, weights, truth) for k in range(3)]
        >>> [(c.source, c.document["label"], round(c.distance_error, 2)) for c in shown]
        [('optimized', 'Trajectory 1 of 3', 0.0),
         ('dummy-1', 'Trajectory 2 of 3', 0.13),
         ('dummy-2', 'Trajectory 3 of 3', 0.19)]
    """

    source: str
    document: dict[str, Any]
    position: int | None = None
    distance_error: float | None = None
    feature_errors: dict[str, float] | None = None


def ground_truth_mean(demos: list[Trajectory]) -> Trajectory:
    """The ground truth: the mean of the demonstrations, each resampled to 80 equal arc-length steps."""
    return mean_demonstration(demos, n=80)


def scores(context: Context, trajectory: Trajectory, ground_truth: Trajectory) -> tuple[float, dict[str, float]]:
    """(normalised distance error, feature-count error per path preference) against the ground truth."""
    err = float(distance_error(context, trajectory, ground_truth))
    phi = planner.feature_counts(context, trajectory, ERROR_FEATURE_SET)["path"]
    phi_gt = planner.feature_counts(context, ground_truth, ERROR_FEATURE_SET)["path"]
    return err, {k: abs(float(phi[k]) - float(phi_gt[k])) for k in phi}


def train(context: Context, ground_truth: Trajectory, feature_set: str) -> Weights:
    """Experiment 2's model: untrained weights updated from the training scenario's mean, path only."""
    return planner.learn(context, ground_truth, Weights.default(feature_set), part="path")


def experiment2_training(ground_truths: dict[str, list[Trajectory]], train_on: str, feature_set: str) -> dict[str, Any]:
    """Ground-truth means per scenario and the model trained on ``train_on``'s mean, as keyword
    arguments of :func:`app.domain.records.store_training`."""
    means = {name: ground_truth_mean(demos) for name, demos in ground_truths.items()}
    contexts = {name: planner.load_scenario(name) for name in ground_truths}
    weights = train(contexts[train_on], means[train_on], feature_set)
    return {"means": means, "contexts": contexts, "train_on": train_on, "weights": weights}


def compose_plan(context: Context, weights: Weights, label: str) -> Composed:
    """The optimised plan for ``weights`` (experiment 1, familiarisation, free play)."""
    return Composed("optimized", {"label": label, **planner.plan(context, weights).to_dict()})


def compose_shown(
    number: int, scenario: str, position: int, context: Context, weights: Weights, ground_truth: Trajectory
) -> Composed:
    """Experiment 2's ``position``-th trajectory in the participant's counterbalanced order: the
    optimised plan or a dummy (``dummy-1`` low, ``dummy-2`` far side). The document is the same
    shape for all three (label and trajectory only) and dummies take the optimised plan's
    duration, so neither the UI nor the speed can give away which is which."""
    source = presentation_order(number, scenario)[position]
    traj = planner.plan(context, weights).trajectory
    if source != "optimized":
        traj = dummy_trajectory(context, DUMMY_SOURCES[source], reference=ground_truth, duration=traj.duration)
    err, feature_errors = scores(context, traj, ground_truth)
    doc = {"label": f"Trajectory {position + 1} of {len(PRESENTED)}", "trajectory": traj.to_dict()}
    return Composed(source, doc, position, err, feature_errors)
