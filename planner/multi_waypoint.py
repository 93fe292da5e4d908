"""The richer path model: a clamped cubic spline through [start, p_1 … p_m, goal], m ≥ 2.

The paper uses one middle waypoint (:mod:`planner.path_model`); more waypoints let a path hold a
height or hug an obstacle over a longer stretch. Knot times generalise the paper's fraction as
cumulative chord lengths, t_i = Σ_{j<i}(L_j + ε) / Σ_j(L_j + ε) with L_j the distance between
consecutive points (ε = 1 cm keeps pieces from collapsing when two waypoints meet). The interior
knot velocities solve the clamped spline's tridiagonal C² system (Thomas algorithm, written once
for numpy and casadi), with v = 0 at start and goal.

Optimisation: the grid search that makes the one-waypoint stage global does not scale to 3m
dimensions, so :func:`optimize_path_multi` starts from the GLOBAL one-waypoint optimum (its path
sampled at arc fractions i/(m + 1)) and refines all m waypoints with SLSQP and exact casadi
derivatives under the same box, reach and collision constraints.

Example:
    >>> from planner import Weights, load_scenario
    >>> sol = optimize_path_multi(load_scenario("scenario-2"), Weights(), 2)
    >>> sol.waypoint.shape
    (2, 3)
"""

from __future__ import annotations

from functools import cache
from typing import Any

import casadi as ca
import numpy as np
from scipy.optimize import minimize

from planner._ops import CasadiOps, NumpyOps, Ops, safe_norm
from planner._scene import SCENE_SIZE, NumericScene, numeric_scene, scene_vector
from planner.arrays import FloatArray
from planner.context import Context
from planner.exceptions import InvalidInputError
from planner.features import path_size
from planner.metrics import arclength_points
from planner.objective import FEASIBILITY_TOL, constraint_values, exact_reward, feasible_samples, path_value
from planner.path_model import _h00, _h01, _h10, _h11, sample_path
from planner.path_optimizer import DEFAULT_REGION, PathSolution, SearchRegion, optimize_path
from planner.trajectory import N_SAMPLES, Trajectory
from planner.weights import Weights

KNOT_FLOOR = 0.01  # m added to every chord length (ε above)
MAX_WAYPOINTS = 6


def spline_points_multi(
    ops: Ops, scene: NumericScene, waypoints: list[tuple[Any, Any, Any]], s: Any
) -> tuple[Any, Any, Any]:
    """Positions (x, y, z components) at normalised times ``s`` for m middle waypoints."""
    pts = [tuple(scene.start), *waypoints, tuple(scene.goal)]
    chords = [
        safe_norm(ops, *(a - b for a, b in zip(pts[i + 1], pts[i], strict=True))) + KNOT_FLOOR
        for i in range(len(pts) - 1)
    ]
    total = chords[0]
    for c in chords[1:]:
        total = total + c
    h = [c / total for c in chords]  # piece durations, summing to 1
    knots = [0.0]
    for hi in h[:-1]:
        knots.append(knots[-1] + hi)
    m = len(waypoints)
    # Thomas algorithm for h_i v_{i-1} + 2(h_{i-1} + h_i) v_i + h_{i-1} v_{i+1} = rhs_i, v_0 = v_{m+1} = 0
    cp: list[Any] = []
    denoms: list[Any] = []
    for i in range(1, m + 1):
        denom = 2 * (h[i - 1] + h[i]) - (h[i] * cp[-1] if cp else 0.0)
        denoms.append(denom)
        cp.append(h[i - 1] / denom)
    out = []
    for axis in range(3):
        p = [q[axis] for q in pts]
        dp: list[Any] = []
        for i in range(1, m + 1):
            rhs = 3 * (h[i] * (p[i] - p[i - 1]) / h[i - 1] + h[i - 1] * (p[i + 1] - p[i]) / h[i])
            dp.append((rhs - (h[i] * dp[-1] if dp else 0.0)) / denoms[i - 1])
        v = [0.0] * (m + 2)
        for i in range(m, 0, -1):
            v[i] = dp[i - 1] - cp[i - 1] * v[i + 1]
        result = None
        for i in range(m + 1):
            u = (s - knots[i]) / h[i]
            piece = _h00(u) * p[i] + _h10(u) * h[i] * v[i] + _h01(u) * p[i + 1] + _h11(u) * h[i] * v[i + 1]
            result = piece if result is None else ops.where(s >= knots[i], piece, result)
        out.append(result)
    return out[0], out[1], out[2]


