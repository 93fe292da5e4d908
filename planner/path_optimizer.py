"""Global path optimisation: p_m* = argmax J(p_m) over the search region, collision-free.

Two stages. Global: J is screened, vectorised, on a fixed grid over the search region (the paper
stresses global search: a negative obstacle-distance weight must attract a path that starts
outside the feature's reach, where the local gradient is zero). Local: from the best few
well-separated feasible grid points, SLSQP with casadi's exact gradient refines p_m under the
box; should that leave the feasible set, a second SLSQP run with exact Jacobians enforces the
reach ball and the per-sample collision/table constraints.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from planner._scene import scene_vector
from planner.arm import SHOULDER_Z
from planner.arrays import BoolArray, FloatArray, IntArray
from planner.context import Context
from planner.exceptions import OptimizationError
from planner.objective import casadi_functions, evaluate_candidates, screen_candidates
from planner.reach import require_reachable
from planner.tool import TOOL
from planner.weights import Weights


@dataclass(frozen=True)
class SearchRegion:
    """Where a middle waypoint may go: a box (table-relative z) ∩ a reach ball (metres).

    Default = the contract the benchmark uses: x ∈ [0.2, 0.8], y ∈ [−0.7, 0.7],
    z ∈ [table + 0.02, 0.7], within 0.8 m of the shoulder at (0, 0, 0.333) in the base frame.

    Example:
        >>> lo, hi = SearchRegion().bounds(0.0)
        >>> lo.tolist(), hi.tolist()
        ([0.2, -0.7, 0.02], [0.8, 0.7, 0.7])
    """

    x: tuple[float, float] = (0.2, 0.8)
    y: tuple[float, float] = (-0.7, 0.7)
    z_above_table: float = 0.02
    z_max: float = 0.7
    shoulder: tuple[float, float, float] = (0.0, 0.0, SHOULDER_Z)
    reach: float = 0.8

    def bounds(self, table_height: float) -> tuple[FloatArray, FloatArray]:
        """(lower, upper) corners of the box (m) for a table at ``table_height``."""
        lo = np.array([self.x[0], self.y[0], table_height + self.z_above_table])
        hi = np.array([self.x[1], self.y[1], self.z_max])
        return lo, hi

    def contains(self, points: FloatArray, table_height: float, robot_base: FloatArray) -> BoolArray:
        """Boolean mask of the K×3 points inside the region (base-relative ball)."""
        lo, hi = self.bounds(table_height)
        inside = np.all((points >= lo - 1e-9) & (points <= hi + 1e-9), axis=-1)
        in_reach = np.linalg.norm(points - (robot_base + self.shoulder), axis=-1) <= self.reach + 1e-9
        mask: BoolArray = inside & in_reach
        return mask

    def lattice(self, table_height: float, robot_base: FloatArray, spacing: float) -> tuple[FloatArray, BoolArray]:
        """The box's regular lattice at roughly ``spacing`` metres (A×B×C×3) and which points are inside."""
        lo, hi = self.bounds(table_height)
        axes = [np.linspace(a, b, max(2, int(round((b - a) / spacing)) + 1)) for a, b in zip(lo, hi, strict=True)]
        pts = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
        return pts, self.contains(pts, table_height, robot_base)

    def grid(self, table_height: float, robot_base: FloatArray, spacing: float) -> FloatArray:
        """Grid points of the region at roughly ``spacing`` metres (K×3)."""
        pts, inside = self.lattice(table_height, robot_base, spacing)
        inner: FloatArray = pts[inside]
        return inner


DEFAULT_REGION = SearchRegion()
GRID_SPACING = 0.09  # m: ≈ 800 candidates; the local stage closes the remaining gap
N_SEEDS = 3  # local refinements, from the best local maxima of the screened grid (distinct basins)
SEED_WINDOW = 0.15  # a peak screened this far below the best cannot win: local ascent gains ≤ ≈ 0.13
NEAR_FEASIBLE = 1.0  # × spacing: a corridor narrower than the grid leaves its nearest grid points within a step of it
N_NEAR_SEEDS = 1  # one constrained solve (≈ 15 ms), only when such a point screens above every feasible peak
LOCAL_FTOL = 1e-7  # J is O(1): far below the 0.5 % optimality budget


@dataclass(frozen=True)
class PathSolution:
    """The optimal middle waypoint (m), its objective value J, the best screened grid value and the local solves.

    J is dimensionless (:mod:`planner.objective`); ``waypoint`` is (3,) here and m×3 from
    :func:`planner.optimize_path_multi`.

    Example:
        >>> from planner import load_scenario
        >>> sol = optimize_path(load_scenario("scenario-1"), Weights())
        >>> sol.waypoint.shape, sol.value >= sol.grid_value   # refined past the best screened grid point
        ((3,), True)
    """

    waypoint: FloatArray
    value: float
    grid_value: float
    local_solves: int


