"""The gripper-clearance helper errs on the safe side of MuJoCo's exact mesh distances."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from planner import load_scenario
from robot import PandaSim
from robot.clearance import gripper_clearance
from robot.exceptions import InvalidRobotInputError
from tests.robot.helpers import min_jerk


def test_box_clearance_is_conservative_and_close_to_mujoco():
    ctx = load_scenario("scenario-2")
    path = min_jerk(ctx.start, ctx.goal, 4.0, samples=12).x  # straight: passes by and under the obstacle
    sim = PandaSim(ctx)
    m, d = sim.model, sim.data
    parts = ("panda_hand", "panda_leftfinger", "panda_rightfinger", "panda_link7")
    geoms = [g for g in range(m.ngeom) if m.body(int(m.geom_bodyid[g])).name in parts]
    boxed = gripper_clearance(path, ctx.obstacle_center, ctx.obstacle_radius)
    for x, box in zip(path, boxed, strict=True):
        sim.reset(x)
        exact = min(mujoco.mj_geomDistance(m, d, sim.scene.obstacle_geom, g, 1.0, None) for g in geoms)
        assert box <= exact + 1e-3
        assert exact - box < 0.025
    assert boxed.min() < 0 < boxed.max()  # the straight line does cut through


def test_clearance_refuses_bad_points():
    with pytest.raises(InvalidRobotInputError, match="points"):
        gripper_clearance([[0.4, 0.0, np.nan]], [0.5, 0.0, 0.1], 0.1)
