"""Path optimisation with m ≥ 2 middle waypoints (the richer path model of :mod:`planner.model.path_model`).

The grid search that makes the one-waypoint stage global does not scale to 3m dimensions, so
:func:`optimize_path_multi` starts from the GLOBAL one-waypoint optimum (its path sampled at arc
fractions i/(m + 1)) and refines all m waypoints with SLSQP and exact casadi derivatives under the
same box, reach and collision constraints.

Example:
    >>> from planner import Weights, load_scenario
    >>> sol = optimize_path_multi(load_scenario("scenario-2"), Weights(), 2)
    >>> sol.waypoint.shape
    (2, 3)
"""

from __future__ import annotations

import numpy as np

from planner.arrays import FloatArray
from planner.exceptions import InvalidInputError
from planner.model.context import Context
from planner.model.path_model import sample_path
from planner.model.scene import scene_vector
from planner.model.trajectory import Trajectory, arclength_points
from planner.optimise.path_optimizer import PathSolution, optimize_path
from planner.optimise.region import DEFAULT_REGION, SearchRegion
from planner.optimise.slsqp import slsqp_maximise
from planner.reward.objective import (
    casadi_functions_multi,
    evaluate_multi,
)
from planner.reward.weights import Weights

MAX_WAYPOINTS = 6


def optimize_path_multi(
    context: Context, weights: Weights, m: int, region: SearchRegion = DEFAULT_REGION
) -> PathSolution:
    """m middle waypoints from the global one-waypoint optimum, refined jointly (m×3 in ``waypoint``).

    If the refined set leaves the feasible set, the initial one (points on the feasible global
    one-waypoint path) is kept; should even that collide, the one-waypoint solution is returned.
    """
    if isinstance(m, bool) or not isinstance(m, int) or not 2 <= m <= MAX_WAYPOINTS:
        raise InvalidInputError(
            "n_waypoints", f"must be an integer from 1 (the paper's model) to {MAX_WAYPOINTS}, got {m!r}"
        )
    single = optimize_path(context, weights, region)
    guide = Trajectory(t=np.arange(400.0), x=sample_path(context, single.waypoint, 400))
    start = arclength_points(guide, m + 2)[1:-1]
    lo, hi = region.bounds(context.table_height)
    start = np.clip(start, lo, hi)
    f, g = casadi_functions_multi(weights.feature_set, m)
    scene, theta = scene_vector(context), weights.path
    centre = context.robot_base + np.asarray(region.shoulder)

    def value_and_gradient(p: FloatArray) -> tuple[float, FloatArray]:
        j, grad = f(p, scene, theta)
        return float(j), np.asarray(grad).ravel()

    def rows_and_jacobian(p: FloatArray) -> tuple[FloatArray, FloatArray]:
        g_p, jac = g(p, scene, theta)
        return np.asarray(g_p).ravel(), np.asarray(jac)

    end = slsqp_maximise(
        value_and_gradient,
        rows_and_jacobian,
        start.ravel(),
        lo,
        hi,
        centre,
        region.reach,
        max_iter=100,
        ftol=1e-8,
    )
    best, best_v = single.waypoint, -np.inf
    for cand in (start, end.reshape(m, 3)):
        value, ok = evaluate_multi(context, weights, cand)
        ok = ok and bool(region.contains(cand, context.table_height, context.robot_base).all())
        if ok and value > best_v:
            best, best_v = cand, value
    if not np.isfinite(best_v):
        return single
    return PathSolution(best, best_v, single.grid_value, single.local_solves + 1)
