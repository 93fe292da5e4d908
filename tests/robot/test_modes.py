"""Hold, kinesthetic (gravity compensation + hand spring) and velocity-demonstration modes."""

from __future__ import annotations

import numpy as np
import pytest

from robot import PandaSim
from robot.controller import GRIPPER_DOWN
from robot.exceptions import InvalidRobotInputError, ModeError


def test_reset_places_the_tcp_at_the_start_gripper_down(scenario1):
    sim = PandaSim(scenario1)
    assert sim.mode == "hold"
    assert np.linalg.norm(sim.tcp_position - scenario1.start) < 1e-3
    rot = sim.data.site_xmat[sim.scene.tcp_site].reshape(3, 3)
    assert np.allclose(rot, GRIPPER_DOWN, atol=1e-2)
    cfg = sim.viewer_configuration()
    assert cfg.shape == (8,) and np.allclose(cfg[:7], sim.joint_positions)


def test_hold_keeps_the_tcp_still(scenario1):
    sim = PandaSim(scenario1)
    sim.step(2.0)
    assert sim.time == pytest.approx(2.0)
    assert np.linalg.norm(sim.tcp_position - scenario1.start) < 1e-3
    assert np.linalg.norm(sim.tcp_velocity) < 1e-3


def test_released_arm_in_gravity_compensation_drifts_less_than_1mm_in_10s(scenario1):
    sim = PandaSim(scenario1)
    sim.reset([0.5, 0.1, 0.3])
    sim.set_mode("kinesthetic")
    before = sim.tcp_position
    sim.step(10.0)
    assert np.linalg.norm(sim.tcp_position - before) < 1e-3


def test_pushed_arm_yields_then_comes_to_rest_within_2s(scenario1):
    sim = PandaSim(scenario1)
    sim.reset([0.5, 0.1, 0.3])
    sim.set_mode("kinesthetic")
    before = sim.tcp_position
    sim.apply_external_force([10.0, 0.0, 0.0])
    sim.step(0.2)
    sim.apply_external_force([0.0, 0.0, 0.0])
    assert sim.tcp_position[0] - before[0] > 0.01  # compliant: a 10 N push for 0.2 s moves it centimetres
    sim.step(2.0)
    assert np.linalg.norm(sim.tcp_velocity) < 1e-3
    at_rest = sim.tcp_position
    sim.step(0.5)
    assert np.linalg.norm(sim.tcp_position - at_rest) < 1e-3


def test_kinesthetic_drag_follows_the_hand_and_records_a_timed_demo(scenario1):
    sim = PandaSim(scenario1)
    sim.set_mode("kinesthetic")
    sim.start_recording()
    target = scenario1.start + np.array([0.0, -0.15, 0.1])
    sim.set_hand_target(target)
    sim.step(2.0)
    assert np.linalg.norm(sim.tcp_position - target) < 0.01
    demo = sim.stop_recording()
    assert demo.t[0] == 0.0 and demo.t[-1] == pytest.approx(2.0)
    assert np.allclose(np.diff(demo.t), 0.01)
    assert np.linalg.norm(demo.x[0] - scenario1.start) < 2e-3
    assert np.linalg.norm(demo.x[-1] - sim.tcp_position) < 1e-9
    assert demo.v is not None and np.max(np.linalg.norm(demo.v, axis=1)) > 0.05


def test_velocity_mode_moves_only_along_the_start_goal_line(scenario1):
    sim = PandaSim(scenario1)
    sim.set_mode("velocity")
    start, goal = scenario1.start, scenario1.goal
    u = (goal - start) / np.linalg.norm(goal - start)
    sideways = np.cross(u, [0.0, 0.0, 1.0])
    up = np.cross(sideways, u)
    sim.set_hand_target(start + 0.3 * u + 0.15 * sideways + 0.1 * up)  # the hand pulls off the line too
    worst = 0.0
    for _ in range(20):
        sim.step(0.1)
        rel = sim.tcp_position - start
        worst = max(worst, float(np.linalg.norm(rel - (rel @ u) * u)))
    assert (sim.tcp_position - start) @ u == pytest.approx(0.3, abs=0.01)
    assert worst < 2e-3
    sim.set_hand_target(goal + 0.5 * u)  # beyond the goal: stops at the goal
    sim.step(3.0)
    assert np.linalg.norm(sim.tcp_position - goal) < 5e-3


