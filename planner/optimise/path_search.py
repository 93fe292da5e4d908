"""The global stage of the path optimiser: which few waypoints deserve an exact local solve.

The paper insists on global search: a negative obstacle-distance weight must attract a path whose
straight line starts outside the feature's reach, and the best path may pass on either side or
over. J(p_m) has narrow basins, too: where τ = D(p_m)/D(p_g) nears its 0.9 clip a 1 cm move of the
waypoint moves the path by up to 14 cm, and where a person likes to pass close the optimum sits on
the thin rim of the feasible set. Three steps, all on the cheap :class:`planner.optimise.screen.Screen`:

1. **Lattice.** The search region at ``GRID_SPACING``, less the points whose waypoint itself lies
   more than one step inside a constraint (every path passes its waypoint, so no feasible path, nor
   a near-feasible seed, starts there); and, where τ clips, a finer lattice: the balls of
   ``END_RADIUS`` about the start and the goal at ``END_SPACING``. A waypoint a few cm from the
   goal sets the path's velocity there (v₁ ∝ τ/(1−τ)·(p_g − p_m), ×9 at the clip), so it bends
   the whole path: J's values a main lattice step apart differ by up to 1.5 and say nothing of
   the narrow basins between them.
2. **Seeds per passing class.** With the penalty merit M = J − μ·min(margin, 0)², the best
   ``FEASIBLE_SEEDS`` local maxima (26-neighbour) of M over the feasible points and the best
   ``NEAR_SEEDS`` of J + s·min(margin, 0) (a gentle s = ``NEAR_SLOPE``) over the points within one
   step of feasibility, each separately for the paths
   passing on the close side, over and on the far side: a narrow corridor on one side is never
   outranked by a broad basin on the other. From each end's lattice, ``END_SEEDS`` of each kind.
3. **Refinement.** All seeds at once, a compass search on M: poll the six axis neighbours at step
   h/2 (h: the seed's lattice), move to the best if it improves, up to ``POLLS`` times, halve the
   step, down to the main lattice's h/16 ≈ 4 mm (``LEVELS``). A seed in a narrow basin climbs into
   it here; the exact solve then polishes.

Values the paper leaves open, tested in tests/planner/test_global_optimality.py and, against a 2 cm
grid over ≥ 200 random cases, by ``prefteach bench``: h = 6 cm and 3 + 2 seeds per class, 2 + 2
per end (without the end lattices, 8 cm missed the best basin in 7 of 20 hard cases and 6 cm
needed 5 + 3 seeds; with them these fewer seeds miss none of the bench's 242 cases nor the 48 of
``random_cases(24, seed=7)`` under both learners; 7 cm missed none of those either, but one of
the three narrow-basin cases of the tests, a pass 4 cm above the table 15 cm from the goal);
μ = 1e4 /m² (the merit's maximiser lies ≈ slope/2μ ≈ 0.3 mm past a boundary J climbs into at
≈ 5 /m; an exact penalty μ·min(margin, 0) made the compass stall where the boundary runs
diagonally to the axes and misrank basins 2 % apart; 1e3 let one optimum slip); 4 levels × 2
polls (6 × 4 found nothing more over 160 random cases, nor 5 × 2 over the bench's 242 and the
tests' cases, at 4 % more plan time: below 4 mm the exact solve polishes; with 1 poll a level
one bench case fell 0.40 % of the spread short, near the 0.5 % bound); s = 10 /m for the near
seeds (ranked by M, a point 3 cm past the rim of the best basin lost to shallow violations of
poor ones; ranked by J alone, to deep ones).

The end lattices (3 cm within 12 cm): with the default learner's weights case
random-22 of ``random_cases(24, seed=7)`` has its optimum 6 cm from the goal, on a sliver of the
feasible set about 1 × 2 × 1 cm where J beats the next basin by 8 % of its spread; no 6 cm lattice
point near it ranks among the seeds (they score −1.5 to 0.4), while the 3 cm lattice's best
near-feasible point there refines into it. Known limit: the lattices still decide which narrow
basins get a seed (over 160 cases a 5.5 cm main lattice missed 5 that the 6 cm one finds).

Example:
    >>> from planner import Weights, load_scenario
    >>> from planner.optimise.region import DEFAULT_REGION
    >>> found = search(load_scenario("scenario-1"), Weights(), DEFAULT_REGION)
    >>> found.waypoints.shape[1], bool(found.merit[0] >= found.merit[-1])   # best first
    (3, True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import maximum_filter

from planner.arrays import BoolArray, FloatArray, IntArray
from planner.model.context import Context
from planner.optimise.region import SearchRegion
from planner.optimise.screen import CLOSE, FAR, OVER, Screen, Screened, waypoint_margin
from planner.reward.weights import Weights

GRID_SPACING = 0.06  # m (module doc)
PENALTY = 1e4  # μ, 1/m² (module doc)
FEASIBLE_SEEDS = 3  # per passing class
NEAR_SEEDS = 2  # per passing class, within one step of feasibility
NEAR_SLOPE = 10.0  # 1/m: J's typical slope into a boundary it climbs into (module doc)
END_SPACING = 0.03  # m: the lattice about the start and the goal (module doc)
END_RADIUS = 0.12  # m
END_SEEDS = 2  # feasible and near-feasible seeds from each end's lattice
LEVELS = 4  # halvings of the compass step: h/2 … h/16 (≈ 4 mm)
POLLS = 2  # moves per level at most
_DIRECTIONS = np.concatenate([np.eye(3), -np.eye(3)])
_NEIGHBOURS = np.ones((3, 3, 3), dtype=bool)
_NEIGHBOURS[1, 1, 1] = False  # the 26 lattice neighbours


@dataclass(frozen=True)
class SearchResult:
    """Refined candidates (K×3, m) best merit first, their screened merit and J, and the lattice size.

    Example:
        >>> r = SearchResult(np.zeros((1, 3)), np.zeros(1), np.zeros(1), 800, 300)
        >>> r.screened
        1100
    """

    waypoints: FloatArray
    merit: FloatArray
    value: FloatArray
    lattice_points: int
    refinement_points: int

    @property
    def screened(self) -> int:
        """How many candidate paths were screened in all."""
        return self.lattice_points + self.refinement_points


def search(context: Context, weights: Weights, region: SearchRegion, spacing: float = GRID_SPACING) -> SearchResult:
    """Lattice, seeds per passing class, batched compass refinement (module doc); empty if no seed."""
    screen = Screen(context, weights)
    lattice = region.lattice(context.table_height, context.robot_base, spacing)
    inside, grid, screened = _screened_lattice(screen, *lattice, spacing)
    seeds, steps = [grid[_seeds(inside, screened, spacing, FEASIBLE_SEEDS, NEAR_SEEDS, True)]], [spacing]
    lattice_points = len(grid)
    for end in (context.start, context.goal):  # the finer lattices where τ clips (module doc)
        inside, grid, screened = _screened_lattice(screen, *_end_lattice(region, context, end))
        seeds.append(grid[_seeds(inside, screened, END_SPACING, END_SEEDS, END_SEEDS, False)])
        steps.append(END_SPACING)
        lattice_points += len(grid)
    step = np.concatenate([np.full(len(x), h) for x, h in zip(seeds, steps, strict=True)])
    if not step.size:
        return SearchResult(np.zeros((0, 3)), np.zeros(0), np.zeros(0), lattice_points, 0)
    x, found, polled = _compass(screen, region, np.concatenate(seeds), step)
    merit = found.merit(PENALTY)
    order = np.argsort(-merit)
    return SearchResult(x[order], merit[order], found.value[order], lattice_points, polled)


def _screened_lattice(
    screen: Screen, points: FloatArray, inside: BoolArray, spacing: float
) -> tuple[BoolArray, FloatArray, Screened]:
    """The lattice's useful points (less those whose waypoint lies over a step inside a constraint), screened."""
    inside = inside.copy()
    inside[inside] = waypoint_margin(screen, points[inside]) >= -spacing
    grid = points[inside]
    return inside, grid, screen(grid)


