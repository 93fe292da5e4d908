"""The Panda's forearm and wrist around a gripper-down TCP: boxes the plans keep off the obstacle.

The gripper-down IK and the controller's null-space posture keep joints 3 and 5 at zero (measured on
every pose of ``robot``'s IK), so the arm lies in the vertical plane through the base and the TCP.
In that plane (ρ: horizontal distance from the base axis, z: height) the wrist joint (joint 6) is
rigid with the hand, W = TCP + (−0.088 ρ̂, +0.21 ẑ), and the elbow (joint 4) closes the triangle
shoulder S = (0, 0.333) – elbow E – wrist W with sides |SE| = √(0.316² + 0.0825²) and
|EW| = √(0.384² + 0.0825²) (URDF), elbow up:

    E = S + a ê + √(|SE|² − a²) ê⊥,   a = (d² + |SE|² − |EW|²) / (2d),   d = |W − S|, ê = (W − S)/d.

Each link is then a box fixed in its own frame, so its distance to the obstacle centre c is the
Euclidean distance to a box, as for :mod:`planner.model.tool`, after rotating c into that frame:

- ``forearm`` (panda_link5) in the frame (e₁ = (E − W)/|EW|, lateral ŷ, e₁ × ŷ) at W;
- ``wrist`` (panda_link6) in the frame (−ρ̂, ŷ, ẑ) at the TCP (rigid with the hand).

The box bounds are the link's collision-mesh extents over 300 IK poses (``tests/robot/
test_arm_envelope.py`` holds them against the meshes), rounded out by 3 mm. While the controller
tracks a plan, joints 3 and 5 drift up to 0.035 rad from zero (measured on the plan that grazed),
which moves the forearm by < 1 cm; the planner's 1 cm clearance margin (``ROBOT.margin``) covers
it. The boxes' corners stand ≈ 2 cm off the real forearm where it passes the bag, a cost paid only
on low far-side passes. Not modelled: panda_link4 (the elbow, the last 0.12 m of the forearm's
0.39 m) and the upper arm, always ≥ 0.27 m from the wrist toward the shoulder; a plan that passes
a very large obstacle low on its far side could still touch them, and the robot's contact report
names the link (``robot.contacts``).

Example:
    >>> import numpy as np
    >>> from planner._ops import NumpyOps
    >>> w, e = elbow_and_wrist(NumpyOps, (np.array([0.5]), np.array([0.0]), np.array([0.1])))
    >>> [round(float(v[0]), 3) for v in w], round(float(np.linalg.norm(np.ravel(e) - [0, 0, 0.333])), 4)
    ([0.412, 0.0, 0.31], 0.3266)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from planner._ops import NumpyOps, Ops, safe_norm
from planner.arrays import FloatArray

SHOULDER_Z = 0.333  # m: joint 2 above the base
UPPER_ARM = float(np.hypot(0.316, 0.0825))  # m: joint 2 → joint 4 (URDF offsets)
FOREARM = float(np.hypot(0.384, 0.0825))  # m: joint 4 → joint 6
WRIST_BACK, WRIST_UP = 0.088, 0.21  # m: joint 6 from the TCP, toward the base and up (gripper down)


def elbow_and_wrist(ops: Ops, points: tuple[Any, Any, Any]) -> tuple[tuple[Any, Any, Any], tuple[Any, Any, Any]]:
    """Wrist W and elbow E (base-relative x, y, z components) for base-relative TCP points."""
    rho = safe_norm(ops, points[0], points[1])
    ux, uy = points[0] / rho, points[1] / rho  # outward horizontal unit
    rho_w, z_w = rho - WRIST_BACK, points[2] + WRIST_UP - SHOULDER_Z
    d = safe_norm(ops, rho_w, z_w)
    # a fully stretched or folded arm has no triangle: clamp (the reach model keeps plans away)
    a = (d * d + UPPER_ARM**2 - FOREARM**2) / (2 * d)
    h = ops.sqrt(ops.maximum(UPPER_ARM**2 - a * a, 1e-8))
    rho_e, z_e = (a * rho_w - h * z_w) / d, (a * z_w + h * rho_w) / d  # S + a ê + h ê⊥
    wrist = (ux * rho_w, uy * rho_w, z_w + SHOULDER_Z)
    elbow = (ux * rho_e, uy * rho_e, z_e + SHOULDER_Z)
    return wrist, elbow


@dataclass(frozen=True)
class LinkBox:
    """A link as a box in its frame: ``low``/``high`` along the frame's three axes (m).

    Its distance to a point r (in the frame) is ‖max(|r − m| − h, 0)‖ with centre m = (low + high)/2
    and half extents h = (high − low)/2, 0 inside the box.

    Example:
        >>> cube = LinkBox("cube", (-0.1, -0.1, -0.1), (0.1, 0.1, 0.1))
        >>> [round(float(d), 3) for d in cube.distance(NumpyOps, (np.array([0.4]), np.zeros(1), np.zeros(1)))]
        [0.3]
    """

    name: str
    low: tuple[float, float, float]
    high: tuple[float, float, float]

    def distance(self, ops: Ops, rel: tuple[Any, Any, Any]) -> Any:
        """Distance (m) from a point given in the frame (three components) to the box (≥ 0)."""
        gaps = []
        for r, lo, hi in zip(rel, self.low, self.high, strict=True):
            mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
            gaps.append(ops.maximum(ops.abs(r - mid) - half, 0.0 * r))
        return safe_norm(ops, *gaps)


@dataclass(frozen=True)
class ArmEnvelope:
    """The forearm and wrist boxes around a gripper-down TCP; see the module docstring for the maths.

    Example:
        >>> q = ARM.clearance(np.array([[0.5, 0.0, 0.10]]), np.array([0.5, 0.0, -0.5]), 0.1)
        >>> bool(q[0] > 0.5)   # an obstacle under the table is far from the forearm
        True
    """

    forearm: LinkBox
    wrist: LinkBox

    def frames(
        self, ops: Ops, points: tuple[Any, Any, Any], center: tuple[Any, Any, Any]
    ) -> list[tuple[LinkBox, tuple[Any, Any, Any]]]:
        """Each box with the obstacle centre in its frame (base-relative points and centre)."""
        (wx, wy, wz), (ex, ey, ez) = elbow_and_wrist(ops, points)
        rho = safe_norm(ops, points[0], points[1])
        ux, uy = points[0] / rho, points[1] / rho
        lx, ly = -uy, ux  # lateral: horizontal, perpendicular to the arm's plane
        fx, fy, fz = ex - wx, ey - wy, ez - wz
        length = safe_norm(ops, fx, fy, fz)
        fx, fy, fz = fx / length, fy / length, fz / length
        nx, ny, nz = fy * 0.0 - fz * ly, fz * lx - fx * 0.0, fx * ly - fy * lx  # e₁ × lateral
        cw = (center[0] - wx, center[1] - wy, center[2] - wz)
        in_forearm = (
            fx * cw[0] + fy * cw[1] + fz * cw[2],
            lx * cw[0] + ly * cw[1],
            nx * cw[0] + ny * cw[1] + nz * cw[2],
        )
        ct = (center[0] - points[0], center[1] - points[1], center[2] - points[2])
        in_wrist = (-(ux * ct[0] + uy * ct[1]), lx * ct[0] + ly * ct[1], ct[2])
        return [(self.forearm, in_forearm), (self.wrist, in_wrist)]

    def distances(self, ops: Ops, points: tuple[Any, Any, Any], center: tuple[Any, Any, Any]) -> list[Any]:
        """Per box, the distance (m) from the obstacle centre at each base-relative TCP sample."""
        return [box.distance(ops, rel) for box, rel in self.frames(ops, points, center)]

    def clearance(
        self, x: ArrayLike, center: ArrayLike, radius: float, robot_base: ArrayLike = (0.0, 0.0, 0.0)
    ) -> FloatArray:
        """Per world TCP point of an N×3 array: the least distance (m) from the sphere to the boxes."""
        base = np.asarray(robot_base, dtype=float)
        rel = np.asarray(x, dtype=float) - base
        c = np.asarray(center, dtype=float) - base
        d = self.distances(NumpyOps, (rel[..., 0], rel[..., 1], rel[..., 2]), (c[0], c[1], c[2]))
        out: FloatArray = np.min(np.stack(d), axis=0) - float(radius)
        return out


# Extents (m) of the links' collision meshes in their frames over 300 gripper-down IK poses spread
# over the reach model (frame axes as in ArmEnvelope.frames), each rounded out by 3 mm. The elbow and
# wrist points of elbow_and_wrist matched MuJoCo's joint 4 and joint 6 to < 0.7 mm on those poses.
ARM = ArmEnvelope(
    forearm=LinkBox("forearm", (-0.055, -0.058, -0.112), (0.268, 0.133, 0.054)),  # measured [−0.052, 0.265] …
    wrist=LinkBox("wrist", (-0.047, -0.059, 0.156), (0.139, 0.047, 0.295)),  # measured [−0.044, 0.136] …
)
