"""The carried-tool envelope: its box distances, and plans and demonstrations that keep all of it clear."""

import numpy as np
import pytest

from planner import OptimizationError, Weights, load_scenario, optimize_path_multi, plan, scenario_names
from planner._ops import NumpyOps
from planner.model.path_model import sample_path
from planner.model.tool import TOOL, ToolEnvelope, ToolPart
from planner.model.trajectory import arclength_points
from planner.reward.objective import ROBOT
from planner.synthetic.demonstrators import PRESETS


def test_box_distance_is_the_euclidean_distance_to_the_box():
    tool = ToolEnvelope((ToolPart("cube", -0.02, 0.02, 0.02, 0.03),))
    tcp = (np.array([0.0]), np.array([0.0]), np.array([0.5]))  # one TCP sample
    # straight below the box: the gap to its bottom face; off a corner edge: the 2-D diagonal
    below, edge = (
        tool.part_distances(NumpyOps, tcp, (0.0, 0.0, 0.3))[0],
        tool.part_distances(NumpyOps, tcp, (0.1, 0.07, 0.5))[0],
    )
    assert below[0] == pytest.approx(0.18, abs=1e-9)
    assert edge[0] == pytest.approx(np.hypot(0.08, 0.04), abs=1e-9)
    assert tool.clearance(np.array([[0.0, 0.0, 0.5]]), [0.0, 0.0, 0.3], 0.1)[0] == pytest.approx(0.08, abs=1e-9)


def test_the_smooth_clearance_never_claims_more_room_than_the_exact_one():
    rng = np.random.default_rng(2)
    x = rng.uniform([0.2, -0.5, 0.0], [0.8, 0.5, 0.5], (4000, 3))
    c, r = np.array([0.5, 0.0, 0.12]), 0.12
    exact = TOOL.clearance(x, c, r)
    smooth = TOOL.smooth_clearance(NumpyOps, (x[:, 0], x[:, 1], x[:, 2]), tuple(c), r)
    assert np.all(smooth <= exact + 1e-12)
    assert np.all(exact - smooth <= np.log(len(TOOL.parts)) / TOOL.softness + 1e-12)
    assert np.median(exact - smooth) < 1e-3  # one part is usually clearly nearest


def test_the_tool_reaches_below_the_tcp_and_its_hand_is_wider_than_the_object():
    assert TOOL.depth == pytest.approx(0.02)  # the held 4 cm object hangs 2 cm below the TCP
    hand = next(p for p in TOOL.parts if p.name == "hand")
    assert hand.half_y > 0.1 and hand.z_low > 0.03  # 21 cm across, starting above the fingers


@pytest.mark.parametrize("name", scenario_names())
def test_a_stay_close_and_low_plan_keeps_the_whole_tool_off_the_obstacle_and_the_table(name):
    ctx = load_scenario(name)
    hug = Weights("paper", path=np.array([-3.0, 10.0, 0.0]))  # low, and as close to the bag as allowed
    for p in (plan(ctx, hug), plan(ctx, hug, n_waypoints=2)):
        x = arclength_points(p.trajectory, 800)
        tool = TOOL.clearance(x, ctx.obstacle_center, ctx.obstacle_radius)
        tcp = np.linalg.norm(x - ctx.obstacle_center, axis=1) - ctx.obstacle_radius
        assert tool.min() >= ROBOT.margin - 0.003  # the margin holds between the 80 samples too
        assert tool.min() < ROBOT.margin + 0.01  # the preference pushes it onto the constraint
        assert tcp.min() > tool.min() + 0.005  # so a TCP-only check would have let the hand hit
        assert x[:, 2].min() - TOOL.depth >= ctx.table_height  # the held object never reaches the table


def test_multi_waypoint_refinement_honours_the_tool_constraint():
    ctx = load_scenario("scenario-2")
    sol = optimize_path_multi(ctx, Weights("paper", path=np.array([-3.0, 10.0, 0.0])), 3)
    from planner.model.path_model import sample_path_multi

    x = sample_path_multi(ctx, sol.waypoint, 800)
    assert TOOL.clearance(x, ctx.obstacle_center, ctx.obstacle_radius).min() >= ROBOT.margin - 0.003


def test_a_start_closer_than_the_margin_can_still_leave():
    ctx = load_scenario("scenario-1")
    c, r = ctx.obstacle_center, ctx.obstacle_radius
    near = ctx.replace(start=c - [r + 0.035, 0.0, 0.0])  # the hand's edge 6 mm from the bag
    assert 0 < TOOL.clearance(near.start[None, :], c, r)[0] < ROBOT.margin
    x = sample_path(near, plan(near).waypoints[1], 400)
    assert TOOL.clearance(x, c, r).min() > 0


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_no_demonstrator_shows_a_path_the_gripper_cannot_take(name):
    rng = np.random.default_rng(5)
    for ctx in (load_scenario(n) for n in scenario_names()):
        demo = PRESETS[name].demonstrate(ctx, rng)
        assert TOOL.clearance(demo.x, ctx.obstacle_center, ctx.obstacle_radius).min() > 0.005, ctx.name
        assert demo.x[:, 2].min() - TOOL.depth > ctx.table_height


def test_a_start_where_the_hand_already_overlaps_the_obstacle_is_refused_by_name():
    ctx = load_scenario("scenario-1")
    c, r = ctx.obstacle_center, ctx.obstacle_radius
    overlap = ctx.replace(start=c - [r + 0.02, 0.0, 0.0])  # TCP 2 cm off the surface, the hand 3.4 cm deep
    with pytest.raises(OptimizationError, match="^start: the gripper there overlaps the obstacle by 0.8 cm"):
        plan(overlap)


def test_the_constraint_jacobian_is_exact_where_the_hand_is_nearest():
    from planner.model.scene import scene_vector
    from planner.reward.features import path_size
    from planner.reward.objective import casadi_functions

    ctx = load_scenario("scenario-2")
    _, g = casadi_functions("rbf")
    scene, theta = scene_vector(ctx), np.zeros(path_size("rbf"))
    p = ctx.obstacle_center + [-0.05, -0.2, -0.02]  # a low pass beside the sphere: the hand overlaps it
    values, jac = (np.asarray(a) for a in g(p, scene, theta))
    assert values[:80].min() < 0  # the tool rows are violated: their gradient must lead SLSQP out
    fd = np.column_stack(
        [
            (np.asarray(g(p + e, scene, theta)[0]) - np.asarray(g(p - e, scene, theta)[0])).ravel() / 2e-6
            for e in np.eye(3) * 1e-6
        ]
    )
    assert np.allclose(jac, fd, atol=1e-5)