def _end_lattice(region: SearchRegion, context: Context, end: FloatArray) -> tuple[FloatArray, BoolArray, float]:
    """A cube lattice at END_SPACING about ``end`` and which of its points lie in the region within END_RADIUS."""
    axis = np.arange(-END_RADIUS, END_RADIUS + 1e-9, END_SPACING)
    pts = end + np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), axis=-1)
    inside = region.contains(pts, context.table_height, context.robot_base)
    return pts, inside & (np.linalg.norm(pts - end, axis=-1) <= END_RADIUS + 1e-9), END_SPACING


def _seeds(
    inside: BoolArray, screened: Screened, spacing: float, n_feasible: int, n_near: int, per_class: bool
) -> IntArray:
    """Indices (into the lattice's inner points) of the best feasible and near-feasible local maxima,
    of every passing class separately when ``per_class`` (module doc)."""
    merit = screened.merit(PENALTY)
    # near-feasible seeds rank by J less a gentle NEAR_SLOPE per metre of violation: the point of
    # them is a high J just past a thin rim, which the merit's whole-step penalty would bury
    near_rank = screened.value + NEAR_SLOPE * np.minimum(screened.margin, 0.0)
    chosen: list[IntArray] = []
    for passing in (CLOSE, OVER, FAR) if per_class else (None,):
        same = screened.passing == passing if passing is not None else np.ones(len(merit), dtype=bool)
        feasible = same & (screened.margin >= 0)
        near = same & (screened.margin < 0) & (screened.margin >= -spacing)
        for mask, rank, n in ((feasible, merit, n_feasible), (near, near_rank, n_near)):
            if mask.any():
                chosen.append(_best_peaks(inside, np.where(mask, rank, -np.inf), n))
    if not chosen:
        return np.zeros(0, dtype=np.intp)
    out: IntArray = np.unique(np.concatenate(chosen))
    return out


