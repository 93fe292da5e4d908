"""How far the gripper (not just the TCP point) stays from the obstacle along a path.

With the gripper held down at a fixed yaw, each part of :data:`robot.model.GRIPPER_ENVELOPE` is
an axis-aligned box in the world frame, offset from the TCP. The distance from the sphere
(c, r) to a box with centre b and half extents h is ‖max(|c − b| − h, 0)‖ − r (negative: overlap).
The boxes bound the collision meshes, so the figure errs on the safe side, by up to ~2.5 cm at
the hand's rounded corners (measured against MuJoCo's mesh distances in the tests).
The planner plans against its own envelope, ``planner.model.tool.TOOL`` (these parts plus the held
object); ``tests/robot/test_tool_envelope.py`` checks that it contains these boxes and the meshes.
The forearm and wrist housing (panda_link5/6) are planned against ``planner.model.arm.ARM``, checked by
``tests/robot/test_arm_envelope.py``; a contact of any link is named in the execution report.

Example:
    >>> from planner import load_scenario, plan
    >>> ctx = load_scenario("scenario-1")
    >>> clearance = gripper_clearance(plan(ctx).trajectory.x, ctx.obstacle_center, ctx.obstacle_radius)
    >>> float(clearance.min()) > 0        # the hand never touches the obstacle
    True
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from planner.arrays import FloatArray
from robot.exceptions import InvalidRobotInputError
from robot.model import GRIPPER_ENVELOPE

_OFFSETS = np.array([[0.0, 0.0, (lo + hi) / 2] for _, lo, hi, _, _ in GRIPPER_ENVELOPE])
_HALF = np.array([[hx, hy, (hi - lo) / 2] for _, lo, hi, hx, hy in GRIPPER_ENVELOPE])


def gripper_clearance(points: ArrayLike, center: ArrayLike, radius: float) -> FloatArray:
    """Per TCP point (N, 3): the smallest distance (m) from the sphere's surface to any gripper box."""
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3 or not np.all(np.isfinite(pts)):
        raise InvalidRobotInputError("points", f"expected finite N×3 TCP positions, got shape {pts.shape}")
    c = np.asarray(center, dtype=float)
    boxes = pts[:, None, :] + _OFFSETS[None, :, :]  # N × parts × 3
    outside = np.maximum(np.abs(c - boxes) - _HALF[None, :, :], 0.0)
    clearance: FloatArray = np.linalg.norm(outside, axis=2).min(axis=1) - float(radius)
    return clearance
