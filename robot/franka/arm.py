"""FrankaArm: the :class:`robot.arm.Arm` interface on a real Franka arm (FR3 or Panda) through franky.

Frames: the world frame is the robot's base frame (base at the origin on the table top, z up,
x forward, y left; m, s). The TCP is ``tcp_offset_m`` (default 0) below franky's end-effector frame
along the tool's z axis, which points down; franky's end-effector frame, with the Franka Hand as
configured in Desk, is 0.1034 m below the flange between the fingertips: the same point as the
simulated Panda's TCP. A longer tool (a carried object's grip point lower) sets a positive offset.

Connecting moves nothing: the arm holds where it is, with its wrist as it is. Only
:meth:`FrankaArm.move_to_start` (the approach alone, which a demonstration in the browser asks
for) and :meth:`FrankaArm.execute` command motion; execute refuses a plan the arm cannot run
(:func:`robot.franka.plan_check.check_real_plan`), approaches the start slowly
(:func:`robot.franka.approach.approach_path`), tracks the plan at 1x speed on the robot's clock,
holds the goal for ``settle_s`` and reports. Faults raise an
:class:`robot.exceptions.ArmFaultError` subclass after the arm was left in a safe hold.

Example (offline; ``tests/robot/test_franka_*.py`` drive one against franky-sim):
    >>> parse_host("franka:172.16.0.2")
    '172.16.0.2'
"""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from planner import Context, Trajectory
from planner.arrays import FloatArray
from robot._validate import as_number, as_point
from robot.arm import ArmInfo
from robot.clearance import gripper_clearance
from robot.controller import ImpedanceGains
from robot.exceptions import ArmConnectionError, ArmFaultError, InvalidRobotInputError, ModeError, RobotSpecError
from robot.franka.approach import approach_path
from robot.franka.connection import connect, import_franky
from robot.franka.control import GRIPPER_DOWN_QUAT, ControlLoop, Phase
from robot.franka.limits import MAX_ACCELERATION_M_S2, MAX_SPEED_M_S, joint_limits
from robot.franka.plan_check import check_real_plan
from robot.model import TIMESTEP_S
from robot.modes import Mode
from robot.reference import TrajectoryReference
from robot.tracking import ExecutionResult, ExecutionTracker

Point = Sequence[float] | FloatArray
SETTLE_S = 0.5  # s held at the goal before the final error is measured (as the simulator)
APPROACH_SETTLE_S = 0.3


def parse_host(spec: str) -> str:
    """The host of a ``"franka:HOST"`` spec, or :class:`RobotSpecError`."""
    kind, _, host = spec.partition(":")
    if kind != "franka" or not host.strip() or any(c.isspace() for c in host):
        raise RobotSpecError("robot", f"{spec!r} is not 'franka:HOST' (e.g. franka:172.16.0.2)")
    return host


