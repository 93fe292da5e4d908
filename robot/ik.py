"""Gripper-down inverse kinematics of the Panda TCP: damped least squares on MuJoCo Jacobians.

Each iteration solves  Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e  for the 6-D error e = [p* − p ; e_R], adds a
null-space step toward a comfortable posture, and clips q to the joint limits (less a small
margin). Iterations are capped; an unreachable target returns the closest pose found with
``reached = False`` and the remaining distance — never an exception, so a drag gizmo can follow
the closest pose. :func:`require_reachable` turns that into :class:`UnreachableTargetError`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from planner.arrays import FloatArray
from robot._validate import as_point
from robot.controller import GRIPPER_DOWN, posture_yaw
from robot.exceptions import UnreachableTargetError
from robot.model import FINGER_OPENING_M, HOME_Q
from robot.scene import Scene

POSITION_TOLERANCE_M = 1e-4
ORIENTATION_TOLERANCE_RAD = 1e-3
REACHED_POSITION_M = 1e-3  # "reached" if within 1 mm (the drag gizmo's visible precision)
LIMIT_MARGIN_RAD = 0.02  # stay this far inside each joint limit so the controller has room
_DAMPING = 0.05  # λ: keeps steps bounded near singular stretched poses


@dataclass(frozen=True)
class IKResult:
    """Joint vector (7, rad) and how well it reaches the target (m, rad): what :meth:`PandaIK.solve` returns.

    ``reached``: position error < REACHED_POSITION_M and orientation error < 10 × ORIENTATION_TOLERANCE_RAD.
    """

    q: FloatArray
    reached: bool
    position_error_m: float
    orientation_error_rad: float
    iterations: int


def comfortable_posture(target: FloatArray, base: FloatArray) -> FloatArray:
    """HOME_Q turned to face ``target``: joint 1 points the arm at it, joint 7 keeps the hand's yaw."""
    yaw = posture_yaw(target[0] - base[0], target[1] - base[1], 0.0)
    q = np.array(HOME_Q, dtype=float)
    q[0] = yaw
    q[6] = HOME_Q[6] + yaw
    return q


class PandaIK:
    """IK solver with its own ``MjData`` (never disturbs a running simulation).

    Targets are TCP positions in the world frame (m); the orientation is always gripper-down. Each
    iteration takes the damped least-squares step Δq = Jᵀ(J Jᵀ + λ²I)⁻¹e of the module docstring.
    ``joint_limits`` (low, high; 7 rad each) narrows the Panda's ranges, e.g. to an FR3's
    (:data:`robot.franka.limits.FR3_JOINT_LIMITS`, same kinematics, other limits).

    Example:
        >>> from planner import load_scenario
        >>> from robot.scene import build_scene
        >>> ik = PandaIK(build_scene(load_scenario("scenario-1")))
        >>> result = ik.solve([0.5, 0.2, 0.15])
        >>> result.reached, result.position_error_m < 1e-3, result.q.shape
        (True, True, (7,))
    """

    def __init__(
        self,
        scene: Scene,
        max_iterations: int = 200,
        joint_limits: tuple[FloatArray, FloatArray] | None = None,
    ) -> None:
        self.scene = scene
        self.max_iterations = max_iterations
        self._data = mujoco.MjData(scene.model)
        m = scene.model
        joint_ids = m.dof_jntid[scene.arm_dof]
        low, high = m.jnt_range[joint_ids, 0], m.jnt_range[joint_ids, 1]
        if joint_limits is not None:  # another arm on the same kinematics (the FR3): both ranges must hold
            low, high = np.maximum(low, joint_limits[0]), np.minimum(high, joint_limits[1])
        self._low = low + LIMIT_MARGIN_RAD
        self._high = high - LIMIT_MARGIN_RAD
        self._jac = np.zeros((6, m.nv))

    def tcp_pose(self, q: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Forward kinematics: TCP position (3,) and rotation matrix (3, 3) for joints ``q``."""
        d, s = self._data, self.scene
        d.qpos[s.arm_qpos] = q
        d.qpos[s.finger_qpos] = FINGER_OPENING_M
        mujoco.mj_kinematics(s.model, d)
        return d.site_xpos[s.tcp_site].copy(), d.site_xmat[s.tcp_site].reshape(3, 3).copy()

    def solve(self, target: Sequence[float] | FloatArray, q_init: FloatArray | None = None) -> IKResult:
        """Joints that put the TCP at ``target`` (world, m) with the gripper down, starting from ``q_init``."""
        target = as_point(target, "target")
        m, d, s = self.scene.model, self._data, self.scene
        base = m.body_pos[s.base_body]
        posture = comfortable_posture(target, base)
        q = posture.copy() if q_init is None else np.clip(np.asarray(q_init, dtype=float), self._low, self._high)
        best = (math.inf, q.copy(), math.inf)
        jac = self._jac
        iterations = 0
        while iterations < self.max_iterations:
            iterations += 1
            d.qpos[s.arm_qpos] = q
            d.qpos[s.finger_qpos] = FINGER_OPENING_M
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            p = d.site_xpos[s.tcp_site]
            rot = d.site_xmat[s.tcp_site].reshape(3, 3)
            err = np.concatenate([target - p, 0.5 * np.cross(rot.T, GRIPPER_DOWN.T).sum(axis=0)])
            pos_err, rot_err = float(np.linalg.norm(err[:3])), float(np.linalg.norm(err[3:]))
            if pos_err + 0.1 * rot_err < best[0] + 0.1 * best[2]:
                best = (pos_err, q.copy(), rot_err)
            if pos_err < POSITION_TOLERANCE_M and rot_err < ORIENTATION_TOLERANCE_RAD:
                break
            mujoco.mj_jacSite(m, d, jac[:3], jac[3:], s.tcp_site)
            j = jac[:, s.arm_dof]
            jjt = j @ j.T + _DAMPING**2 * np.eye(6)
            dq = j.T @ np.linalg.solve(jjt, err)
            # null-space pull toward the comfortable posture resolves the elbow's redundancy
            null = np.eye(7) - np.linalg.pinv(j, rcond=1e-4) @ j
            dq += null @ (0.1 * (posture - q))
            step = float(np.max(np.abs(dq)))
            if step > 0.3:  # cap the step: DLS jumps far when the target is out of reach
                dq *= 0.3 / step
            q = np.clip(q + dq, self._low, self._high)
        pos_err, q_best, rot_err = best
        return IKResult(
            q=q_best,
            reached=pos_err < REACHED_POSITION_M and rot_err < 10 * ORIENTATION_TOLERANCE_RAD,
            position_error_m=pos_err,
            orientation_error_rad=rot_err,
            iterations=iterations,
        )

    def require_reachable(
        self, target: Sequence[float] | FloatArray, q_init: FloatArray | None = None, what: str = "target"
    ) -> IKResult:
        """Like :meth:`solve` but raise :class:`UnreachableTargetError` if the target is not reached."""
        result = self.solve(target, q_init)
        if not result.reached:
            raise UnreachableTargetError(what, result.position_error_m)
        return result