def _best_peaks(inside: BoolArray, values: FloatArray, n: int) -> IntArray:
    """The ``n`` highest lattice local maxima of ``values`` (−inf: excluded) among the inner points."""
    field = np.full(inside.shape, -np.inf)
    field[inside] = values
    best = maximum_filter(field, footprint=_NEIGHBOURS, mode="constant", cval=-np.inf)
    peaks = np.flatnonzero((np.isfinite(field) & (field >= best))[inside])
    top: IntArray = peaks[np.argsort(-values[peaks])][:n]
    return top


def _compass(
    screen: Screen, region: SearchRegion, seeds: FloatArray, spacing: FloatArray
) -> tuple[FloatArray, Screened, int]:
    """Batched compass ascent of the merit from every seed, each from half its lattice's ``spacing``
    (module doc): (ends, their screen, polls)."""
    lo, hi = region.bounds(screen.context.table_height)
    x = seeds.copy()
    start = screen(x)
    value, margin, passing = start.value.copy(), start.margin.copy(), start.passing.copy()
    current = start.merit(PENALTY)
    polled = len(x)
    step = spacing[:, None, None] / 2
    finest = 0.99 * spacing.max() / 2**LEVELS  # a finer lattice's seeds stop at the same resolution
    n_dir = len(_DIRECTIONS)
    for _ in range(LEVELS):
        active = np.flatnonzero(step[:, 0, 0] >= finest)
        for _ in range(POLLS):
            probes = np.clip(x[active, None, :] + step[active] * _DIRECTIONS[None], lo, hi).reshape(-1, 3)
            got = screen(probes)
            polled += len(probes)
            merit = got.merit(PENALTY).reshape(len(active), n_dir)
            k = np.argmax(merit, axis=1)
            better = merit[np.arange(len(active)), k] > current[active]
            active, pick = active[better], np.flatnonzero(better) * n_dir + k[better]
            if not active.size:
                break
            x[active], current[active] = probes[pick], got.merit(PENALTY)[pick]
            value[active], margin[active], passing[active] = got.value[pick], got.margin[pick], got.passing[pick]
        step = step / 2
    return x, Screened(value, margin, passing), polled
