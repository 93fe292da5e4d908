"""The carried tool: the Panda hand, its fingers and the held object, as boxes around the TCP.

The gripper is always held pointing down at one yaw (fingers along world y: the controller's
joint 7 undoes joint 1), so in the world frame each part is an axis-aligned box at a fixed offset
from the TCP point x. Part i spans x ± (a_i, b_i) horizontally and x_z + [z_lo_i, z_hi_i]
vertically. Its distance to the obstacle centre c is the Euclidean distance to a convex set,

    d_i(x) = ‖max(|c − m_i(x)| − h_i, 0)‖,   m_i = x + (0, 0, (z_lo_i + z_hi_i)/2),

which is continuously differentiable wherever the centre is outside the box (everywhere a
feasible path can be, since the sphere's radius is > 0). The planner's constraint is one smooth
clearance per sample, the soft minimum over the parts' clearances q_i = d_i − r,

    q̃ = q_0 − (1/k) log Σ_i e^{−k (q_i − q_0)}   (q_0: the first part's, for numerical range),

which never exceeds min_i q_i and undercuts it by at most log(n)/k (≈ 2.8 mm for four parts,
k = 500 /m; ≈ 0 where one part is clearly nearest). A hard min has kinks where two parts are
equally near; one row per part quadrupled SLSQP's constraint count (≈ 10× its time). The tool's
lowest point, x_z + min_i z_lo_i, stays above the table.

The planner cannot import the simulator; ``tests/robot/test_tool_envelope.py`` checks that these
boxes contain the robot's real collision meshes and ``robot.model.GRIPPER_ENVELOPE``.

Example:
    >>> import numpy as np
    >>> q = TOOL.clearance(np.array([[0.5, 0.0, 0.40]]), np.array([0.5, 0.0, 0.12]), 0.12)
    >>> round(float(q[0]), 3)   # 0.40 − 0.02 (object below the TCP) − 0.24 (top of the sphere)
    0.14
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from planner._ops import NumpyOps, Ops, safe_norm, soft_min
from planner.arrays import FloatArray


@dataclass(frozen=True)
class ToolPart:
    """One box of the tool, in metres relative to the TCP (world axes, gripper down).

    ``z_low``/``z_high``: bottom and top above the TCP (negative: below it); ``half_x``/``half_y``:
    half extents along world x and y.

    Example:
        >>> held = TOOL.parts[0]   # the carried object, centred on the TCP
        >>> held.name, held.offset, held.half
        ('object', 0.0, (0.02, 0.02, 0.02))
    """

    name: str
    z_low: float
    z_high: float
    half_x: float
    half_y: float

    @property
    def offset(self) -> float:
        """Height of the box centre above the TCP (m)."""
        return 0.5 * (self.z_low + self.z_high)

    @property
    def half(self) -> tuple[float, float, float]:
        """Half extents (x, y, z) in metres."""
        return self.half_x, self.half_y, 0.5 * (self.z_high - self.z_low)


@dataclass(frozen=True)
class ToolEnvelope:
    """The carried tool as boxes around the TCP; see the module docstring for the maths.

    Example:
        >>> round(TOOL.depth, 3)   # how far the tool reaches below the TCP (m)
        0.02
    """

    parts: tuple[ToolPart, ...]
    softness: float = 500.0  # k in 1/m of :meth:`smooth_clearance`: ≤ 2.8 mm below the exact min

    @property
    def depth(self) -> float:
        """How far the tool's lowest point lies below the TCP (m, ≥ 0)."""
        return max(0.0, -min(p.z_low for p in self.parts))

    def part_distances(self, ops: Ops, points: tuple[Any, Any, Any], center: tuple[Any, Any, Any]) -> list[Any]:
        """Per part, the distance (m) from the sphere centre to the box at each TCP sample (≥ 0)."""
        out = []
        for part in self.parts:
            m = (points[0], points[1], points[2] + part.offset)
            gaps = [ops.maximum(ops.abs(c - mi) - h, 0.0 * mi) for c, mi, h in zip(center, m, part.half, strict=True)]
            out.append(safe_norm(ops, *gaps))
        return out

    def smooth_clearance(
        self, ops: Ops, points: tuple[Any, Any, Any], center: tuple[Any, Any, Any], radius: Any
    ) -> Any:
        """The soft minimum q̃ (m) over the parts' clearances from the sphere, per sample (module doc)."""
        return soft_min(ops, [d - radius for d in self.part_distances(ops, points, center)], self.softness)

    def clearance(self, x: ArrayLike, center: ArrayLike, radius: float) -> FloatArray:
        """Per TCP point of an N×3 array: the smallest distance (m) from the sphere's surface to the tool."""
        p = np.asarray(x, dtype=float)
        c = np.asarray(center, dtype=float)
        distances = self.part_distances(NumpyOps, (p[..., 0], p[..., 1], p[..., 2]), (c[0], c[1], c[2]))
        out: FloatArray = np.min(np.stack(distances), axis=0) - float(radius)
        return out


# Dimensions, m, with the gripper pointing down and the fingers opening along world y. The hand,
# fingers and wrist were measured here as the bounding boxes of the example-robot-data collision
# meshes at the TCP (panda_hand_tcp, 10.34 cm below the flange), each rounded UP by 2 mm so a
# re-exported mesh or a few-mm controller error cannot reach outside them.
TOOL = ToolEnvelope(
    parts=(
        # The carried object: the fingers hold a 4 cm item (2 cm opening per finger, robot.model),
        # centred on the TCP, so it hangs 2 cm below it: the tool's lowest point.
        ToolPart("object", -0.020, 0.020, 0.020, 0.020),
        # Finger pads reach 1 cm below the TCP; opened 2 cm each plus their own width in y.
        ToolPart("fingers", -0.012, 0.047, 0.013, 0.048),
        # The hand housing (panda_hand): 6.4 cm deep in x, 20.8 cm wide along the finger axis.
        ToolPart("hand", 0.035, 0.131, 0.034, 0.106),
        # The wrist flange (panda_link7), rigid with the hand: joint 7 turns both together.
        ToolPart("wrist", 0.102, 0.160, 0.046, 0.090),
    )
)
