"""The screen (planner.optimise.screen): the cheap J and constraint model the global search ranks with."""

import numpy as np
import pytest

from planner import Weights, load_scenario
from planner.optimise.region import DEFAULT_REGION
from planner.optimise.screen import CLOSE, FAR, OVER, SAMPLES, Screen, waypoint_margin
from planner.reward.features import path_size
from planner.reward.objective import evaluate_candidates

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
    from planner.model.scene import side_normal

    n = np.append(side_normal(CTX), 0.0)  # towards the far side
    waypoints = np.array([c - (r + 0.1) * n, c + [0.0, 0.0, r + 0.15], c + (r + 0.1) * n])
    assert screen(waypoints).passing.tolist() == [CLOSE, OVER, FAR]


def test_a_waypoint_deep_in_the_obstacle_has_a_deeply_negative_margin():
    screen = Screen(CTX, Weights())
    inside, clear = CTX.obstacle_center, CTX.obstacle_center + [0.0, 0.0, 0.4]
    margins = waypoint_margin(screen, np.stack([inside, clear]))
    assert margins[0] < -CTX.obstacle_radius and margins[1] > 0


def test_the_balls_bound_the_boxes_so_the_screen_skips_only_samples_that_clear():
    # every box point lies inside its ball, so the ball's distance from the obstacle centre is a
    # lower bound of the boxes': where it clears the margin, the boxes do too
    from planner._ops import NumpyOps
    from planner.model.arm import ARM, WRIST_BACK, WRIST_UP
    from planner.model.tool import TOOL
    from planner.optimise.screen import FOREARM_BALL, TOOL_BALL, TOOL_BALL_Z, WRIST_BALL, WRIST_CENTRE

    rng = np.random.default_rng(3)
    p = rng.uniform([0.1, -0.7, 0.0], [0.8, 0.7, 0.7], (5000, 3))
    c = rng.uniform([0.2, -0.5, 0.0], [0.7, 0.5, 0.5], (5000, 3))
    pts, cen = (p[:, 0], p[:, 1], p[:, 2]), (c[:, 0], c[:, 1], c[:, 2])
    tool = np.min(TOOL.part_distances(NumpyOps, pts, cen), axis=0)
    forearm, wrist = ARM.distances(NumpyOps, pts, cen)
    rho_hat = p[:, :2] / np.linalg.norm(p[:, :2], axis=1, keepdims=True)
    joint = p + np.column_stack([-WRIST_BACK * rho_hat, np.full(len(p), WRIST_UP)])
    lateral = np.column_stack([-rho_hat[:, 1], rho_hat[:, 0], np.zeros(len(p))])
    a, b, h = WRIST_CENTRE
    centre = p + np.column_stack([-a * rho_hat, np.full(len(p), h)]) + b * lateral
    assert np.all(np.linalg.norm(c - p - [0, 0, TOOL_BALL_Z], axis=1) - TOOL_BALL <= tool + 1e-9)
    assert np.all(np.linalg.norm(c - joint, axis=1) - FOREARM_BALL <= forearm + 1e-9)
    assert np.all(np.linalg.norm(c - centre, axis=1) - WRIST_BALL <= wrist + 1e-9)
    # and they are tight: some samples come within 2 cm of each bound
    assert min(np.min(tool - np.linalg.norm(c - p - [0, 0, TOOL_BALL_Z], axis=1) + TOOL_BALL), 1.0) < 0.02
