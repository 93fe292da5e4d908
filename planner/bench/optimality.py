"""How far a plan's path objective falls short of the best waypoint a dense grid finds.

The reference of one case (context, weights) is the best FEASIBLE point of a regular grid over the
search region (:meth:`planner.optimise.region.SearchRegion.grid`), polished by an exact local solve
from there; feasibility and J are the planner's own (:func:`planner.reward.objective.evaluate_candidates`).
The scale is the spread of J over the grid: J_best − median J over all the grid's points. A plan
with path objective J_plan falls short by

    shortfall = (J_best − J_plan) / (J_best − median_grid J)      (dimensionless; ≤ 0: as good or better)

and counts as a miss above ``MISS`` = 0.5 %. (The median is over every grid point: J is finite
everywhere, CHOMP's cost included, so it describes the landscape the search has to rank.)

The grid's J is computed for every point (for the median), its feasibility only for the best
points in descending J until one is feasible: the constraint check is most of an exact evaluation.

Example:
    >>> from planner import Weights, load_scenario
    >>> ctx = load_scenario("scenario-1")
    >>> ref = grid_optimum(ctx, Weights(), spacing=0.08)
    >>> ref.best >= ref.grid_best > ref.median, round(ref.shortfall(ref.best), 6)
    (True, 0.0)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planner._ops import NumpyOps
from planner.arrays import FloatArray
from planner.exceptions import OptimizationError
from planner.model.context import Context
from planner.model.path_model import spline_points
from planner.model.scene import numeric_scene
from planner.model.trajectory import N_SAMPLES
from planner.optimise.local_solve import solve_local
from planner.optimise.region import DEFAULT_REGION, SearchRegion
from planner.reward.objective import FEASIBILITY_TOL, exact_reward, feasible_samples, path_value
from planner.reward.weights import Weights

MISS = 0.005  # a plan more than 0.5 % of the spread below the grid's best is a miss
REFERENCE_SPACING = 0.02  # m: the bench's grid; tests use 2.5 cm for time
_CHUNK = 1500  # candidates per vectorised evaluation (≈ 10 MB of samples)


@dataclass(frozen=True)
class GridOptimum:
    """The reference of one case: polished best J and its waypoint (m), the grid's best, median and size.

    Example:
        >>> ref = GridOptimum(1.0, np.zeros(3), 0.99, -1.0, 1000, 0.02)
        >>> ref.shortfall(0.99), ref.shortfall(1.01)
        (0.005, -0.005)
    """

    best: float
    waypoint: FloatArray
    grid_best: float
    median: float
    points: int
    spacing: float

    def shortfall(self, value: float) -> float:
        """(J_best − value) / (J_best − median J over the grid), see the module doc."""
        return round((self.best - value) / max(self.best - self.median, 1e-12), 12)

    def missed(self, value: float) -> bool:
        """Whether a plan with path objective ``value`` falls short by more than MISS."""
        return self.shortfall(value) > MISS


def grid_optimum(
    context: Context, weights: Weights, spacing: float = REFERENCE_SPACING, region: SearchRegion = DEFAULT_REGION
) -> GridOptimum:
    """The case's reference (module doc); :class:`OptimizationError` if no grid point is feasible."""
    scene = numeric_scene(context)
    grid = region.grid(context.table_height, context.robot_base, spacing)
    s = np.linspace(0.0, 1.0, N_SAMPLES)

    def paths(w: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        px, py, pz = spline_points(NumpyOps, scene, (w[:, 0:1], w[:, 1:2], w[:, 2:3]), s)
        return px, py, pz

    values = np.empty(len(grid))
    for chunk in np.array_split(np.arange(len(grid)), max(1, len(grid) // _CHUNK)):
        points = paths(grid[chunk])
        reward = exact_reward(NumpyOps, scene, weights.feature_set, weights.path, points)
        values[chunk] = path_value(NumpyOps, scene, points, reward)
    order = np.argsort(-values)
    best = -1
    for chunk in np.array_split(order, max(1, len(order) // 500)):
        ok = feasible_samples(NumpyOps, scene, paths(grid[chunk]), FEASIBILITY_TOL)
        if ok.any():
            best = int(chunk[np.argmax(ok)])  # chunks are in descending J: the first feasible is the best
            break
    if best < 0:
        raise OptimizationError("no feasible grid point: the case has no reference")
    polished = solve_local(context, weights, region, grid[best])
    waypoint, value = (
        (polished.waypoint, polished.value) if polished.value > values[best] else (grid[best], values[best])
    )
    return GridOptimum(float(value), waypoint, float(values[best]), float(np.median(values)), len(grid), spacing)
