"""The projected learner: coactive steps against what the robot can fly of a demonstration, safeguarded.

One demonstration ξ_H (validated, N arc-length states) teaches as follows:

1. Project it onto the feasible plans: ξ_H* and its counts Φ* (:func:`planner.learning.projection.attainable_counts`).
2. Up to ``INNER_STEPS`` times: plan ξ_R with the current weights and take the projected step
   (:func:`planner.learning.update_rules.projected_update`), then hold the demonstrated side by
   :data:`planner.learning.update_rules.SIDE_MARGIN` (:func:`planner.learning.update_rules.hold_side`).
3. Safeguard each step: it stands only if the plan it gives is no farther from the demonstration
   (planner.reward.metrics.distance_error) than the plan before it; else the step is halved, and then
   only the side is held (``SAFEGUARD_SCALES``). The first step that cannot improve ends the loop.

Why iterate: the projected rule's fixed point is Φ_R = Φ* (the plan is the nearest feasible
imitation) and its residual term is counted once, so repeating the step on one demonstration moves
toward that point instead of inflating weights (the paper's rule would; it is applied once). One
paper-sized step from untrained weights left the far-side tight person (planner.synthetic.demonstrators.PEOPLE)
passing 3.9 cm wider than they do (distance error 0.069); the second step brought it to 1.0 cm (0.038).

Why safeguard: the plan is the argmax of a linear reward and can jump (to the obstacle's other
side, to another basin); a correction must never leave the robot further from what the person just
showed.

Example:
    >>> import numpy as np
    >>> from planner import load_scenario, validate_demonstration
    >>> from planner.synthetic.demonstrators import PEOPLE
    >>> ctx = load_scenario("scenario-1")
    >>> demo = validate_demonstration(ctx, PEOPLE["tight-close-low"].demonstrate(ctx, np.random.default_rng(0)))
    >>> w = projected_learn(ctx, demo, Weights())
    >>> w.to_dict()["path"]["passing_side"] >= SIDE_MARGIN   # the close side, held by the margin
    True
"""

from __future__ import annotations

import numpy as np

from planner.learning.projection import attainable_counts
from planner.learning.update_rules import ALPHA, SIDE_MARGIN, hold_side, projected_update
from planner.model.context import Context
from planner.model.path_model import sample_path, sample_path_multi
from planner.model.trajectory import Trajectory
from planner.optimise.plan_memory import remembered_plan
from planner.reward.features import feature_counts
from planner.reward.metrics import distance_error, obstacle_side
from planner.reward.weights import Weights

__all__ = ["INNER_STEPS", "SAFEGUARD_SCALES", "SIDE_MARGIN", "projected_learn"]

# steps per demonstration: the second closes what one paper-sized step leaves (module doc); the third
# moved no synthetic person's pass by more than 2 cm and lowered the training-scene error of one of
# them from 0.062 to 0.051; each costs one to three plans, and the loop ends once a step is cut
INNER_STEPS = 3
# fractions of the step tried, largest first; 0: keep the weights, only hold the side
SAFEGUARD_SCALES = (1.0, 0.5, 0.0)


def projected_learn(
    context: Context,
    demonstration: Trajectory,
    weights: Weights,
    part: str = "both",
    alpha: float = ALPHA,
    n_waypoints: int = 1,
) -> Weights:
    """The weights after learning from one validated demonstration (module doc); inputs already checked.

    The velocity part takes one projected step against the current plan's timing (the velocity
    optimiser realises any speed within the limits segment by segment, so one step reaches the
    clipped demonstrated speeds); the path part iterates as the module doc says, on the plans'
    paths alone, so it is the same whatever the velocity weights and ``"both"`` is exactly
    ``"path"`` and ``"velocity"`` together.
    """
    human = feature_counts(context, demonstration, weights.feature_set)
    star = attainable_counts(context, demonstration, weights.feature_set, n_waypoints)
    current = weights
    if part != "path":
        timed = feature_counts(context, remembered_plan(context, weights, n_waypoints).trajectory, weights.feature_set)
        current = projected_update(weights, human, star, timed, alpha, "velocity")
    if part == "velocity":
        return current
    side = obstacle_side(context, demonstration)
    for _ in range(INNER_STEPS):
        path = _planned_path(context, current, n_waypoints)
        before = distance_error(context, path, demonstration)
        planned = feature_counts(context, path, weights.feature_set)
        accepted, full = current, False
        for scale in SAFEGUARD_SCALES:
            step = projected_update(current, human, star, planned, alpha * scale, "path") if scale > 0 else current
            candidate = hold_side(step, side)
            if distance_error(context, _planned_path(context, candidate, n_waypoints), demonstration) <= before:
                accepted, full = candidate, scale == SAFEGUARD_SCALES[0]
                break
        current = accepted
        if not full:  # a step had to be cut (or could not help): the plan is as near as steps get it
            break
    return current


def _planned_path(context: Context, weights: Weights, n_waypoints: int) -> Trajectory:
    """The plan's path as the path optimiser valued it: N model samples through its waypoints.

    Path features and distances are read here rather than from the timed trajectory, whose samples
    sit where the timing puts them: the path part of the learning must not depend on the speeds.
    """
    middle = remembered_plan(context, weights, n_waypoints).waypoints[1:-1]
    x = sample_path(context, middle[0]) if len(middle) == 1 else sample_path_multi(context, middle)
    return Trajectory(t=np.arange(len(x), dtype=float), x=x)
