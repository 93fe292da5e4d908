"""Global path optimisation: p_m* = argmax J(p_m) over the search region, collision-free.

Two stages. Global (:mod:`planner.path_search`): a lattice over the search region, and finer ones
about the start and the goal, screened with the cheap model (:mod:`planner.screen`), seeds from
every passing class (close side, over, far side), all refined at once by a compass search on a
penalty merit. Local
(:mod:`planner.local_solve`): SLSQP on the exact J and the exact per-sample constraints from the
``N_EXACT`` best distinct refined candidates, and from the previous plan's waypoint when
re-planning (``warm_start``). The answer is the best feasible end; every one is checked on the
exact constraints (:func:`planner.objective.constraint_values`).

Why ``N_EXACT`` = 2: the refinement ranks basins to within the screen's error (≈ 1e-2 of J), and
many refined candidates climb into one basin. So the best candidate is solved, then the next one
not within ``DISTINCT`` = 1 cm of a solved seed or ``SAME_BASIN`` = 3 cm of a solved end (the same
basin, measured); a solve that ends infeasible does not count, up to ``MAX_SOLVES``. Over the
bench's 242 cases and the 48 of ``random_cases(24, seed=7)`` under both learners, solving every
refined candidate finds no better basin than these two (one alone missed one case; near-tie
solves, up to two more within 3 % of J's spread, were needed before the lattices about the ends
existed and now find nothing, at 1.6 more solves a plan).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from planner._validate import as_array
from planner.arm import SHOULDER_Z
from planner.arrays import BoolArray, FloatArray
from planner.context import Context
from planner.exceptions import InvalidInputError, OptimizationError
from planner.local_solve import solve_local
from planner.objective import evaluate_candidates
from planner.path_search import GRID_SPACING, search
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
N_EXACT = 2  # feasible exact local solves from the refined candidates (module doc)
MAX_SOLVES = 4  # however many of them end infeasible
DISTINCT = 0.01  # m (module doc)
SAME_BASIN = 0.03  # m (module doc)


@dataclass(frozen=True)
class PathSolution:
    """The optimal middle waypoint (m), its objective value J, the best screened value and the work done.

    J is dimensionless (:mod:`planner.objective`); ``waypoint`` is (3,) here and m×3 from
    :func:`planner.optimize_path_multi`. ``grid_value`` is the screened J of the best refined
    candidate, ``local_solves`` the exact solves run, ``screened`` the candidate paths screened.

    Example:
        >>> from planner import load_scenario
        >>> sol = optimize_path(load_scenario("scenario-1"), Weights())
        >>> sol.waypoint.shape, sol.local_solves <= MAX_SOLVES
        ((3,), True)
    """

    waypoint: FloatArray
    value: float
    grid_value: float
    local_solves: int
    screened: int = 0


def optimize_path(
    context: Context,
    weights: Weights,
    region: SearchRegion = DEFAULT_REGION,
    spacing: float = GRID_SPACING,
    warm_start: ArrayLike | None = None,
) -> PathSolution:
    """Maximise J(p_m) globally; raises :class:`OptimizationError` if no feasible waypoint exists.

    ``warm_start``: a previous optimum's middle waypoint (3 numbers, m), e.g. the last plan's while
    the obstacle is dragged; it is solved first and then competes with the global candidates.
    """
    require_reachable(context)
    _check_ends_clear(context)
    found = search(context, weights, region, spacing)
    queue: list[FloatArray] = list(found.waypoints)
    if warm_start is not None:
        queue.insert(0, as_array(np.ravel(np.asarray(warm_start, dtype=object)), "warm_start", (3,), InvalidInputError))
    wanted = N_EXACT + (warm_start is not None)  # feasible ends, each from a basin not yet solved
    seen: list[tuple[FloatArray, float]] = []  # (point, radius): solved seeds and their ends
    best_w, best_v, n, feasible = np.zeros(3), -np.inf, 0, 0
    for seed in queue:
        if feasible >= wanted or n >= MAX_SOLVES:
            break
        if any(np.linalg.norm(seed - q) < r for q, r in seen):
            continue  # in a basin already solved
        end = solve_local(context, weights, region, seed)
        n += 1
        feasible += end.feasible
        seen += [(seed, DISTINCT), (end.waypoint, SAME_BASIN)]
        if end.value > best_v:
            best_w, best_v = end.waypoint, end.value
    grid_value = float(found.value[0]) if found.value.size else -np.inf
    if not np.isfinite(best_v):  # every end failed the exact check: rank the lattice exactly instead
        best_w, best_v = _exact_lattice_best(context, weights, region, spacing)
    return PathSolution(best_w, best_v, grid_value, n, found.screened)


def _exact_lattice_best(
    context: Context, weights: Weights, region: SearchRegion, spacing: float
) -> tuple[FloatArray, float]:
    """The best exactly feasible lattice point, or :class:`OptimizationError` if there is none."""
    grid = region.grid(context.table_height, context.robot_base, spacing)
    exact, ok = evaluate_candidates(context, weights, grid)
    if not ok.any():
        raise OptimizationError(
            "no collision-free middle waypoint in the search region; move the obstacle or the start/goal"
        )
    k = int(np.argmax(np.where(ok, exact, -np.inf)))
    return grid[k], float(exact[k])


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
