"""Learning from a demonstration: θ ← θ + α(Φ(ξ_H) − Φ(ξ_R)), path and velocity parts separately.

Two learners (``learner`` of :func:`learn`, ``--learner`` of ``prefteach learn``):

- ``"paper"``: the paper's eq. (5) exactly, once per demonstration
  (:func:`planner.learning.update_rules.coactive_update`, Φ_H the demonstration's own counts).
- ``"belief"``: the posterior mean of a :class:`planner.learning.belief.Belief` started from the
  demonstration, at the projected learner's scale; it learns one demonstration on untrained weights
  (a belief, not weights, carries what further evidence needs: keep a ``Belief`` for that).
- ``"projected"`` (default, :mod:`planner.learning.projected_learner`): the same step taken against what the
  robot can fly of the demonstration, its projection onto the feasible plans
  (:mod:`planner.learning.projection`). The residual the robot can never close (a clearance below what the
  carried tool allows, a height outside the gripper-down reach, a plateau the spline cannot hold) is
  counted once instead of with every correction, the demonstrated side is held by a margin, and
  each step is safeguarded so the plan never moves away from what the person just showed.

With the paper's rule, a person who keeps correcting with a preference the robot cannot fully
follow makes the unattainable weights grow until they overrule the side: the plan flips after a few
corrections (planner.bench.corrections measures it). Neither learner needs a count of past corrections,
and the weights' JSON shape is the same for both.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from planner.exceptions import InvalidInputError
from planner.learning.belief import Belief
from planner.learning.preprocess import validate_demonstration
from planner.learning.projected_learner import projected_learn
from planner.learning.update_rules import ALPHA, PARTS, check_alpha, check_part, coactive_update
from planner.model.context import Context
from planner.model.trajectory import Trajectory
from planner.optimise.plan_memory import remembered_plan
from planner.optimise.planning import as_inputs
from planner.reward.features import feature_counts
from planner.reward.weights import Weights

__all__ = [
    "ALPHA",
    "DEFAULT_LEARNER",
    "LEARNERS",
    "PARTS",
    "coactive_update",
    "learn",
    "remembered_plan",
    "weight_change",
]

# what stands for the human in the update (module doc); "projected" unless asked for the paper's
LEARNERS = ("projected", "paper", "belief")
DEFAULT_LEARNER = "projected"


def learn(
    context: Context,
    demonstration: Trajectory | Mapping[str, Any],
    weights: Weights | Mapping[str, Any] | None = None,
    part: str = "both",
    alpha: float = ALPHA,
    n_waypoints: int = 1,
    learner: str = DEFAULT_LEARNER,
) -> Weights:
    """Learn from one demonstration: validate it, plan with ``weights``, compare, update.

    ``part`` selects which weights the demonstration teaches: ``"path"`` (positions only),
    ``"velocity"`` (speeds where they were observed) or ``"both"``. ``n_waypoints`` is the path
    model the robot plans with (see :func:`planner.plan`). ``learner``: ``"projected"`` (default),
    ``"paper"`` or ``"belief"`` (module doc); the paper's step is applied once, not iterated to exact feature
    matching (its unattainable residual would grow the weights without bound). Anything else
    raises :class:`planner.InvalidInputError` naming ``learner``.

    Example:
        >>> import numpy as np
        >>> from planner import load_scenario
        >>> from planner.synthetic.demonstrators import PEOPLE
        >>> ctx = load_scenario("scenario-1")
        >>> demo = PEOPLE["tight-far-mid"].demonstrate(ctx, np.random.default_rng(0))
        >>> learn(ctx, demo).to_dict()["path"]["passing_side"] < 0   # learned: the far side
        True
        >>> learn(ctx, demo, learner="coactive")
        Traceback (most recent call last):
        ...
        planner.exceptions.InvalidInputError: learner: must be one of projected, paper, belief, got 'coactive'
    """
    check_part(part)
    check_alpha(alpha)
    check_learner(learner)
    context, weights = as_inputs(context, weights)
    human = validate_demonstration(context, demonstration)
    if learner == "projected":
        return projected_learn(context, human, weights, part, alpha, n_waypoints)
    if learner == "belief":
        if np.any(weights.path) or np.any(weights.velocity):
            raise InvalidInputError(
                "weights", "the 'belief' learner starts from untrained weights; keep a Belief to add more evidence"
            )
        return Belief.from_demonstration(context, demonstration, part, weights.feature_set).weights()
    robot = remembered_plan(context, weights, n_waypoints).trajectory
    h = feature_counts(context, human, weights.feature_set)
    r = feature_counts(context, robot, weights.feature_set)
    return coactive_update(weights, h, r, alpha, part)


def check_learner(learner: str) -> None:
    """Refuse a learner that is not one of :data:`LEARNERS` (InvalidInputError naming ``learner``)."""
    if not isinstance(learner, str) or learner not in LEARNERS:
        raise InvalidInputError("learner", f"must be one of {', '.join(LEARNERS)}, got {learner!r}")


def weight_change(before: Weights, after: Weights) -> float:
    """‖θ_after − θ_before‖ over both parts (a convergence indicator for the session)."""
    return float(np.sqrt(np.sum((after.path - before.path) ** 2) + np.sum((after.velocity - before.velocity) ** 2)))
