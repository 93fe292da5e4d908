"""Where the Panda reaches with its gripper pointing down: a smooth model for the path constraints.

With the gripper held down (the controller's and the IK's fixed orientation) the wrist sits a fixed
height above the TCP, w = x + (0, 0, h). The arm from the shoulder s to that wrist is a two-link
chain, so the wrist is reachable iff r_min ≤ ‖w − s‖ ≤ r_max (folded / stretched), and, right above
the base, the hand collides with the column it would have to hang beside (a floor on the horizontal
distance ρ = ‖(x, y)‖). The model's margin at a TCP point is the soft minimum

    g(x) = softmin_k( r_max − ‖w − s‖,  ‖w − s‖ − r_min,  ρ − ρ_min )   (metres; ≥ 0 reachable),

which never exceeds the exact minimum and undercuts it by at most log(3)/k (2.2 mm at k = 500 /m,
≈ 0 where one bound is clearly nearest). Positions are relative to the robot base.

The numbers were calibrated from ``robot``'s own gripper-down IK (5500 cold-start solves at random
points of x ∈ [0, 0.9], y ∈ [−0.85, 0.85], z ∈ [0, 0.75]): h = 0.24 m separates reached from
unreached best (the wrist centre, between joints 4 and 6, not the flange 0.21 m above the TCP),
with the raw boundary at r ∈ [0.30, 0.80]; each bound keeps 1 cm inside it (no point the model
accepts failed IK; the margin also covers the spline between the planner's samples and the robot's
warm-started IK along a path). The planner cannot import the simulator:
``tests/robot/test_reach.py`` ties the model to the IK.

Example:
    >>> import numpy as np
    >>> ok = GRIPPER_DOWN_REACH.contains(np.array([[0.5, 0.0, 0.15], [0.289, 0.044, 0.093]]))
    >>> ok.tolist()   # in front of the base; too close and low (wrist against the shoulder)
    [True, False]
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from planner._ops import NumpyOps, safe_norm, soft_min


@dataclass(frozen=True)
class ReachModel:
    """Gripper-down reachability of a TCP point (metres, robot-base frame); maths in the module doc.

    Example:
        >>> m = ReachModel()
        >>> round(float(m.margin(np.array([[0.5, 0.0, 0.15]]))[0]), 3)   # ‖(0.5, 0, 0.057)‖ − 0.31: nearer folded than stretched
        0.193
    """

    shoulder: tuple[float, float, float] = (0.0, 0.0, 0.333)  # joint 2's axis above the base (URDF)
    wrist_above_tcp: float = 0.24  # h: best separation of reached / unreached IK targets (module doc)
    r_min: float = 0.31  # raw IK boundary 0.30 m (wrist folded onto the shoulder) + 1 cm margin
    r_max: float = 0.79  # raw IK boundary 0.80 m (arm stretched) − 1 cm margin
    min_radial: float = 0.12  # IK failed straight above the base (ρ < 0.10 m) at every height tried
    softness: float = 500.0  # k (1/m) of the soft minimum, as for the tool clearance

    def terms(self, ops: Any, points: tuple[Any, Any, Any]) -> list[Any]:
        """The three bounds' margins (m) per sample, for base-relative TCP components."""
        s = self.shoulder
        r = safe_norm(ops, points[0] - s[0], points[1] - s[1], points[2] + self.wrist_above_tcp - s[2])
        radial = safe_norm(ops, points[0], points[1])
        return [self.r_max - r, r - self.r_min, radial - self.min_radial]

    def smooth_margin(self, ops: Any, points: tuple[Any, Any, Any]) -> Any:
        """The soft-minimum margin g (m) per sample, for base-relative TCP components (either backend)."""
        return soft_min(ops, self.terms(ops, points), self.softness)

    def margin(self, x: np.ndarray, robot_base: Any = (0.0, 0.0, 0.0)) -> np.ndarray:
        """Exact margin (m, the least of the three bounds) per world TCP point of an N×3 array."""
        rel = np.asarray(x, dtype=float) - np.asarray(robot_base, dtype=float)
        return np.min(np.stack(self.terms(NumpyOps, (rel[..., 0], rel[..., 1], rel[..., 2]))), axis=0)

    def contains(self, x: np.ndarray, robot_base: Any = (0.0, 0.0, 0.0)) -> np.ndarray:
        """Boolean mask: which world TCP points of an N×3 array the model calls reachable gripper-down."""
        return self.margin(x, robot_base) >= 0.0


GRIPPER_DOWN_REACH = ReachModel()
