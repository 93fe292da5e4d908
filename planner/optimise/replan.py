"""replan(): plan from where the arm is, moving, to rest at the goal, without a jump at the hand-over.

While the arm executes a plan a push can change the weights; the new plan must start at the arm's
current position x₀ and velocity v₀, or the controller would see a step. ``replan`` plans the
context with its start at x₀ and its ``start_velocity`` v₀: the path model clamps the spline's start
tangent along v₀ (:mod:`planner.model.path_model`), the velocity stage starts the timing at ‖v₀‖
and bounds the first segments by what speeding up or braking at ``max_acceleration`` allows
(:mod:`planner.optimise.velocity_optimizer`). Everything else is :func:`planner.plan`: the same
search, the same hard constraints at every sample (tool and arm clearance from the obstacle, the
table, the gripper-down reach) and the same speed limits. So the new trajectory's first sample is
x₀ exactly, its first velocity v₀ (to the dense path's first difference: ≈ 1 mm/s).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from planner._validate import as_array
from planner.exceptions import InvalidInputError
from planner.model.context import Context
from planner.optimise.planning import Plan, as_inputs, plan
from planner.optimise.region import DEFAULT_REGION, SearchRegion
from planner.optimise.velocity_optimizer import LIMITS, VelocityLimits, check_start_speed
from planner.reward.weights import Weights

AT_GOAL = 1e-3  # m: an arm this close to the goal has arrived; there is nothing to re-plan


def replan(
    context: Context | Mapping[str, Any],
    weights: Weights | Mapping[str, Any] | None,
    position: ArrayLike,
    velocity: ArrayLike,
    region: SearchRegion = DEFAULT_REGION,
    limits: VelocityLimits = LIMITS,
    n_waypoints: int = 1,
    warm_start: Plan | None = None,
) -> Plan:
    """The optimal plan for ``weights`` from the TCP's ``position`` (m) moving at ``velocity`` (m/s) to the goal.

    ``context`` gives the goal, obstacle, table and base (its own start is replaced). ``warm_start``:
    the plan being executed, whose waypoint competes with the global search. The plan's trajectory
    starts at ``position`` with ``velocity`` and ends at rest at the goal. Raises
    :class:`planner.InvalidInputError` for a malformed state, one at the goal, one faster than
    ``limits.v_max`` or too fast to stop before the goal, :class:`planner.InvalidContextError` for a
    position inside the obstacle or below the table, :class:`planner.UnreachableContextError` out of
    reach, and :class:`planner.OptimizationError` when no collision-free path leaves that state.

    Example:
        >>> from planner import load_scenario
        >>> p = replan(load_scenario("scenario-2"), None, [0.5, 0.1, 0.3], [0.05, -0.1, 0.0])
        >>> p.trajectory.x[0].tolist(), p.trajectory.v[0].round(2).tolist()
        ([0.5, 0.1, 0.3], [0.05, -0.1, -0.0])
    """
    context, weights = as_inputs(context, weights)
    x0 = as_array(position, "position", (3,), InvalidInputError)
    v0 = as_array(velocity, "velocity", (3,), InvalidInputError)
    left = float(np.linalg.norm(context.goal - x0))
    if left < AT_GOAL:
        raise InvalidInputError("position", f"is {1000 * left:.2f} mm from the goal: the arm has arrived")
    check_start_speed(v0, left, limits, "velocity")  # early: the straight line is the shortest path left
    moving = context.replace(start=x0, start_velocity=v0)
    return plan(moving, weights, region, limits, n_waypoints, warm_start)
