"""Gripper-down IK: reaches the study's workspace, respects joint limits, says when it cannot."""

from __future__ import annotations

import numpy as np
import pytest

from planner import load_scenario, scenario_names
from robot.controller import GRIPPER_DOWN
from robot.exceptions import InvalidRobotInputError, UnreachableTargetError
from robot.ik import LIMIT_MARGIN_RAD, PandaIK
from robot.scene import build_scene


@pytest.fixture(scope="module")
def ik():
    return PandaIK(build_scene(load_scenario("scenario-1")))


def _limits(ik):
    m = ik.scene.model
    ids = m.dof_jntid[ik.scene.arm_dof]
    return m.jnt_range[ids, 0], m.jnt_range[ids, 1]


@pytest.mark.parametrize("name", scenario_names())
def test_reaches_every_start_and_goal_gripper_down(ik, name):
    ctx = load_scenario(name)
    low, high = _limits(ik)
    for target in (ctx.start, ctx.goal, (ctx.start + ctx.goal) / 2 + [0, 0, 0.2]):
        result = ik.solve(target)
        assert result.reached
        p, rot = ik.tcp_pose(result.q)
        assert np.linalg.norm(p - target) < 1e-3
        assert np.allclose(rot, GRIPPER_DOWN, atol=1e-2)
        assert np.all(result.q >= low + LIMIT_MARGIN_RAD - 1e-9) and np.all(result.q <= high - LIMIT_MARGIN_RAD + 1e-9)


def test_unreachable_target_returns_closest_pose_and_says_so(ik):
    low, high = _limits(ik)
    result = ik.solve([1.3, 0.0, 0.2])
    assert not result.reached
    assert result.iterations == ik.max_iterations
    p, _ = ik.tcp_pose(result.q)
    assert result.position_error_m == pytest.approx(np.linalg.norm(p - [1.3, 0.0, 0.2]), abs=1e-6)
    assert 0.3 < result.position_error_m < 0.6  # the arm stretched toward it, not left at home
    assert np.all(result.q >= low) and np.all(result.q <= high)
    with pytest.raises(UnreachableTargetError, match="out of the Panda's gripper-down reach"):
        ik.require_reachable([1.3, 0.0, 0.2])


def test_warm_start_converges_in_few_iterations(ik):
    first = ik.solve([0.5, 0.1, 0.2])
    nudged = ik.solve([0.505, 0.1, 0.2], first.q)
    assert nudged.reached and nudged.iterations <= 6


@pytest.mark.parametrize("bad", [[np.nan, 0, 0.2], [0.5, 0.1], "here", [0.5, np.inf, 0.1]])
def test_bad_targets_raise_naming_the_field(ik, bad):
    with pytest.raises(InvalidRobotInputError, match="target"):
        ik.solve(bad)