def sample_path_multi(context: Context, waypoints: FloatArray, n: int = N_SAMPLES) -> FloatArray:
    """The model's n×3 positions at uniform normalised time for an m×3 array of middle waypoints."""
    w = _as_waypoints(waypoints)
    comps = [(np.array([[x]]), np.array([[y]]), np.array([[z]])) for x, y, z in w]
    px, py, pz = spline_points_multi(NumpyOps, numeric_scene(context), comps, np.linspace(0, 1, n))
    return np.stack([np.ravel(px), np.ravel(py), np.ravel(pz)], axis=-1)


def evaluate_multi(context: Context, weights: Weights, waypoints: FloatArray) -> tuple[float, bool]:
    """Exact J and feasibility (collision, table, reach) of one set of m middle waypoints."""
    scene = numeric_scene(context)
    x = sample_path_multi(context, waypoints)
    points = (x[:, 0], x[:, 1], x[:, 2])
    value = path_value(
        NumpyOps, scene, points, exact_reward(NumpyOps, scene, weights.feature_set, weights.path, points)
    )
    return float(value), bool(feasible_samples(NumpyOps, scene, points, FEASIBILITY_TOL))


@cache
def casadi_functions_multi(feature_set: str, m: int) -> tuple[ca.Function, ca.Function]:
    """(J with gradient, per-sample constraints with Jacobian) over the 3m waypoint coordinates."""
    p = ca.MX.sym("p", 3 * m)
    scene_v = ca.MX.sym("scene", SCENE_SIZE)
    scene = NumericScene.from_vector(scene_v)
    theta = ca.MX.sym("theta", path_size(feature_set))
    comps = [(p[3 * i], p[3 * i + 1], p[3 * i + 2]) for i in range(m)]
    points = spline_points_multi(CasadiOps, scene, comps, ca.DM(np.linspace(0, 1, N_SAMPLES)))
    value = path_value(CasadiOps, scene, points, exact_reward(CasadiOps, scene, feature_set, theta, points))
    g = ca.vertcat(*constraint_values(CasadiOps, scene, points))
    return (
        ca.Function("Jm", [p, scene_v, theta], [value, ca.gradient(value, p)]),
        ca.Function("gm", [p, scene_v, theta], [g, ca.jacobian(g, p)]),
    )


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

    def neg(p: FloatArray) -> tuple[float, FloatArray]:
        value, grad = f(p, scene, theta)
        return -float(value), -np.asarray(grad).ravel()

    constraints = [
        {
            "type": "ineq",
            "fun": lambda p: np.asarray(g(p, scene, theta)[0]).ravel(),
            "jac": lambda p: np.asarray(g(p, scene, theta)[1]),
        },
        {
            "type": "ineq",
            "fun": lambda p: region.reach**2 - np.sum((p.reshape(m, 3) - centre) ** 2, axis=1),
            "jac": lambda p: _ball_jacobian(p, centre, m),
        },
    ]
    res = minimize(
        neg,
        start.ravel(),
        jac=True,
        method="SLSQP",
        bounds=list(zip(np.tile(lo, m), np.tile(hi, m), strict=True)),
        constraints=constraints,
        options={"maxiter": 100, "ftol": 1e-8},
    )
    best, best_v = single.waypoint, -np.inf
    for cand in (start, np.clip(res.x.reshape(m, 3), lo, hi)):
        value, ok = evaluate_multi(context, weights, cand)
        ok = ok and bool(region.contains(cand, context.table_height, context.robot_base).all())
        if ok and value > best_v:
            best, best_v = cand, value
    if not np.isfinite(best_v):
        return single
    return PathSolution(best, best_v, single.grid_value, single.local_solves + 1)


def _ball_jacobian(p: FloatArray, centre: FloatArray, m: int) -> FloatArray:
    jac = np.zeros((m, 3 * m))
    for i, row in enumerate(p.reshape(m, 3)):
        jac[i, 3 * i : 3 * i + 3] = -2 * (row - centre)
    return jac


def _as_waypoints(waypoints: Any) -> FloatArray:
    w = np.asarray(waypoints, dtype=float)
    if w.ndim != 2 or w.shape[1] != 3 or w.shape[0] < 1 or not np.all(np.isfinite(w)):
        raise InvalidInputError("waypoints", f"expected an m×3 array of finite numbers, got shape {w.shape}")
    return w
