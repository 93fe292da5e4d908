"""Where the Panda reaches with its gripper pointing down: a smooth model for the path constraints.

With the gripper held down (the controller's and the IK's fixed orientation) the wrist sits a fixed
height above the TCP, w = x + (0, 0, h). The arm from the shoulder s to that wrist is a two-link
chain, so the wrist is reachable iff r_min ≤ ‖w − s‖ ≤ r_max (folded / stretched), and, right above
the base, the hand collides with the column it would have to hang beside (a floor on the horizontal
distance ρ = ‖(x, y)‖). The model's margin at a TCP point is the soft minimum

    g(x) = softmin_k( r_max − ‖w − s‖,  ‖w − s‖ − r_min,  ρ − ρ_min,  ρ cos β − (x, y)·d,  z_max − z )

(metres; ≥ 0 reachable). The fourth term bounds the bearing φ = atan2(y, x): the hand's fixed yaw
makes joint 7 = 0.785 + φ (the arm is planar, joint 1 = φ), so joint 7's upper limit 2.897 rad
(less the IK's 0.02 margin) caps φ at 120°; past 180° the bearing wraps to −180° and joint 7 is
back in range. The wedge φ ∈ [117°, 186°] (3° inside the cap, 6° past the wrap) is excluded by
this convex-cone term (d: the wedge's mid-direction, β: its half-width; ≈ ρ sin β · Δφ metres from
its edge). The fifth is a ceiling: the model is calibrated up to z = 0.75 m, and higher the
stretched reach shrinks (cold IK failed all round at z = 0.80 m, warm-started IK along a path
2.3 mm short at z = 0.78 m). The soft minimum never exceeds the exact minimum and undercuts it by
at most log(5)/k (3.2 mm at k = 500 /m, ≈ 0 where one bound is clearly nearest). Positions are
relative to the robot base.

The numbers were calibrated from ``robot``'s own gripper-down IK (5500 cold-start solves at random
points of x ∈ [0, 0.9], y ∈ [−0.85, 0.85], z ∈ [0, 0.75]): h = 0.24 m separates reached from
unreached best (the wrist centre, between joints 4 and 6, not the flange 0.21 m above the TCP),
with the raw boundary at r ∈ [0.30, 0.80]; each bound keeps 1 cm inside it (no point the model
accepts failed IK; the margin also covers the spline between the planner's samples and the robot's
warm-started IK along a path). Random strong weights once planned paths overshooting the
waypoint's box behind the base, where only the bearing bound refuses them. The planner cannot import the simulator:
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
from numpy.typing import ArrayLike

from planner._ops import NumpyOps, Ops, safe_norm, soft_min
from planner.arrays import BoolArray, FloatArray
from planner.exceptions import UnreachableContextError
from planner.model.arm import SHOULDER_Z
from planner.model.context import Context

# m outside the model beyond which a start or goal is refused: tests/robot/test_reach.py shows the
# IK fails everywhere beyond it (the model's 1 cm margin + ≤ 1.3 cm scatter of the raw boundary).
# Nearer, the IK may still reach: such a context plans, and its path may leave (objective.reach_slack).
REFUSAL_BAND = 0.025


@dataclass(frozen=True)
class ReachModel:
    """Gripper-down reachability of a TCP point (metres, robot-base frame); maths in the module doc.

    Example:
        >>> m = ReachModel()
        >>> # ‖(0.5, 0, 0.057)‖ − 0.31: nearer folded than stretched
        >>> round(float(m.margin(np.array([[0.5, 0.0, 0.15]]))[0]), 3)
        0.193
    """

    shoulder: tuple[float, float, float] = (0.0, 0.0, SHOULDER_Z)  # joint 2's axis above the base (URDF)
    wrist_above_tcp: float = 0.24  # h: best separation of reached / unreached IK targets (module doc)
    r_min: float = 0.31  # raw IK boundary 0.30 m (wrist folded onto the shoulder) + 1 cm margin
    r_max: float = 0.79  # raw IK boundary 0.80 m (arm stretched) − 1 cm margin
    min_radial: float = 0.12  # IK failed straight above the base (ρ < 0.10 m) at every height tried
    # the excluded bearing wedge [117°, 186°] (module doc): joint 7's limit, found by IK along a circle
    blocked_bearing: float = float(np.radians(151.5))
    blocked_half_width: float = float(np.radians(34.5))
    z_max: float = 0.74  # m: TCP ceiling, 1 cm under the calibrated range (module doc)
    softness: float = 500.0  # k (1/m) of the soft minimum, as for the tool clearance

    def terms(self, ops: Ops, points: tuple[Any, Any, Any]) -> list[Any]:
        """The five bounds' margins (m) per sample, for base-relative TCP components."""
        s = self.shoulder
        r = safe_norm(ops, points[0] - s[0], points[1] - s[1], points[2] + self.wrist_above_tcp - s[2])
        radial = safe_norm(ops, points[0], points[1])
        along = points[0] * np.cos(self.blocked_bearing) + points[1] * np.sin(self.blocked_bearing)
        wedge = radial * np.cos(self.blocked_half_width) - along
        return [self.r_max - r, r - self.r_min, radial - self.min_radial, wedge, self.z_max - points[2]]

    def smooth_margin(self, ops: Ops, points: tuple[Any, Any, Any]) -> Any:
        """The soft-minimum margin g (m) per sample, for base-relative TCP components (either backend)."""
        return soft_min(ops, self.terms(ops, points), self.softness)

    def margin(self, x: ArrayLike, robot_base: ArrayLike = (0.0, 0.0, 0.0)) -> FloatArray:
        """Exact margin (m, the least of the five bounds) per world TCP point of an N×3 array."""
        rel = np.asarray(x, dtype=float) - np.asarray(robot_base, dtype=float)
        out: FloatArray = np.min(np.stack(self.terms(NumpyOps, (rel[..., 0], rel[..., 1], rel[..., 2]))), axis=0)
        return out

    def contains(self, x: ArrayLike, robot_base: ArrayLike = (0.0, 0.0, 0.0)) -> BoolArray:
        """Boolean mask: which world TCP points of an N×3 array the model calls reachable gripper-down."""
        return self.margin(x, robot_base) >= 0.0

    def shortfall(self, point: ArrayLike, robot_base: ArrayLike = (0.0, 0.0, 0.0)) -> tuple[float, str]:
        """(how far, m, the world TCP ``point`` lies outside the model (≤ 0: inside), which bound it breaks).

        Example:
            >>> far, why = GRIPPER_DOWN_REACH.shortfall([3.0, 0.0, 0.2])
            >>> round(far, 2), why
            (2.21, 'beyond the stretched arm')
        """
        rel = np.asarray(point, dtype=float) - np.asarray(robot_base, dtype=float)
        terms = [float(t) for t in self.terms(NumpyOps, (rel[0], rel[1], rel[2]))]
        k = int(np.argmin(terms))
        return -terms[k], _BOUNDS[k]


_BOUNDS = (  # what each of ReachModel.terms' five bounds means when broken
    "beyond the stretched arm",
    "too close to the shoulder for the folded arm",
    "too close above the base, beside its column",
    "behind the base, at a bearing joint 7's limit does not allow",
    "above the highest TCP the arm reaches",
)


GRIPPER_DOWN_REACH = ReachModel()


def require_reachable(context: Context) -> None:
    """Refuse a context whose start or goal lies more than REFUSAL_BAND outside the model.

    Raises :class:`planner.exceptions.UnreachableContextError` naming the point and the bound it
    breaks, in the words the robot uses when its IK fails there.

    Example:
        >>> from planner import load_scenario
        >>> require_reachable(load_scenario("scenario-1"))   # every study scenario is reachable
    """
    for name in ("start", "goal"):
        point = getattr(context, name)
        far, why = GRIPPER_DOWN_REACH.shortfall(point, context.robot_base)
        if far > REFUSAL_BAND:
            distance = f"{far:.2f} m" if far >= 0.1 else f"{100 * far:.1f} cm"
            raise UnreachableContextError(
                name, (float(point[0]), float(point[1]), float(point[2])), f"{distance} {why}"
            )
