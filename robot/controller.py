"""Cartesian impedance control of the Panda's TCP at 1 kHz, gripper held down.

    τ = Jᵀ F + N(q)ᵀ τ₀ + b(q, q̇),    F = [K (x_ref − x) + D (ẋ_ref − ẋ) ;  K_r e_R − D_r ω] + Λ ([ẍ_ref; 0] − J̇q̇)

with J the 6×n TCP Jacobian, Λ = (J M⁻¹ Jᵀ)⁻¹ the task-space inertia (used for the acceleration
feed-forward and the dynamically consistent null space N = I − Jᵀ Λ J M⁻¹), e_R the rotation error
to the gripper-down orientation, τ₀ = K_n (q_n − q) − D_n q̇ a weak pull toward a comfortable elbow
posture, and b = ``qfrc_bias`` gravity + Coriolis compensation. Torques are saturated at the
Panda's limits; the unsaturated peak ratio |τ|/τ_max is reported so a run can tell it stayed inside.

K and D are 3×3 matrices so the velocity-demonstration mode can be stiff across a line and free along it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from planner.arrays import FloatArray
from robot._validate import as_number
from robot.exceptions import InvalidGainsError
from robot.model import HOME_Q, JOINT_DAMPING, JOINT_FRICTION, TORQUE_LIMITS
from robot.scene import Scene

# Gripper down, fingers along world y (the home orientation): columns are the TCP axes in the world.
GRIPPER_DOWN = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])
GRIPPER_DOWN.setflags(write=False)
# Nominal TCP mass (kg) and rotational inertia (kg m²) that turn a damping ratio into D = 2ζ√(K m).
NOMINAL_MASS_KG = 3.0
NOMINAL_INERTIA = 0.05
# Upper bounds: the real Panda's Cartesian impedance allows ~3000 N/m and 300 Nm/rad; 5000 N/m
# is the stiffest this 1 ms torque loop was checked to track stably (tests, bench).
MAX_STIFFNESS = 5000.0
MAX_ROTATIONAL_STIFFNESS = 300.0
# Lower bounds: below ~100 N/m a plan's tracking error reaches centimetres and the gripper sags
# off vertical (the compliant demonstration modes set their own zero stiffness, not through gains).
MIN_STIFFNESS = 100.0
MIN_ROTATIONAL_STIFFNESS = 10.0
# Dry friction is compensated with tanh(q̇/0.01): full above 0.01 rad/s, no chatter at rest.
FRICTION_SMOOTHING_RAD_S = 0.01


@dataclass(frozen=True)
class ImpedanceGains:
    """Stiffness (N/m, Nm/rad) and damping ratio of the TCP spring, and the null-space posture gain (Nm/rad).

    Defaults: K = 2000 N/m tracks scenario 1's default plan within 0.2 mm (with the feed-forward
    terms) while a 10 N push still visibly yields 5 mm, as a compliant arm near people should;
    K_r = 150 Nm/rad keeps the gripper within 0.1° of vertical during that plan.

    Example:
        >>> round(ImpedanceGains(stiffness=1500.0).translational_damping, 2)   # N s/m: 2·1·√(1500·3)
        134.16
    """

    stiffness: float = 2000.0
    rotational_stiffness: float = 150.0
    damping_ratio: float = 1.0
    nullspace_stiffness: float = 10.0

    def __post_init__(self) -> None:
        as_number(self.stiffness, "gains.stiffness", MIN_STIFFNESS, MAX_STIFFNESS, InvalidGainsError)
        as_number(
            self.rotational_stiffness,
            "gains.rotational_stiffness",
            MIN_ROTATIONAL_STIFFNESS,
            MAX_ROTATIONAL_STIFFNESS,
            InvalidGainsError,
        )
        as_number(self.damping_ratio, "gains.damping_ratio", 0.1, 2.0, InvalidGainsError)
        as_number(self.nullspace_stiffness, "gains.nullspace_stiffness", 0.0, 50.0, InvalidGainsError)

    @property
    def translational_damping(self) -> float:
        """D = 2ζ√(K m_nominal) in N s/m."""
        return 2.0 * self.damping_ratio * math.sqrt(self.stiffness * NOMINAL_MASS_KG)

    @property
    def rotational_damping(self) -> float:
        """D_r = 2ζ√(K_r I_nominal) in Nm s/rad."""
        return 2.0 * self.damping_ratio * math.sqrt(self.rotational_stiffness * NOMINAL_INERTIA)


# Joint 7 = HOME_Q[6] + yaw must stay inside ±2.8973 rad: the posture turns at most ±2.1 rad.
MAX_POSTURE_YAW = 2.1
_NEAR_AXIS_M = 0.1  # closer than this to the base's vertical axis the bearing is ill-defined


def posture_yaw(dx: float, dy: float, previous: float) -> float:
    """Bearing (rad) of the TCP seen from the base, clamped; ``previous`` when the TCP is near the axis."""
    if dx * dx + dy * dy < _NEAR_AXIS_M * _NEAR_AXIS_M:
        return previous
    return min(max(math.atan2(dy, dx), -MAX_POSTURE_YAW), MAX_POSTURE_YAW)


def _rotation_error_map() -> FloatArray:
    # e(R) = ½ vee(R_d Rᵀ − R R_dᵀ) for the row-major 9-vector of R: a constant 3×9 matrix
    out = np.zeros((3, 9))
    for k in range(9):
        rot = np.zeros(9)
        rot[k] = 1.0
        r = GRIPPER_DOWN @ rot.reshape(3, 3).T
        out[:, k] = 0.5 * np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return out


_ROTATION_ERROR_MAP = _rotation_error_map()


class ImpedanceController:
    """Writes the impedance torques τ (Nm, module docstring) into ``data.ctrl`` after ``mj_step1``.

    ``mj_step1`` leaves the kinematics and the bias forces fresh; ``mj_step2`` then integrates.

    All buffers are allocated once and Λ is never formed: one Cholesky solve of J M⁻¹ Jᵀ serves both
    the acceleration feed-forward and the null-space projection. One :meth:`apply` ≈ 25 µs here.

    Example (hold the home TCP for 0.5 s; :class:`robot.PandaSim` runs this loop for you):
        >>> from planner import load_scenario
        >>> from robot.scene import build_scene
        >>> scene = build_scene(load_scenario("scenario-1"))
        >>> data = mujoco.MjData(scene.model)
        >>> data.qpos[scene.arm_qpos] = HOME_Q
        >>> mujoco.mj_forward(scene.model, data)
        >>> ctl = ImpedanceController(scene, data, ImpedanceGains(stiffness=2000.0))
        >>> x_ref = data.site_xpos[scene.tcp_site].copy()
        >>> for _ in range(500):
        ...     mujoco.mj_step1(scene.model, data)
        ...     ratio = ctl.apply(x_ref, np.zeros(3), None, ctl.stiffness_matrix, ctl.damping_matrix)
        ...     mujoco.mj_step2(scene.model, data)
        >>> bool(np.linalg.norm(data.site_xpos[scene.tcp_site] - x_ref) < 1e-4), ratio < 1   # held, unsaturated
        (True, True)
    """

    def __init__(self, scene: Scene, data: mujoco.MjData, gains: ImpedanceGains) -> None:
        if list(scene.arm_dof) != list(range(7)):
            raise ValueError("the controller assumes the arm's dofs come first (0..6)")  # model invariant
        self.scene = scene
        self.data = data
        nv = scene.model.nv
        self._jac = np.zeros((6, nv))
        self._jac_dot = np.zeros((6, nv))
        # views made once: each attribute access of MjData builds a new array (≈ 1 µs a tick each)
        self._jacp, self._jacr = self._jac[:3], self._jac[3:]
        self._jac_dotp, self._jac_dotr = self._jac_dot[:3], self._jac_dot[3:]
        self._x = data.site_xpos[scene.tcp_site]
        self._xmat = data.site_xmat[scene.tcp_site]
        self._qpos7, self._qvel, self._qvel7 = data.qpos[:7], data.qvel, data.qvel[:7]
        self._bias, self._ctrl7 = data.qfrc_bias, data.ctrl[:7]
        self._base = scene.model.body_pos[scene.base_body]
        self._err = np.zeros(3)
        self._tcp_body = int(scene.model.site_bodyid[scene.tcp_site])
        self._minv_jt = np.zeros((6, nv))  # rows: M⁻¹ Jᵢᵀ
        self._task_inertia_inv = np.zeros((6, 6))  # J M⁻¹ Jᵀ, factorised in place
        self._force = np.zeros(6)
        self._rhs = np.zeros(6)
        self._sol = np.zeros(6)
        self._vref6 = np.zeros(6)
        self._tau0 = np.zeros(nv)
        self._posture = np.array(HOME_Q, dtype=float)
        self._limits = np.array(TORQUE_LIMITS)
        self._neg_limits = -self._limits
        self._ratio = np.zeros(7)
        self.tcp_velocity = np.zeros(6)  # [ẋ, ω] of the last apply()
        self.set_gains(gains)

    def set_gains(self, gains: ImpedanceGains) -> None:
        """Use new gains from the next step on (already validated by :class:`ImpedanceGains`)."""
        self.gains = gains
        self.stiffness_matrix = gains.stiffness * np.eye(3)
        self.damping_matrix = gains.translational_damping * np.eye(3)
        self.stiffness = float(gains.stiffness)  # the same K·I as a scalar: apply's cheaper path
        self.damping = float(gains.translational_damping)
        self._kr = gains.rotational_stiffness
        self._rot_error_map = gains.rotational_stiffness * _ROTATION_ERROR_MAP
        self._dr = gains.rotational_damping
        self._kn = gains.nullspace_stiffness
        self._dn = 2.0 * math.sqrt(gains.nullspace_stiffness * 0.1)  # ζ = 1 on the 0.1 kg m² armature

    def apply(
        self,
        x_ref: FloatArray,
        v_ref: FloatArray,
        a_ref: FloatArray | None,
        stiffness: FloatArray | float,
        damping: FloatArray | float,
        compensate_friction: bool = False,
        line_force: tuple[FloatArray, float] | None = None,
    ) -> float:
        """Compute and saturate τ for this step; returns max |τ_unsaturated| / τ_max over the 7 joints.

        ``stiffness`` and ``damping``: 3×3 (N/m, N s/m), or a float k for the isotropic k·I.

        ``compensate_friction`` adds the joints' known viscous and dry friction at the reference joint
        velocity q̇_ref = J̄ ẋ_ref (plan tracking; the compliant modes keep the friction a hand feels).
        ``line_force`` = (u, f): an external force f·u is pushing the TCP along unit vector u; add the
        force ⊥ u that makes the arm accelerate exactly along u (velocity-demonstration mode), i.e.
        F_c = Λu·a − f·u with a = f / (uᵀΛu), so the arm's cross-coupled inertia does not bend the line.
        """
        m, d = self.scene.model, self.data
        jac, minv_jt, force, a_inv = self._jac, self._minv_jt, self._force, self._task_inertia_inv
        mujoco.mj_jacSite(m, d, self._jacp, self._jacr, self.scene.tcp_site)
        mujoco.mj_solveM(m, d, minv_jt, jac)
        np.matmul(jac, minv_jt.T, out=a_inv)
        qvel = self._qvel
        xdot = jac @ qvel
        self.tcp_velocity = xdot
        x = self._x
        # a scalar gain is K·I: the same numbers as the matrix product, without the 3×3 products
        err = np.subtract(x_ref, x, out=self._err)
        spring = stiffness * err if isinstance(stiffness, float) else stiffness @ err
        np.subtract(v_ref, xdot[:3], out=err)
        force[:3] = spring + (damping * err if isinstance(damping, float) else damping @ err)
        # rotation error to gripper-down, vee(skew(R_d Rᵀ)) ≈ axis·angle, is linear in R's entries
        force[3:] = self._rot_error_map @ self._xmat - self._dr * xdot[3:]
        # elbow posture in the null space: face the TCP, keep the hand's yaw (joint 7 undoes joint 1)
        base = self._base
        posture = self._posture
        yaw = posture_yaw(x[0] - base[0], x[1] - base[1], posture[0])
        posture[0] = yaw
        posture[6] = HOME_Q[6] + yaw
        tau0 = self._tau0
        tau0[:7] = self._kn * (posture - self._qpos7) - self._dn * self._qvel7
        # Λ(ẍ_ref − J M⁻¹ τ₀): feed-forward plus the dynamically consistent null-space projection
        rhs = self._rhs
        np.matmul(minv_jt, tau0, out=rhs)
        # the J̇q̇ term: without it a 0.5 m/s arc lags by ~2 mm (centripetal ≈ v²/r)
        jac_dot = self._jac_dot
        mujoco.mj_jacDot(m, d, self._jac_dotp, self._jac_dotr, x, self._tcp_body)
        rhs += jac_dot @ qvel
        np.negative(rhs, out=rhs)
        if a_ref is not None:
            rhs[:3] += a_ref
        mujoco.mju_cholFactor(a_inv, 1e-10)
        mujoco.mju_cholSolve(self._sol, a_inv, rhs)
        force += self._sol
        if line_force is not None:
            u, f = line_force
            vref = self._vref6
            vref[:3] = u
            mujoco.mju_cholSolve(self._sol, a_inv, vref)  # Λ[:, :3] u
            force += self._sol * (f / float(u @ self._sol[:3]))
            force[:3] -= f * u
        tau = jac.T @ force
        tau += self._bias
        tau += tau0
        if compensate_friction:
            vref = self._vref6
            vref[:3] = v_ref
            vref[3:] = 0.0
            mujoco.mju_cholSolve(self._sol, a_inv, vref)
            qd_ref = self._sol @ minv_jt[:, :7]  # J̄ ẋ_ref with J̄ = M⁻¹ Jᵀ Λ
            tau[:7] += JOINT_DAMPING * qd_ref + JOINT_FRICTION * np.tanh(qd_ref / FRICTION_SMOOTHING_RAD_S)
        arm_tau = tau[:7]
        ratio = self._ratio
        np.abs(arm_tau, out=ratio)
        ratio /= self._limits
        np.clip(arm_tau, self._neg_limits, self._limits, out=self._ctrl7)
        return float(ratio.max())
