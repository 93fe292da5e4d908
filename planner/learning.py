"""The coactive learner: θ ← θ + α(Φ(ξ_H) − Φ(ξ_R)), path and velocity parts separately."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from planner.context import Context
from planner.exceptions import InvalidInputError
from planner.features import feature_counts
from planner.planning import as_inputs, plan
from planner.preprocess import validate_demonstration
from planner.trajectory import Trajectory
from planner.weights import Weights

# which weights one demonstration teaches: θ_HP alone, θ_HV alone, or both (``part`` of learn())
PARTS = ("path", "velocity", "both")
# α = 1: counts are normalised means (planner.features), so a unit step moves each weight by at
# most the demonstrated-minus-planned share of the path, the same order as the length weight.
ALPHA = 1.0


def coactive_update(
    weights: Weights,
    human_counts: Mapping[str, Any],
    robot_counts: Mapping[str, Any],
    alpha: float = ALPHA,
    part: str = "both",
) -> Weights:
    """One update step from two :func:`feature_counts` dicts (same feature set as ``weights``).

    Example:
        >>> w = Weights("paper")
        >>> still = {"near": [0] * 9, "far": [0] * 9}
        >>> h = {"path": {"height": 0.2, "obstacle_distance": 0.1, "obstacle_side": -0.5}, "velocity": still}
        >>> r = {"path": {"height": 0.6, "obstacle_distance": 0.1, "obstacle_side": 0.5}, "velocity": still}
        >>> coactive_update(w, h, r).to_dict()["path"]["obstacle_side"]
        -1.0
    """
    _check_part(part)
    _check_alpha(alpha)
    h = Weights.from_dict({**human_counts, "feature_set": weights.feature_set})
    r = Weights.from_dict({**robot_counts, "feature_set": weights.feature_set})
    path = weights.path + alpha * (h.path - r.path) if part in ("path", "both") else None
    velocity = weights.velocity + alpha * (h.velocity - r.velocity) if part in ("velocity", "both") else None
    return weights.replace(path=path, velocity=velocity)


def learn(
    context: Context,
    demonstration: Trajectory | Mapping[str, Any],
    weights: Weights | Mapping[str, Any] | None = None,
    part: str = "both",
    alpha: float = ALPHA,
    n_waypoints: int = 1,
) -> Weights:
    """One full learning step: validate the demonstration, plan with ``weights``, compare, update.

    ``part`` selects which weights the demonstration teaches: ``"path"`` (positions only),
    ``"velocity"`` (speeds where they were observed) or ``"both"``. The step is applied once, not
    iterated to exact feature matching (that over-fits the training scene). ``n_waypoints`` is
    the path model the robot plans with (see :func:`planner.plan`).
    """
    _check_part(part)
    _check_alpha(alpha)
    context, weights = as_inputs(context, weights)
    human = validate_demonstration(context, demonstration)
    robot = plan(context, weights, n_waypoints=n_waypoints).trajectory
    h = feature_counts(context, human, weights.feature_set)
    r = feature_counts(context, robot, weights.feature_set)
    return coactive_update(weights, h, r, alpha, part)


def _check_part(part: str) -> None:
    if part not in PARTS:
        raise InvalidInputError("part", f"must be one of {', '.join(PARTS)}, got {part!r}")


def _check_alpha(alpha: float) -> None:
    if isinstance(alpha, bool) or not (isinstance(alpha, (int, float)) and 0 < alpha <= 1):
        raise InvalidInputError("alpha", f"the learning rate must be in (0, 1], got {alpha!r}")


def weight_change(before: Weights, after: Weights) -> float:
    """‖θ_after − θ_before‖ over both parts (a convergence indicator for the session)."""
    return float(np.sqrt(np.sum((after.path - before.path) ** 2) + np.sum((after.velocity - before.velocity) ** 2)))
