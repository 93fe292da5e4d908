"""The forearm/wrist model's maths and its place among the clearance constraints (planner-only;
tests/robot/test_arm_envelope.py holds the boxes against the simulated links)."""

import numpy as np
import pytest

from planner import Context, Weights, plan
from planner._ops import NumpyOps
from planner.model.arm import ARM, FOREARM, SHOULDER_Z, UPPER_ARM, LinkBox, elbow_and_wrist
from planner.model.reach import GRIPPER_DOWN_REACH


def test_the_elbow_closes_the_triangle_above_the_shoulder_wrist_line():
    rng = np.random.default_rng(0)
    x = rng.uniform([0.25, -0.6, 0.02], [0.7, 0.6, 0.4], (400, 3))
    x = x[GRIPPER_DOWN_REACH.contains(x)]  # outside, the arm has no triangle (stretched: clamped)
    w, e = (np.stack(v, axis=-1) for v in elbow_and_wrist(NumpyOps, (x[:, 0], x[:, 1], x[:, 2])))
    s = np.array([0.0, 0.0, SHOULDER_Z])
    assert np.linalg.norm(e - s, axis=1) == pytest.approx(UPPER_ARM, abs=1e-6)
    assert np.linalg.norm(w - e, axis=1) == pytest.approx(FOREARM, abs=1e-6)
    assert np.allclose(
        w[:, :2] * np.hypot(x[:, 0], x[:, 1])[:, None], x[:, :2] * np.hypot(w[:, 0], w[:, 1])[:, None]
    )  # same plane
    t = np.clip(np.einsum("ij,ij->i", e - s, w - s) / np.einsum("ij,ij->i", w - s, w - s), 0, 1)
    assert np.all(e[:, 2] > (s + t[:, None] * (w - s))[:, 2])  # elbow up


def test_a_link_box_distance_is_the_distance_to_the_box():
    box = LinkBox("b", (-0.1, -0.05, 0.0), (0.1, 0.05, 0.2))
    pts = (np.array([0.0, 0.3, 0.0]), np.array([0.0, 0.0, 0.15]), np.array([0.1, 0.1, -0.1]))
    assert box.distance(NumpyOps, pts) == pytest.approx([0.0, 0.2, np.hypot(0.1, 0.1)], abs=2e-6)


def test_a_start_where_the_forearm_box_overlaps_the_obstacle_may_still_leave():
    # far side, low: the conservative forearm box reaches over the bag though the tool is clear
    ctx = Context.from_dict(
        {
            "start": [0.71, 0.0, 0.05],
            "goal": [0.45, -0.45, 0.2],
            "obstacle": {"center": [0.55, 0.0, 0.15], "radius": 0.1},
            "table_height": 0.0,
            "robot_base": [0.0, 0.0, 0.0],
        }
    )
    start = float(ARM.clearance(ctx.start[None, :], ctx.obstacle_center, ctx.obstacle_radius)[0])
    assert start < -0.02
    x = plan(ctx, Weights()).trajectory.x
    assert ARM.clearance(x, ctx.obstacle_center, ctx.obstacle_radius).min() >= 1.5 * start
    assert ARM.clearance(x[-10:], ctx.obstacle_center, ctx.obstacle_radius).min() > 0  # and leaves it
