"""The one control thread of a real arm: a long-lived franky Cartesian impedance tracker, fed each cycle.

franky runs the 1 kHz torque loop in C++ (``CartesianImpedanceTracker``); this thread, every
:data:`PERIOD_S`, reads the robot's state, and per mode sets the tracker's target (and, on a mode
change, its gains, :func:`robot.franka.impedance.mode_impedance`):

- hold: the point (and wrist orientation) where the hold began;
- kinesthetic: the TCP itself (K = 0: transparent), or a virtual hand's point at most
  HAND_REACH_M = :data:`robot.modes.MAX_HAND_FORCE` / :data:`robot.modes.HAND_STIFFNESS` away;
- velocity: a set point on the line (pulled at most :data:`robot.modes.MAX_LINE_PULL_M` toward it,
  as :class:`robot.modes.LineGuide`), moved along it toward a virtual hand's projection;
- execute: the plan's x*(t), ẋ*(t), ẍ*(t) (feed-forward twist and acceleration) at the robot's own
  clock t (so a simulator slower than real time is tracked in its time), each phase (the
  approach, then the plan) followed by a hold at its end point.

Times are the robot's timestamps (``state.time``); a state older than :data:`STALE_S` of wall
time means the link is gone. Faults end the phase in a safe hold and are kept in :attr:`fault`.
The TCP lies ``tcp_offset_m`` below franky's end-effector frame along the tool's z axis:
x_tcp = x_ee + R_ee (0, 0, offset).

Example (an arm needs a server; tests/robot/test_franka_*.py run this against franky-sim):
    >>> round(HAND_REACH_M, 3), STALE_S
    (0.1, 0.5)
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from planner.arrays import FloatArray
from planner.model import GRIPPER_DOWN_REACH
from robot.controller import ImpedanceGains
from robot.exceptions import ArmFaultError, ConnectionLostError, StopRequestedError, WorkspaceExitError
from robot.franka.connection import fault_from
from robot.franka.impedance import mode_impedance
from robot.franka.limits import TORQUE_LIMITS_NM
from robot.modes import HAND_STIFFNESS, MAX_HAND_FORCE, MAX_LINE_PULL_M, Mode
from robot.recorder import TcpRecorder
from robot.reference import TrajectoryReference
from robot.tracking import ExecutionTracker

PERIOD_S = 0.002  # wall seconds between target updates (franky interpolates nothing: keep it short)
LEAD_S = 0.002  # a target is used from the next cycle on: aim this far ahead on the plan
STALE_S = 0.5  # wall seconds without a new robot state: the connection is lost
SAMPLE_S = 0.01  # recording and executed-path period (robot time): 100 Hz, as the simulator
HAND_REACH_M = MAX_HAND_FORCE / HAND_STIFFNESS  # the virtual hand's spring saturates there (30 N)
MAX_TRACKING_ERROR_M = 0.05  # farther off its plan the arm is blocked or pushed: stop
REACH_TOLERANCE_M = 0.02  # measured TCP may leave the reach model by this much (tracking error)
GRIPPER_DOWN_QUAT = np.array([1.0, 0.0, 0.0, 0.0])  # x, y, z, w: tool z down, tool x along world x


@dataclass
class Phase:
    """One tracked reference: the approach (``tracker`` None: not reported) or the plan."""

    ref: TrajectoryReference
    settle_s: float
    tracker: ExecutionTracker | None = None
    executed: TcpRecorder = field(default_factory=TcpRecorder)
    turn: Slerp | None = None  # wrist orientation from the arm's to gripper-down (approach only)
    t0: float | None = None  # robot time (s) of the phase's first cycle
    last_sample: float = -1.0  # robot time (s) of the last executed-path sample; < 0: none yet


class ControlLoop:
    """Owns the franky tracker of one connected ``robot`` (module doc); the arm's methods post requests."""

    def __init__(self, franky: Any, robot: Any, gains: ImpedanceGains, tcp_offset_m: float) -> None:
        self._franky, self._robot, self.gains, self.offset = franky, robot, gains, tcp_offset_m
        self.lock = threading.Lock()
        self.mode: Mode = "hold"
        self.hand: FloatArray | None = None
        self.line: tuple[FloatArray, FloatArray] | None = None  # a point on it and its unit direction
        self.phases: list[Phase] = []
        self.table_height = 0.0
        self.stop_requested = False
        self.fault: ArmFaultError | None = None  # raised once, by the arm's next call
        self.terminal: ArmFaultError | None = None  # what ended the thread: every later call raises it
        self.done = threading.Event()
        self.recorder = TcpRecorder()
        self.last_record = -math.inf
        self._dirty = True
        self._closing = False
        state = robot.state
        self.t_robot = float(state.time.to_sec())
        self.tcp, self.rotation = self._tcp_pose(state)
        self.q: FloatArray = np.array(state.q, dtype=float)
        self.tcp_speed = 0.0
        self.hold_point, self.hold_rotation = self.tcp.copy(), self.rotation
        self._wall_of_state = time.perf_counter()
        self._tracker = self._new_tracker()
        self.thread = threading.Thread(target=self._run, name="franka-control", daemon=True)
        self.thread.start()

    # ---- requests (any thread, under self.lock) ---------------------------------------------
    def set_mode(self, mode: Mode) -> None:
        """Switch to ``mode`` at the current TCP (hold: hold here); call with the lock held."""
        self.mode = mode
        self.hold_point, self.hold_rotation = self.tcp.copy(), self.rotation
        self._dirty = True

    def close(self) -> None:
        """End the thread and let the arm come to rest under franky's torque stop (then it idles)."""
        self._closing = True
        self.thread.join(timeout=5.0)
        try:
            self._tracker.stop()
        except Exception:  # the link may already be gone: nothing left to stop
            pass

    # ---- the loop ---------------------------------------------------------------------------
    def _new_tracker(self) -> Any:
        k, d = mode_impedance("hold", self.gains)
        gains = self._franky.CartesianImpedanceGains()
        gains.stiffness, gains.damping = k, d
        return self._franky.CartesianImpedanceTracker(self._robot, gains=gains, period=PERIOD_S)

    def _run(self) -> None:
        while not self._closing:
            try:
                if self._tracker.tick() is None:
                    self._robot.join_motion(timeout=1.0)  # raises what ended the control
                    raise ConnectionLostError("the arm's control loop ended without an error; connect again")
                self._cycle(self._robot.state)
            except Exception as exc:  # franky's exceptions, and ours from _cycle
                fault = exc if isinstance(exc, ArmFaultError) else fault_from(exc, self._tcp_tuple())
                if not self._recover(fault):
                    return

    def _recover(self, fault: ArmFaultError) -> bool:
        """After a fault: hold again if the arm is there, then publish the fault. False: the arm is gone.

        A reflex is recovered (libfranka's automatic error recovery) and a new tracker holds where the
        arm stopped (it does not move), before the execution waiting for it raises.
        """
        alive = not isinstance(fault, ConnectionLostError)
        if alive:
            try:
                self._robot.recover_from_errors()
                state = self._robot.state
                self._tracker = self._new_tracker()
                with self.lock:
                    self.tcp, self.rotation = self._tcp_pose(state)
                    self.set_mode("hold")
                self._wall_of_state = time.perf_counter()
            except Exception as exc:
                alive = False
                fault = type(fault)(f"{fault} (automatic recovery failed: {exc}; clear the error in Desk)", fault.tcp)
        with self.lock:
            self.fault, self.phases = fault, []
            if not alive:
                self.terminal = fault
                self.mode = "hold"
            self.done.set()
        return alive

    def _tcp_pose(self, state: Any) -> tuple[FloatArray, Rotation]:
        pose = state.O_T_EE
        rot = Rotation.from_quat(np.array(pose.quaternion, dtype=float))
        tcp: FloatArray = np.array(pose.translation, dtype=float) + rot.apply([0.0, 0.0, self.offset])
        return tcp, rot

    def _tcp_tuple(self) -> tuple[float, float, float]:
        return float(self.tcp[0]), float(self.tcp[1]), float(self.tcp[2])

    def _cycle(self, state: Any) -> None:
        t = float(state.time.to_sec())
        now = time.perf_counter()
        if t <= self.t_robot:
            if now - self._wall_of_state > STALE_S:
                raise ConnectionLostError(
                    f"no state from the arm for {now - self._wall_of_state:.1f} s; check the network and the "
                    "robot's controller, then connect again",
                    self._tcp_tuple(),
                )
            return
        tcp, rot = self._tcp_pose(state)
        with self.lock:
            self.tcp_speed = float(np.linalg.norm(tcp - self.tcp)) / (t - self.t_robot)
            self.t_robot, self.tcp, self.rotation, self._wall_of_state = t, tcp, rot, now
            self.q = np.array(state.q, dtype=float)
            if self.recorder.active and t - self.last_record >= SAMPLE_S - 1e-6:
                self.last_record = max(self.last_record + SAMPLE_S, t - SAMPLE_S)  # on a 10 ms grid
                self.recorder.sample(t, tcp, self._tcp_velocity(state))
            if self.stop_requested:
                self.stop_requested = False
                if self.phases:
                    self._end_phases(StopRequestedError("stopped on request; the arm holds where it stopped"))
                self.set_mode("hold")
            if self._dirty:
                self._apply_gains()
            target, rotation, v, a = self._target(t, state)
        self._send(target, rotation, v, a)

    def _apply_gains(self) -> None:
        u = None if self.line is None else self.line[1]
        mode = "execute" if self.mode == "execute" else self.mode
        k, d = mode_impedance(mode, self.gains, u, hand=self.hand is not None)
        gains = self._franky.CartesianImpedanceGains()
        gains.stiffness, gains.damping = k, d
        self._tracker.set_gains(gains=gains)
        self._dirty = False

    def _target(self, t: float, state: Any) -> tuple[FloatArray, Rotation, FloatArray | None, FloatArray | None]:
        x = self.tcp
        if self.mode == "execute" and self.phases:
            return self._track(t, state)
        if self.mode == "kinesthetic":
            if self.hand is None:
                return x, self.hold_rotation, None, None
            pull = self.hand - x
            dist = float(np.linalg.norm(pull))
            return x + pull * min(1.0, HAND_REACH_M / max(dist, 1e-9)), self.hold_rotation, None, None
        if self.mode == "velocity" and self.line is not None:
            p, u = self.line
            rel = x - p
            s_now = float(rel @ u)
            off = rel - s_now * u
            dist = float(np.linalg.norm(off))
            anchor = x - off * min(1.0, MAX_LINE_PULL_M / max(dist, 1e-9)) if dist > MAX_LINE_PULL_M else x - off
            if self.hand is not None:
                step = float((self.hand - p) @ u) - s_now
                anchor = anchor + min(max(step, -HAND_REACH_M), HAND_REACH_M) * u
            return anchor, self.hold_rotation, None, None
        return self.hold_point, self.hold_rotation, None, None

    def _track(self, t: float, state: Any) -> tuple[FloatArray, Rotation, FloatArray | None, FloatArray | None]:
        phase = self.phases[0]
        if phase.t0 is None:
            phase.t0 = t
            phase.executed.start(t)
        elapsed = t - phase.t0
        ref, x = phase.ref, self.tcp
        k = ref.index(elapsed)
        error = float(np.linalg.norm(ref.x[k] - x))
        if phase.tracker is not None:
            torque_ratio = float(np.max(np.abs(np.asarray(state.tau_J, dtype=float)) / TORQUE_LIMITS_NM))
            phase.tracker.tick(elapsed, error, torque_ratio, self.q, True)
            if t - phase.last_sample >= SAMPLE_S - 1e-6:
                phase.last_sample = t if phase.last_sample < 0 else max(phase.last_sample + SAMPLE_S, t - SAMPLE_S)
                phase.executed.sample(t, x, self._tcp_velocity(state))
        self._check_workspace(x, error)
        kk = ref.index(elapsed + LEAD_S)
        down = Rotation.from_quat(GRIPPER_DOWN_QUAT)
        rotation = down if phase.turn is None else phase.turn(min(elapsed / max(ref.duration, 1e-3), 1.0))
        if elapsed >= ref.duration + phase.settle_s:
            self.phases.pop(0)
            self.hold_point, self.hold_rotation = ref.x[-1].copy(), down
            if not self.phases:
                self.mode = "hold"
                self.done.set()
        return ref.x[kk], rotation, ref.v[kk], ref.a[kk]

    def _check_workspace(self, x: FloatArray, error: float) -> None:
        where = None
        if x[2] < self.table_height - 0.01:
            where = f"the TCP went below the table ({x[2]:.3f} m)"
        elif float(GRIPPER_DOWN_REACH.margin(x[None])[0]) < -REACH_TOLERANCE_M:
            where = "the TCP left the gripper-down reach"
        elif error > MAX_TRACKING_ERROR_M:
            where = f"the TCP is {error * 100:.1f} cm off its plan (blocked or pushed?)"
        if where is not None:
            self._end_phases(
                WorkspaceExitError(f"{where} at {np.round(x, 3).tolist()}; the arm holds there", self._tcp_tuple())
            )
            self.set_mode("hold")

    def _end_phases(self, fault: ArmFaultError) -> None:
        self.phases, self.fault = [], fault
        self.done.set()

    def _tcp_velocity(self, state: Any) -> FloatArray:
        jac = np.asarray(self._robot.model.zero_jacobian(self._franky.Frame.EndEffector, state), dtype=float)
        v: FloatArray = jac[:3] @ np.asarray(state.dq, dtype=float)
        return v

    def _send(self, x: FloatArray, rot: Rotation, v: FloatArray | None, a: FloatArray | None) -> None:
        f = self._franky
        ee = x - rot.apply([0.0, 0.0, self.offset])
        pose = f.Affine(ee, rot.as_quat())
        if v is None or a is None:
            self._tracker.set_target(pose)
        else:
            self._tracker.set_target(pose, f.Twist(v), f.TwistAcceleration(a))
