"""The exact local solve: max J(p_m) s.t. every sample's constraints, from one seed (SLSQP).

The objective and constraints are the planner's exact ones (:mod:`planner.reward.objective`, N = 80
samples): J with its gradient and the 3N constraint rows g(p) ≥ 0 (tool and forearm clearance,
TCP floor, gripper-down reach) with their Jacobian, plus the search region's box and reach ball.
casadi evaluates all of them in ONE call per point, as one dense vector written straight into a
numpy buffer (two calls and four DM-to-numpy conversions cost 2.6× as much), and the value is
memoised for SLSQP's repeated requests at the same point. The answer is checked on those same
rows (:func:`planner.reward.objective.constraint_values`, the feasibility every other part of the planner
uses, within ``FEASIBILITY_TOL``) and the region: an infeasible end is −inf.

Why ``LOCAL_FTOL`` = 1e-8: J is O(1), so SLSQP stops within ≈ 1e-8 of a local optimum, far below
the 0.5 % optimality budget; ``MAX_ITER`` = 60 is never reached from a refined seed (≈ 8–15).

Example:
    >>> from planner import Weights, load_scenario
    >>> from planner.optimise.region import DEFAULT_REGION
    >>> ctx = load_scenario("scenario-1")
    >>> end = solve_local(ctx, Weights(), DEFAULT_REGION, np.array([0.3, 0.0, 0.25]))
    >>> bool(np.isfinite(end.value)), end.evaluations > 0
    (True, True)
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import Any

import casadi as ca
import numpy as np

from planner.arrays import FloatArray
from planner.model.context import Context
from planner.model.scene import SCENE_SIZE, scene_vector
from planner.model.trajectory import N_SAMPLES
from planner.optimise.region import SearchRegion
from planner.optimise.slsqp import slsqp_maximise
from planner.reward.features import path_size
from planner.reward.objective import FEASIBILITY_TOL, casadi_functions
from planner.reward.weights import Weights

LOCAL_FTOL = 1e-8
MAX_ITER = 60
SCALE = 0.05  # m: the solver's unit of length (planner.optimise.slsqp): J's curvature is ≈ 1e2 per m²
_ROWS = 3 * N_SAMPLES  # constraint rows: three per sample


@dataclass(frozen=True)
class LocalSolution:
    """Where one local solve ended (waypoint, m), its exact J (−inf if infeasible) and its cost.

    Example:
        >>> LocalSolution(np.zeros(3), -np.inf, 12).feasible
        False
    """

    waypoint: FloatArray
    value: float
    evaluations: int

    @property
    def feasible(self) -> bool:
        return bool(np.isfinite(self.value))


@cache
def combined_function(feature_set: str) -> ca.Function:
    """p, scene, θ_HP ↦ [J, ∇J (3), g (3N), ∂g/∂p row-major (3N×3)] as one dense column."""
    f, g = casadi_functions(feature_set)
    p = ca.MX.sym("p", 3)
    scene = ca.MX.sym("scene", SCENE_SIZE)
    theta = ca.MX.sym("theta", path_size(feature_set))
    value, grad = f(p, scene, theta)
    rows, jac = g(p, scene, theta)
    out = ca.densify(ca.vertcat(value, grad, rows, ca.vec(jac.T)))
    return ca.Function("J_g", [p, scene, theta], [out])


def solve_local(
    context: Context, weights: Weights, region: SearchRegion, seed: FloatArray, max_iter: int = MAX_ITER
) -> LocalSolution:
    """SLSQP from ``seed`` on the exact J and constraints (module doc); never worse than a feasible seed."""
    fn = combined_function(weights.feature_set)
    centre = context.robot_base + np.asarray(region.shoulder)
    lo, hi = region.bounds(context.table_height)
    # casadi evaluates straight into numpy memory: converting its DM result costs twice the evaluation
    buffer, evaluate = fn.buffer()  # one per solve: plans in parallel threads share no memory
    arg, out = np.zeros(3), np.zeros(fn.size1_out(0))
    inputs = (arg, np.array(scene_vector(context)), np.array(weights.path, dtype=float))
    # casadi's stubs list the byte size as a third argument; its wrapper takes it from the buffer itself
    for i, a in enumerate(inputs):
        buffer.set_arg(i, a.data)  # type: ignore[call-arg]
    buffer.set_res(0, out.data)  # type: ignore[call-arg]
    memo: dict[bytes, Any] = {}
    calls = [0]

    def at(p: FloatArray) -> Any:
        key = p.tobytes()
        if key not in memo:
            memo.clear()
            arg[:] = p
            evaluate()
            memo[key] = out.copy()
            calls[0] += 1
        return memo[key]

    start = np.clip(np.asarray(seed, dtype=float), lo, hi)
    seeded = at(start)  # SLSQP's first request, kept for the final comparison
    end = slsqp_maximise(
        lambda p: (float(at(p)[0]), at(p)[1:4]),
        lambda p: (at(p)[4 : 4 + _ROWS], at(p)[4 + _ROWS :].reshape(_ROWS, 3)),
        start,
        lo,
        hi,
        centre,
        region.reach,
        max_iter=max_iter,
        ftol=LOCAL_FTOL,
        scale=SCALE,
    )
    # the seed and the end, checked on casadi's own rows (the same constraint_values, to ≈ 1e-15, as
    # evaluate_candidates, which cost 2 ms per solve, a third of it): an infeasible end is −inf
    ends = np.stack([start, end])
    rows = np.stack([seeded, at(ends[1])])
    feasible = np.all(rows[:, 4 : 4 + _ROWS] >= -FEASIBILITY_TOL, axis=1)
    feasible &= region.contains(ends, context.table_height, context.robot_base)
    values = np.where(feasible, rows[:, 0], -np.inf)
    k = int(np.argmax(values))  # the seed itself if SLSQP made it worse (or left the feasible set)
    return LocalSolution(ends[k], float(values[k]), calls[0])