class FrankaArm:
    """A connected Franka arm, holding where it was found (module doc); one thread of franky control.

    ``realtime``: enforce libfranka's real-time check (default: when the kernel is PREEMPT_RT).
    ``model``: ``"fr3"`` / ``"panda"`` for an arm whose libfranka (< 0.15) cannot say which it is;
    when franky does tell, it must agree. Unknown, the tighter of both arms' joint ranges is used.

    Example (against franky-sim's simulated FR3, served from this process on a loopback address):
        >>> from franky_sim import SimulationServer
        >>> from franky_sim.mujoco_simulator import MujocoSimulator
        >>> with MujocoSimulator() as sim:
        ...     robot_model = sim.add_robot()
        ...     with SimulationServer(sim) as server:          # binds the first free 127.x.y.z
        ...         server.run_async()
        ...         arm = FrankaArm(robot_model.hostname)
        ...         arm.begin_kinesthetic(); arm.advance(0.2)    # transparent: it stays where it was
        ...         print(arm.info.model, arm.mode, np.round(arm.current_tcp(), 2).tolist())
        ...         arm.close()
        fr3 kinesthetic [0.55, 0.0, 0.52]
    """

    def __init__(
        self,
        host: str,
        *,
        tcp_offset_m: float = 0.0,
        gains: ImpedanceGains | None = None,
        realtime: bool | None = None,
        model: str | None = None,
    ) -> None:
        offset = as_number(tcp_offset_m, "tcp_offset_m", -0.05, 0.3)
        if model not in (None, "fr3", "panda"):
            raise InvalidRobotInputError("model", f"{model!r} is not 'fr3' or 'panda'")
        self._franky = import_franky()
        self._robot, told, rt = connect(host, realtime)
        if told != "unknown" and model is not None and told != model:
            self._robot = None
            raise ArmConnectionError(f"the arm at {host} says it is an {told}, not the {model} asked for")
        model = told if told != "unknown" else (model or "unknown")
        self._info = ArmInfo(robot="franka", model=model, host=host, tcp_offset_m=offset, realtime_kernel=rt)
        self._limits = joint_limits(model)
        self._max_speed = self._limit("translation_velocity_limit", MAX_SPEED_M_S)
        self._max_acceleration = self._limit("translation_acceleration_limit", MAX_ACCELERATION_M_S2)
        self._loop = ControlLoop(self._franky, self._robot, gains or ImpedanceGains(), offset)
        self.last_clock_ratio: float | None = None  # robot seconds per wall second of the last execution

    def _limit(self, name: str, default: float) -> float:
        try:
            return min(float(getattr(self._robot, name).max), default)
        except Exception:  # an older franky without the limit: the datasheet's
            return default

    # ---- state ----------------------------------------------------------------------------------
    @property
    def info(self) -> ArmInfo:
        """Backend ``"franka"``, the model the arm's URDF names, host and TCP offset."""
        return self._info

    @property
    def mode(self) -> Mode:
        """The current mode."""
        return self._loop.mode

    def _check(self) -> None:
        loop = self._loop
        with loop.lock:
            fault, loop.fault = loop.fault, None
        if fault is not None:
            raise fault
        if not loop.thread.is_alive():
            if loop.terminal is not None:
                raise type(loop.terminal)(str(loop.terminal), loop.terminal.tcp)
            raise ModeError("the arm is closed; open a new FrankaArm")

    def current_tcp(self) -> FloatArray:
        """The TCP (3,) in metres, base frame, as last measured."""
        self._check()
        return self._loop.tcp.copy()

    @property
    def alive(self) -> bool:
        """Whether the control thread still runs (False after a lost connection or :meth:`close`)."""
        return self._loop.thread.is_alive()

    def pose(self) -> tuple[FloatArray, FloatArray, float]:
        """TCP (3,) m, joints (7,) rad and robot time (s) as last measured; from any thread, raises nothing.

        Unlike :meth:`current_tcp` it leaves a pending fault for the thread that drives the arm.
        """
        loop = self._loop
        with loop.lock:
            return loop.tcp.copy(), loop.q.copy(), loop.t_robot

    def tcp_speed(self) -> float:
        """The TCP's speed (m/s) between the last two robot states."""
        return self._loop.tcp_speed

    def joint_positions(self) -> FloatArray:
        """The 7 joint angles (rad) as last measured."""
        self._check()
        return self._loop.q.copy()

    # ---- modes ----------------------------------------------------------------------------------
    def _switch(self, mode: Mode, line: tuple[FloatArray, FloatArray] | None = None) -> None:
        self._check()
        loop = self._loop
        with loop.lock:
            if loop.mode == "execute":
                raise ModeError("a plan is executing; stop() it first")
            loop.hand, loop.line = None, line
            loop.set_mode(mode)

    def hold(self) -> None:
        """Stiff hold at the current TCP, wrist as it is."""
        self._switch("hold")

    def begin_kinesthetic(self) -> None:
        """Transparent arm (K = 0, gravity compensated by the robot), wrist orientation held."""
        self._switch("kinesthetic")

    def begin_velocity(self, start: Point, goal: Point) -> None:
        """Compliant along the line start→goal, stiff (``gains.stiffness``) across it."""
        a, b = as_point(start, "start"), as_point(goal, "goal")
        length = float(np.linalg.norm(b - a))
        if length < 1e-3:
            raise ModeError("the velocity line needs start and goal at least 1 mm apart")
        self._switch("velocity", (a, (b - a) / length))

    def set_hand_target(self, xyz: Point | None) -> None:
        """A virtual hand's point (m) pulling the TCP (kinesthetic/velocity mode; a 300 N/m spring, ≤ 30 N)."""
        self._check()
        target = None if xyz is None else as_point(xyz, "hand_target")
        loop = self._loop
        with loop.lock:
            if loop.mode not in ("kinesthetic", "velocity"):
                raise ModeError(f"a hand target needs mode 'kinesthetic' or 'velocity' (now {loop.mode!r})")
            if (target is None) != (loop.hand is None):
                loop.set_mode(loop.mode)  # the hand's spring comes or goes: new gains
            loop.hand = target

    # ---- recording ------------------------------------------------------------------------------
    def start_recording(self) -> None:
        """Record the TCP at 100 Hz of the robot's clock from now on."""
        self._check()
        loop = self._loop
        with loop.lock:
            loop.recorder.start(loop.t_robot)
            loop.recorder.sample(loop.t_robot, loop.tcp, np.zeros(3))
            loop.last_record = loop.t_robot

    @property
    def recording(self) -> bool:
        """Whether a recording runs."""
        return self._loop.recorder.active

    def recorded_points(self) -> FloatArray:
        """The TCP path (N, 3) recorded so far (m), from any thread; (0, 3) when none runs."""
        with self._loop.lock:
            snap = self._loop.recorder.snapshot()
        return np.zeros((0, 3)) if snap is None else np.asarray(snap.x, dtype=float)

    def stop_recording(self) -> Trajectory:
        """The recording (t from 0 on the robot's clock, x, v = J(q) q̇)."""
        self._check()
        with self._loop.lock:
            return self._loop.recorder.stop()

    # ---- execution ------------------------------------------------------------------------------
    def execute(self, context: Context, trajectory: Trajectory, settle_s: float = SETTLE_S) -> ExecutionResult:
        """Approach, track and settle as the module doc says; refuses before moving, raises on a fault."""
        as_number(settle_s, "settle_s", 0.0, 10.0)
        self._check()
        model = self._info.model
        ref = check_real_plan(context, trajectory, model, self._max_speed, self._max_acceleration)
        tracker = ExecutionTracker(ref, 0.0, settle_s, *self._limits)
        plan_phase = Phase(ref, settle_s, tracker=tracker)
        self._run_phases(context, [*self._approach(context), plan_phase])
        return _result(plan_phase, context, self._loop.tcp)

    def move_to_start(self, context: Context) -> None:
        """The slow approach alone (≤ 0.2 m/s, over the obstacle) to ``context.start``, then hold there.

        What a demonstration asks before it records (it must begin at the start); nothing moves
        if the TCP is already within 5 mm of it. Faults raise as in :meth:`execute`.
        """
        self._check()
        phases = self._approach(context)
        if phases:
            self._run_phases(context, phases)

    def _approach(self, context: Context) -> list[Phase]:
        path = approach_path(self._loop.tcp, context)
        if path is None:
            return []
        turn = _turn(self._loop.rotation.as_quat())
        return [Phase(TrajectoryReference(path, TIMESTEP_S), APPROACH_SETTLE_S, turn=turn)]

    def _run_phases(self, context: Context, phases: list[Phase]) -> None:
        """Hand ``phases`` to the control thread and wait until it ran them (or raise its fault)."""
        loop = self._loop
        with loop.lock:
            if loop.mode == "execute":
                raise ModeError("a plan is already executing")
            loop.done.clear()
            loop.fault, loop.stop_requested, loop.hand = None, False, None
            loop.table_height = context.table_height
            loop.set_mode("execute")
            loop.phases = phases
        wall0, robot0 = time.perf_counter(), loop.t_robot
        while not loop.done.wait(0.05):
            if not loop.thread.is_alive():
                break
        self.last_clock_ratio = (loop.t_robot - robot0) / max(time.perf_counter() - wall0, 1e-9)
        self._check()
        if not loop.done.is_set():
            raise ArmFaultError("the control thread ended during the execution; connect again")

    def stop(self) -> None:
        """From any thread: end an execution (it raises StopRequestedError); the arm holds where it is."""
        with self._loop.lock:
            self._loop.stop_requested = True

    def advance(self, seconds: float) -> None:
        """Wait ``seconds`` (a real arm runs by itself); raises a fault that happened meanwhile."""
        time.sleep(as_number(seconds, "seconds", 0.0, 60.0))
        self._check()

    def close(self) -> None:
        """Bring the arm to rest (franky's torque stop), end the control thread, disconnect."""
        self._loop.close()


def _turn(quat_now: FloatArray) -> Slerp:
    return Slerp([0.0, 1.0], Rotation.from_quat(np.stack([quat_now, GRIPPER_DOWN_QUAT])))


def _result(phase: Phase, context: Context, x_now: FloatArray) -> ExecutionResult:
    tracker = phase.tracker
    if tracker is None or phase.t0 is None:
        raise ArmFaultError("the plan never started; connect again")
    executed = phase.executed.snapshot() or Trajectory(t=[0.0, 1e-3], x=[x_now, x_now])
    result = tracker.result(tracker.end_time, 1.0, [], executed)
    result.realtime_factor, result.contacts, result.robot = None, None, "franka"
    result.extras["cpu_realtime_factor"] = None
    result.extras["min_gripper_clearance_m"] = float(
        gripper_clearance(executed.x, context.obstacle_center, context.obstacle_radius).min()
    )
    return result
