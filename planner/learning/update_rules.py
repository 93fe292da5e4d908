"""The two update rules of the learner: the paper's coactive step and the projected one.

Paper (eq. 5):    θ ← θ + α(Φ_H − Φ_R)
Projected:        θ ← θ + α[(Φ* − Φ_R) + c·u],   u = Φ_H − Φ*,   c = clip(1 − θ·u / (α‖u‖²), 0, 1)

Φ_H are the demonstration's counts, Φ_R the plan's, Φ* those of the demonstration's projection onto
what the robot can fly (:func:`planner.learning.projection.attainable_counts`), all in the JSON shape of the
weights (:func:`planner.feature_counts`); α ∈ (0, 1] is the learning rate. The split
Φ_H − Φ_R = (Φ* − Φ_R) + u separates the gap the plan can close from the residual u it never can
(a clearance below the tool's, a height beyond the reach, a plateau the spline cannot hold). The
paper's rule adds u again with every correction, so those weights grow without bound until they
overrule the others. The projected rule adds the closable gap in full, and of u only what the
weights do not hold yet: c = 1 on untrained weights (the first step is exactly the paper's, so one
demonstration still shows how the person differs from the robot's own plan), c = 0 once θ holds one
step's worth of it (θ·u ≥ α‖u‖²). Path and velocity parts are treated separately, each with its own c.

Example:
    >>> from planner.reward.weights import Weights
    >>> still = {"near": [0] * 9, "far": [0] * 9}
    >>> def counts(side):
    ...     return {"path": {"height": 0.5, "obstacle_distance": 0.1, "obstacle_side": side}, "velocity": still}
    >>> w = Weights("paper")
    >>> for _ in range(5):   # the person shows side 1.0; the robot can reach 0.6 and already does
    ...     w = projected_update(w, counts(1.0), counts(0.6), counts(0.6))
    >>> round(w.to_dict()["path"]["obstacle_side"], 3)   # one step's worth of the residual, not five
    0.4
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from planner.arrays import FloatArray
from planner.exceptions import InvalidInputError
from planner.reward.features import path_layout
from planner.reward.weights import Weights

# which weights one demonstration teaches: θ_HP alone, θ_HV alone, or both (``part`` of learn())
PARTS = ("path", "velocity", "both")
# α = 1: counts are normalised means (planner.reward.features), so a unit step moves each weight by at
# most the demonstrated-minus-planned share of the path, the same order as the length weight.
ALPHA = 1.0
# The least weight (toward the side just demonstrated) the projected learner leaves on the side
# feature: ``passing_side`` (rbf set; φ ≈ ±1 at the pass, so the shown side wins by ≈ 2·SIDE_MARGIN,
# the reward of a 100 % shorter path) or ``obstacle_side`` (paper set). See :func:`hold_side`.
SIDE_MARGIN = 0.5


def coactive_update(
    weights: Weights,
    human_counts: Mapping[str, Any],
    robot_counts: Mapping[str, Any],
    alpha: float = ALPHA,
    part: str = "both",
) -> Weights:
    """The paper's step θ ← θ + α(Φ_H − Φ_R) from two :func:`feature_counts` dicts (same feature set as ``weights``).

    Example:
        >>> w = Weights("paper")
        >>> still = {"near": [0] * 9, "far": [0] * 9}
        >>> h = {"path": {"height": 0.2, "obstacle_distance": 0.1, "obstacle_side": -0.5}, "velocity": still}
        >>> r = {"path": {"height": 0.6, "obstacle_distance": 0.1, "obstacle_side": 0.5}, "velocity": still}
        >>> coactive_update(w, h, r).to_dict()["path"]["obstacle_side"]
        -1.0
    """
    check_part(part)
    check_alpha(alpha)
    h, r = (_as_weights(weights, doc) for doc in (human_counts, robot_counts))
    return _step(weights, h.path - r.path, h.velocity - r.velocity, alpha, part)


def projected_update(
    weights: Weights,
    human_counts: Mapping[str, Any],
    attainable_counts: Mapping[str, Any],
    robot_counts: Mapping[str, Any],
    alpha: float = ALPHA,
    part: str = "both",
) -> Weights:
    """The projected step (module doc) from Φ_H, Φ* and Φ_R as :func:`feature_counts` dicts."""
    check_part(part)
    check_alpha(alpha)
    h, star, r = (_as_weights(weights, doc) for doc in (human_counts, attainable_counts, robot_counts))
    path = star.path - r.path + _unheld(weights.path, h.path - star.path, alpha)
    velocity = star.velocity - r.velocity + _unheld(weights.velocity, h.velocity - star.velocity, alpha)
    return _step(weights, path, velocity, alpha, part)


def hold_side(weights: Weights, side: str, margin: float = SIDE_MARGIN) -> Weights:
    """θ_s ← σ·max(σ·θ_s, margin), σ = +1 for the ``"close"`` side, −1 for ``"far"`` (φ_s > 0 is close).

    The plan is an argmax: a side the robot already takes gives Φ_H − Φ_R ≈ 0 on the side feature,
    so the weights would hold nothing of it and a small change elsewhere tips the plan to the other
    side, in the training scene or a new one. Coactive learning with a margin (as max-margin
    planning, Ratliff et al. 2006, asks the demonstration to beat every alternative by one) keeps
    the side the person just passed on ahead by ``margin`` on its own feature; a person who switches
    sides moves it with the next demonstration.

    Example:
        >>> w = hold_side(Weights("paper"), "far")
        >>> w.to_dict()["path"]["obstacle_side"]
        -0.5
    """
    if side not in ("close", "far"):
        raise InvalidInputError("side", f"must be 'close' or 'far', got {side!r}")
    names = [name for name, _ in path_layout(weights.feature_set)]
    index = _offset(weights.feature_set, "passing_side" if "passing_side" in names else "obstacle_side")
    sign = 1.0 if side == "close" else -1.0
    path = weights.path.copy()
    path[index] = sign * max(sign * float(path[index]), margin)
    return weights.replace(path=path)


def _offset(feature_set: str, feature: str) -> int:
    i = 0
    for name, n in path_layout(feature_set):
        if name == feature:
            return i
        i += n
    raise InvalidInputError("feature", f"{feature!r} is not a path feature of the {feature_set!r} set")


def _unheld(theta: FloatArray, residual: FloatArray, alpha: float) -> FloatArray:
    """c·u: the share of the residual u that θ does not hold yet (c = clip(1 − θ·u / (α‖u‖²), 0, 1))."""
    size = float(np.sum(residual * residual))
    if size < 1e-12:  # nothing the robot cannot do: nothing to hold
        return np.zeros_like(residual)
    held = float(np.sum(theta * residual)) / (alpha * size)
    out: FloatArray = float(np.clip(1.0 - held, 0.0, 1.0)) * residual
    return out


def _step(weights: Weights, path: FloatArray, velocity: FloatArray, alpha: float, part: str) -> Weights:
    new_path = weights.path + alpha * path if part in ("path", "both") else None
    new_velocity = weights.velocity + alpha * velocity if part in ("velocity", "both") else None
    return weights.replace(path=new_path, velocity=new_velocity)


def _as_weights(weights: Weights, counts: Mapping[str, Any]) -> Weights:
    return Weights.from_dict({**counts, "feature_set": weights.feature_set})


def check_part(part: str) -> None:
    """Refuse a ``part`` that is not one of :data:`PARTS` (InvalidInputError naming ``part``)."""
    if part not in PARTS:
        raise InvalidInputError("part", f"must be one of {', '.join(PARTS)}, got {part!r}")


def check_alpha(alpha: float) -> None:
    """Refuse a learning rate outside (0, 1] (InvalidInputError naming ``alpha``)."""
    if isinstance(alpha, bool) or not (isinstance(alpha, (int, float)) and 0 < alpha <= 1):
        raise InvalidInputError("alpha", f"the learning rate must be in (0, 1], got {alpha!r}")