def test_hand_target_needs_a_compliant_mode_and_valid_numbers(scenario1):
    sim = PandaSim(scenario1)
    with pytest.raises(ModeError, match="kinesthetic"):
        sim.set_hand_target([0.5, 0.0, 0.2])
    sim.set_mode("kinesthetic")
    with pytest.raises(InvalidRobotInputError, match="hand_target"):
        sim.set_hand_target([0.5, np.nan, 0.2])
    with pytest.raises(InvalidRobotInputError, match="mode"):
        sim.set_mode("teleport")
    with pytest.raises(InvalidRobotInputError, match="seconds"):
        sim.step(float("nan"))
    sim.step(0.1)  # still usable after the refusals
    assert sim.mode == "kinesthetic"


def test_moved_obstacle_is_felt_without_rebuilding(scenario1):
    sim = PandaSim(scenario1)
    assert sim.contacts() == []
    model = sim.model
    sim.set_context(scenario1.replace(obstacle_center=scenario1.start + [0.0, 0.0, 0.16]))
    assert sim.model is model
    kinds = {c["with"] for c in sim.contacts()}
    assert kinds == {"obstacle"}


def test_diverged_physics_is_rolled_back(scenario1):
    from robot.exceptions import SimulationError

    sim = PandaSim(scenario1)
    sim.step(0.1)
    q = sim.joint_positions
    sim.data.qvel[0] = np.nan  # what an exploding integration leaves behind
    with pytest.raises(SimulationError, match="rolled back"):
        sim.step(0.1)
    assert np.allclose(sim.joint_positions, q) and np.all(np.isfinite(sim.data.qvel))
    assert sim.mode == "hold"
    sim.step(0.1)


def test_frame_sized_steps_keep_the_clock_exact(scenario1):
    sim = PandaSim(scenario1)
    for _ in range(30):
        sim.step(1.0 / 30.0)  # a viewer's 30 Hz frames are not whole milliseconds
    assert sim.time == pytest.approx(1.0, abs=1e-3)


def test_unreachable_reset_is_refused_and_the_arm_stays(scenario1):
    from robot.exceptions import UnreachableTargetError

    sim = PandaSim(scenario1)
    sim.step(0.1)
    before, t = sim.tcp_position, sim.time
    with pytest.raises(UnreachableTargetError, match="reset position"):
        sim.reset([1.5, 0.0, 0.2])
    assert np.allclose(sim.tcp_position, before) and sim.time == t and sim.mode == "hold"


def test_velocity_mode_pulls_an_off_line_arm_back_gently(scenario1):
    sim = PandaSim(scenario1)
    sim.reset(scenario1.start + [0.0, 0.0, 0.15])  # 15 cm above the line's start
    sim.set_mode("velocity")
    sim.step(0.05)
    assert sim.controller.tcp_velocity[:3] @ [0, 0, -1] < 0.5  # no violent snap (a full K·15 cm = 300 N would)
    sim.step(3.0)
    start, goal = scenario1.start, scenario1.goal
    u = (goal - start) / np.linalg.norm(goal - start)
    rel = sim.tcp_position - start
    assert np.linalg.norm(rel - (rel @ u) * u) < 2e-3  # back on the line


def test_moved_robot_base_rebuilds_and_reaches_the_start(scenario1):
    sim = PandaSim(scenario1)
    moved = scenario1.replace(robot_base=[0.05, 0.05, 0.0])
    sim.set_context(moved)
    sim.reset()
    assert np.linalg.norm(sim.tcp_position - moved.start) < 1e-3
    base = sim.model.body("panda_link0").id
    assert np.allclose(sim.data.xpos[base], [0.05, 0.05, 0.0])
    sim.step(0.5)
    assert np.linalg.norm(sim.tcp_position - moved.start) < 1e-3
