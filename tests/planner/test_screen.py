"""The screen (planner.screen): the cheap J and constraint model the global search ranks with."""

import numpy as np
import pytest

from planner import Weights, load_scenario
from planner.features import path_size
from planner.objective import evaluate_candidates
from planner.path_optimizer import DEFAULT_REGION
from planner.screen import CLOSE, FAR, OVER, SAMPLES, Screen, waypoint_margin

CTX = load_scenario("scenario-1")


@pytest.mark.parametrize("feature_set", ["rbf", "paper"])
def test_the_screen_agrees_with_the_exact_objective_and_constraints(feature_set):
    grid = DEFAULT_REGION.grid(CTX.table_height, CTX.robot_base, 0.08)
    w = Weights(feature_set, path=np.random.default_rng(1).normal(0, 1, path_size(feature_set)))
    exact, feasible = evaluate_candidates(CTX, w, grid)
    screened = Screen(CTX, w)(grid)
    # the S = 24 samples and the tables: J to ≈ 1e-2 where the search looks (feasible or within a
    # lattice step of it; wild paths far out of reach are ranked coarsely, their polyline too short)
    ok, near = screened.margin >= 0, screened.margin >= -0.06
    assert np.corrcoef(exact[near], screened.value[near])[0, 1] > 0.995
    assert np.median(np.abs(exact - screened.value)[ok]) < 0.005
    assert np.percentile(np.abs(exact - screened.value)[ok], 90) < 0.02
    # the margin's sign is the exact feasibility but for grazes between the samples and the ≤ 3.6 mm
    # by which the hard minimum exceeds the exact (soft) one: never beyond a centimetre
    assert np.all(feasible[screened.margin > 0.01]) and not np.any(feasible[screened.margin < -0.01])
    assert np.mean(ok == feasible) > 0.97
    assert SAMPLES == 24


def test_passing_classes_name_the_side_and_over():
    c, r = CTX.obstacle_center, CTX.obstacle_radius
    screen = Screen(CTX, Weights())
    from planner._scene import side_normal

    n = np.append(side_normal(CTX), 0.0)  # towards the far side
    waypoints = np.array([c - (r + 0.1) * n, c + [0.0, 0.0, r + 0.15], c + (r + 0.1) * n])
    assert screen(waypoints).passing.tolist() == [CLOSE, OVER, FAR]


def test_a_waypoint_deep_in_the_obstacle_has_a_deeply_negative_margin():
    screen = Screen(CTX, Weights())
    inside, clear = CTX.obstacle_center, CTX.obstacle_center + [0.0, 0.0, 0.4]
    margins = waypoint_margin(screen, np.stack([inside, clear]))
    assert margins[0] < -CTX.obstacle_radius and margins[1] > 0