def optimize_path(
    context: Context, weights: Weights, region: SearchRegion = DEFAULT_REGION, spacing: float = GRID_SPACING
) -> PathSolution:
    """Maximise J(p_m) globally; raises :class:`OptimizationError` if no feasible waypoint exists."""
    require_reachable(context)
    _check_ends_clear(context)
    pts, inside = region.lattice(context.table_height, context.robot_base, spacing)
    grid = pts[inside]
    values, feasible, margin = screen_candidates(context, weights, grid)
    if not feasible.any():
        raise OptimizationError(
            "no collision-free middle waypoint in the search region; move the obstacle or the start/goal"
        )
    seeds = _seeds(inside, np.where(feasible, values, -np.inf))
    seeds = seeds[values[seeds] >= values[seeds[0]] - SEED_WINDOW]
    # A basin cut to a corridor narrower than the grid (obstacle on one side, reach on the other)
    # may hold no feasible grid point: seed from its nearly-feasible peaks when they screen higher.
    nearly = np.where(~feasible & (margin >= -NEAR_FEASIBLE * spacing) & (values > values[seeds[0]]), values, -np.inf)
    if np.isfinite(nearly).any():
        seeds = np.concatenate([seeds, _seeds(inside, nearly)[:N_NEAR_SEEDS]])
    best_w, best_v = grid[seeds[0]], -np.inf
    for i in seeds:
        w, v = _refine(context, weights, region, grid[i], box_first=bool(feasible[i]))
        if v > best_v:
            best_w, best_v = w, v
    if not np.isfinite(best_v):  # every seed failed the exact check: rank the grid exactly instead
        exact, ok = evaluate_candidates(context, weights, grid)
        if not ok.any():
            raise OptimizationError(
                "no collision-free middle waypoint in the search region; move the obstacle or the start/goal"
            )
        k = int(np.argmax(np.where(ok, exact, -np.inf)))
        best_w, best_v = grid[k], float(exact[k])
    return PathSolution(best_w, best_v, float(values[seeds[0]]), len(seeds))


def _check_ends_clear(context: Context) -> None:
    """Refuse a scene whose start or goal already puts the gripper into the obstacle: no path from
    there is collision-free (the TCP-only check of :class:`Context` cannot see the hand)."""
    for name, end in (("start", context.start), ("goal", context.goal)):
        q = float(TOOL.clearance(end[None, :], context.obstacle_center, context.obstacle_radius)[0])
        if q <= 0:
            raise OptimizationError(
                f"{name}: the gripper there overlaps the obstacle by {100 * -q:.1f} cm (the hand spans "
                f"±{100 * max(p.half_y for p in TOOL.parts):.0f} cm beside the TCP and up to "
                f"{100 * max(p.z_high for p in TOOL.parts):.0f} cm above it); move the {name} or the obstacle apart"
            )


def _seeds(inside: BoolArray, values: FloatArray) -> IntArray:
    """Indices (into the grid) of the N_SEEDS best local maxima of ``values`` (−inf: excluded)."""
    field = np.full(inside.shape, -np.inf)
    field[inside] = values
    peaks = np.flatnonzero(_local_maxima(field)[inside])
    best: IntArray = peaks[np.argsort(-values[peaks])][:N_SEEDS]
    return best


def _local_maxima(field: FloatArray) -> BoolArray:
    """Finite lattice points at least as high as all 26 neighbours (one per basin, ties aside)."""
    padded = np.pad(field, 1, constant_values=-np.inf)
    a, b, c = field.shape
    best = np.full(field.shape, -np.inf)
    for i in range(3):
        for j in range(3):
            for k in range(3):
                if (i, j, k) != (1, 1, 1):
                    best = np.maximum(best, padded[i : i + a, j : j + b, k : k + c])
    return np.isfinite(field) & (field >= best)


def _refine(
    context: Context, weights: Weights, region: SearchRegion, seed: FloatArray, box_first: bool = True
) -> tuple[FloatArray, float]:
    """Exact-derivative local ascent from ``seed``; returns the seed itself if that stays better
    (an infeasible seed never: its value is −inf).

    SLSQP under the box first (cheap: the optimum rarely touches the obstacle); if its result
    leaves the feasible set, SLSQP with the per-sample collision/table and reach constraints.
    ``box_first=False`` goes straight to the constrained solve (for a seed that is infeasible).
    """
    f, g = casadi_functions(weights.feature_set)
    scene = scene_vector(context)
    theta = weights.path
    centre = context.robot_base + np.asarray(region.shoulder)
    lo, hi = region.bounds(context.table_height)

    def neg(p: FloatArray) -> tuple[float, FloatArray]:
        value, grad = f(p, scene, theta)
        return -float(value), -np.asarray(grad).ravel()

    def pick(candidate: FloatArray) -> tuple[FloatArray, float, bool]:
        points = np.stack([seed, np.clip(candidate, lo, hi)])
        values, feasible = evaluate_candidates(context, weights, points)
        feasible &= region.contains(points, context.table_height, context.robot_base)
        values = np.where(feasible, values, -np.inf)  # an infeasible seed or result never wins
        k = int(np.argmax(values))
        return points[k], float(values[k]), bool(feasible[1])

    box = list(zip(lo, hi, strict=True))
    if box_first:
        res = minimize(neg, seed, jac=True, method="SLSQP", bounds=box, options={"maxiter": 50, "ftol": LOCAL_FTOL})
        best, value, ok = pick(res.x)
        if ok:
            return best, value

    constraints = [
        {
            "type": "ineq",
            "fun": lambda p: np.asarray(g(p, scene, theta)[0]).ravel(),
            "jac": lambda p: np.asarray(g(p, scene, theta)[1]),
        },
        {
            "type": "ineq",
            "fun": lambda p: np.array([region.reach**2 - np.sum((p - centre) ** 2)]),
            "jac": lambda p: -2 * (p - centre)[None, :],
        },
    ]
    res = minimize(
        neg,
        seed,
        jac=True,
        method="SLSQP",
        bounds=box,
        constraints=constraints,
        options={"maxiter": 60, "ftol": LOCAL_FTOL},
    )
    best, value, _ = pick(res.x)
    return best, value
