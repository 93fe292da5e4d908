"""The path optimiser finds the best feasible waypoint, case by case (planner.bench.optimality's measure):
no plan falls more than 0.5 % of J's optimum-to-median spread below the best feasible point of a
2.5 cm grid over the search region, polished. ``prefteach bench`` runs the same over 200 random
cases and the study scenarios at 2 cm."""

import json
import pathlib

import numpy as np
import pytest

from planner import Context, InvalidInputError, Weights, plan
from planner.bench.cases import random_cases
from planner.bench.optimality import MISS, grid_optimum
from planner.optimise import path_search
from planner.optimise.local_solve import LOCAL_FTOL
from planner.optimise.path_optimizer import optimize_path

SPACING = 0.025
NARROW = json.loads((pathlib.Path(__file__).parent / "data" / "narrow_basins.json").read_text())

pytestmark = pytest.mark.slow  # dense grids over the search region: about two minutes on 2 cores


# the learners that step trained weights on, as random_cases teaches (the belief learner starts untrained)
@pytest.mark.parametrize("learner", ["projected", "paper"])
def test_no_random_case_falls_short_of_the_grid(learner):
    # 24 cases drawn from fixed seeds: random scenes, weights learned from random people by either
    # learner (with the default one, case random-22's optimum is a sliver of the feasible set 6 cm
    # from the goal, where τ clips: only the finer lattice about the goal seeds it)
    shortfalls = {}
    for case in random_cases(24, seed=7, learner=learner):
        ref = grid_optimum(case.context, case.weights, SPACING)
        shortfalls[f"{case.context.name} ({case.person})"] = ref.shortfall(plan(case.context, case.weights).path_value)
    missed = {name: s for name, s in shortfalls.items() if s > MISS}
    assert not missed, missed


@pytest.mark.parametrize("case", NARROW, ids=lambda c: c["what"][:40])
def test_narrow_basins_a_coarse_lattice_without_end_seeds_misses_are_found(case, monkeypatch):
    # learned weights whose optimum lies in a basin a few cm across (near the tau clip, or on the
    # thin rim of the feasible set): a 9 cm lattice without the end lattices misses each, so each
    # case shows what the finer lattice and the end lattices are for
    ctx, weights = Context.from_dict(case["context"]), Weights.from_dict(case["weights"])
    ref = grid_optimum(ctx, weights, SPACING)
    assert not ref.missed(optimize_path(ctx, weights).value), case["what"]
    monkeypatch.setattr(path_search, "END_SEEDS", 0)
    assert ref.missed(optimize_path(ctx, weights, spacing=0.09).value)


def test_a_warm_start_re_plans_a_dragged_obstacle_at_least_as_well():
    case = random_cases(3, seed=7)[2]
    first = plan(case.context, case.weights)
    for dx in (0.005, 0.02, 0.05):
        moved = case.context.replace(obstacle_center=case.context.obstacle_center + [dx, -dx, 0.0])
        cold, warm = plan(moved, case.weights), plan(moved, case.weights, warm_start=first)
        assert warm.path_value >= cold.path_value - LOCAL_FTOL, dx  # both solves stop within SLSQP's ftol
        assert set(warm.timings) == {"path", "velocity"} and warm.trajectory.x.shape == (80, 3)
    same = plan(case.context, case.weights, warm_start=first)
    assert np.allclose(same.waypoints, first.waypoints, atol=1e-4)
    with pytest.raises(InvalidInputError, match="warm_start"):
        plan(case.context, case.weights, warm_start=first.waypoints)
