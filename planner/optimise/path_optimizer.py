"""Global path optimisation: p_m* = argmax J(p_m) over the search region, collision-free.

Two stages. Global (:mod:`planner.optimise.path_search`): a lattice over the search region, and finer ones
about the start and the goal, screened with the cheap model (:mod:`planner.optimise.screen`), seeds from
every passing class (close side, over, far side), all refined at once by a compass search on a
penalty merit. Local
(:mod:`planner.optimise.local_solve`): SLSQP on the exact J and the exact per-sample constraints from the
``N_EXACT`` best distinct refined candidates, and from the previous plan's waypoint when
re-planning (``warm_start``). The answer is the best feasible end; every one is checked on the
exact constraints (:func:`planner.reward.objective.constraint_values`).

Why ``N_EXACT`` = 2: the refinement ranks basins to within the screen's error (≈ 1e-2 of J), and
many refined candidates climb into one basin. So the best candidate is solved, then the next one
not within ``DISTINCT`` = 1 cm of a solved seed or ``SAME_BASIN`` = 3 cm of a solved end (the same
basin, measured); a solve that ends infeasible does not count, up to ``MAX_SOLVES``. Over the
bench's 242 cases and the 48 of ``random_cases(24, seed=7)`` under both learners, solving every
refined candidate finds no better basin than these two (one alone missed one case; near-tie
solves, up to two more within 3 % of J's spread, find nothing the lattices about the ends do not
already seed, at 1.6 more solves a plan).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from planner._validate import as_array
from planner.arrays import FloatArray
from planner.exceptions import InvalidInputError, OptimizationError
from planner.model.context import Context
from planner.model.reach import require_reachable
from planner.model.tool import TOOL
from planner.optimise.local_solve import solve_local
from planner.optimise.path_search import GRID_SPACING, search
from planner.optimise.region import DEFAULT_REGION, SearchRegion
from planner.reward.objective import evaluate_candidates
from planner.reward.weights import Weights

N_EXACT = 2  # feasible exact local solves from the refined candidates (module doc)
MAX_SOLVES = 4  # however many of them end infeasible
DISTINCT = 0.01  # m (module doc)
SAME_BASIN = 0.03  # m (module doc)


@dataclass(frozen=True)
class PathSolution:
    """The optimal middle waypoint (m), its objective value J, the best screened value and the work done.

    J is dimensionless (:mod:`planner.reward.objective`); ``waypoint`` is (3,) here and m×3 from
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
