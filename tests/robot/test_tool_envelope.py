"""The planner's tool envelope (planner.model.tool.TOOL) contains the simulated gripper, so the two cannot drift apart.

The planner may not import the robot; these tests hold its boxes against the real collision
geometry of the MuJoCo Panda (hand and wrist meshes, finger boxes) and robot.model.GRIPPER_ENVELOPE.
"""

from __future__ import annotations

import itertools

import mujoco
import numpy as np
import pytest

from planner import load_scenario
from planner.model.tool import TOOL
from robot import PandaSim
from robot.model import GRIPPER_ENVELOPE
from tests.robot.helpers import geom_vertices

_GRIPPER_BODIES = ("panda_link7", "panda_hand", "panda_leftfinger", "panda_rightfinger")
# TCP positions across the study's workspace, both sides of the base, low and high, fingers open
_POSES = ([0.45, 0.50, 0.10], [0.62, -0.22, 0.05], [0.35, 0.0, 0.40], [0.70, 0.30, 0.15])


def _gripper_geoms(model: mujoco.MjModel) -> list[int]:
    return [
        g
        for g in range(model.ngeom)
        if model.body(int(model.geom_bodyid[g])).name in _GRIPPER_BODIES and model.geom_contype[g]
    ]


def _in_part(offsets: np.ndarray, part) -> np.ndarray:
    """Which TCP-relative world offsets lie in one of the planner's boxes (1e-6 m slack)."""
    return (
        (np.abs(offsets[:, 0]) <= part.half_x + 1e-6)
        & (np.abs(offsets[:, 1]) <= part.half_y + 1e-6)
        & (offsets[:, 2] >= part.z_low - 1e-6)
        & (offsets[:, 2] <= part.z_high + 1e-6)
    )


def _inside_tool(offsets: np.ndarray) -> np.ndarray:
    return np.any([_in_part(offsets, p) for p in TOOL.parts], axis=0)


def test_every_collision_vertex_of_the_gripper_lies_inside_the_planner_envelope():
    sim = PandaSim(load_scenario("scenario-1"))
    m, d = sim.model, sim.data
    geoms = _gripper_geoms(m)
    assert len(geoms) >= 4  # wrist and hand meshes plus the finger boxes
    for pose in _POSES:
        sim.reset(np.array(pose))
        offsets = np.vstack([geom_vertices(m, d, g) for g in geoms]) - sim.tcp_position
        outside = offsets[~_inside_tool(offsets)]
        assert outside.size == 0, f"at {pose}: {len(outside)} vertices outside, e.g. {outside[:3].round(4).tolist()}"


def test_the_planner_envelope_contains_the_robots_own_gripper_boxes():
    for name, lo, hi, hx, hy in GRIPPER_ENVELOPE:
        corners = np.array(list(itertools.product((-hx, hx), (-hy, hy), (lo, hi))))
        # a box is convex: all its corners inside one planner box puts all of it inside
        assert any(_in_part(corners, p).all() for p in TOOL.parts), name


@pytest.mark.parametrize("name", ["scenario-1", "scenario-2"])
def test_planner_tool_clearance_errs_on_the_safe_side_of_mujoco_distances(name):
    ctx = load_scenario(name)
    sim = PandaSim(ctx)
    m, d = sim.model, sim.data
    geoms = _gripper_geoms(m)
    c, r = ctx.obstacle_center, ctx.obstacle_radius
    # TCP points around the sphere's flank and top, 2–12 cm out, where the hand is what comes closest
    directions = [np.array([np.cos(a), np.sin(a), 0.0]) for a in np.linspace(0, 2 * np.pi, 8, endpoint=False)]
    points = [c + (r + gap) * u + [0.0, 0.0, dz] for u in directions for gap, dz in ((0.04, -0.03), (0.08, 0.05))] + [
        c + [0.0, 0.0, r + 0.05]
    ]
    reachable = 0
    for x in points:
        sim.reset(x)
        if np.linalg.norm(sim.tcp_position - x) > 1e-3:
            continue  # outside the gripper-down reach: IK's closest pose is elsewhere
        reachable += 1
        exact = min(mujoco.mj_geomDistance(m, d, sim.scene.obstacle_geom, g, 1.0, None) for g in geoms)
        planned = float(TOOL.clearance(x[None, :], c, r)[0])
        assert planned <= exact + 1e-3, x  # never claims more room than the meshes leave
        assert exact - planned < 0.04, x  # and not so cautious that close passes become impossible
    assert reachable >= 10
