"""Measures one plan execution: tracking error, torque use, joint limits, contacts, the executed path.

Errors are ‖x_ref(t) − x(t)‖ at every 1 ms control tick while the plan runs (RMS and max);
the final error is measured after the settle time at the plan's end. ``joint_limit_violations``
counts the control ticks at which some joint was past its limit; ``max_torque_ratio`` is the peak
|τ_commanded| / τ_max before saturation (≤ 1 means the limits were never hit).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from planner import Context, Trajectory
from planner.arrays import FloatArray
from robot.clearance import gripper_clearance
from robot.contacts import ContactEvent, ContactMonitor
from robot.model import TIMESTEP_S
from robot.recorder import TcpRecorder
from robot.reference import TrajectoryReference
from robot.scene import Scene


@dataclass
class ExecutionResult:
    """What one execution did (metres, seconds; JSON shape in :meth:`to_dict` is a contract).

    Made by :meth:`ExecutionTracker.result` (its example builds one), :func:`robot.execute_plan` or a
    real arm's :meth:`robot.franka.FrankaArm.execute`. ``robot`` names the backend (``"sim"`` or
    ``"franka"``). What a real arm cannot know is ``None``, never a made-up constant: the simulated
    ``realtime_factor`` and the ``contacts`` with the virtual obstacle (and, in ``extras``,
    ``cpu_realtime_factor``).
    """

    rms_error_m: float
    max_error_m: float
    final_error_m: float
    realtime_factor: float | None
    max_torque_ratio: float
    joint_limit_violations: int
    contacts: list[ContactEvent] | None
    executed: Trajectory
    duration_s: float
    extras: dict[str, Any] = field(default_factory=dict)
    robot: str = "sim"

    def to_dict(self) -> dict[str, Any]:
        """``{"rms_error_m", "max_error_m", "final_error_m", "realtime_factor", "max_torque_ratio",
        "joint_limit_violations", "contacts": [{"with", "t", "depth_m"}] | None, "executed": {"t", "x"}, ...,
        "robot"}``."""
        return {
            "rms_error_m": self.rms_error_m,
            "max_error_m": self.max_error_m,
            "final_error_m": self.final_error_m,
            "realtime_factor": self.realtime_factor,
            "max_torque_ratio": self.max_torque_ratio,
            "joint_limit_violations": self.joint_limit_violations,
            "contacts": None if self.contacts is None else [c.to_dict() for c in self.contacts],
            # µm and 0.1 ms: far below the tracking error, and a third of the JSON of full floats
            "executed": {"t": np.round(self.executed.t, 4).tolist(), "x": np.round(self.executed.x, 6).tolist()},
            "duration_s": self.duration_s,
            **self.extras,
            "robot": self.robot,
        }


class ExecutionTracker:
    """Accumulates per-tick statistics of one execution (scalars only: no allocation per tick).

    Example (the simulator ticks the tracker at 1 kHz; two ticks here):
        >>> from planner import Trajectory
        >>> ref = TrajectoryReference(Trajectory(t=[0, 1], x=[[0.4, 0, 0.2], [0.5, 0, 0.2]]), dt=0.001)
        >>> tracker = ExecutionTracker(ref, start_time=0.0, settle_s=0.0, joint_low=-np.ones(7), joint_high=np.ones(7))
        >>> tracker.tick(0.0, error=0.002, torque_ratio=0.3, q=np.zeros(7), limits_active=False)
        >>> tracker.tick(0.001, error=0.001, torque_ratio=0.2, q=np.zeros(7), limits_active=False)
        >>> result = tracker.result(now=1.0, wall_s=0.1, contacts=[], executed=ref.trajectory)
        >>> round(result.to_dict()["rms_error_m"], 5), result.max_error_m, result.realtime_factor
        (0.00158, 0.002, 10.0)
    """

    def __init__(
        self,
        ref: TrajectoryReference,
        start_time: float,
        settle_s: float,
        joint_low: FloatArray,
        joint_high: FloatArray,
    ) -> None:
        self.ref = ref
        self.start_time = start_time
        self.settle_s = settle_s
        self.end_time = start_time + ref.duration + settle_s
        self._low, self._high = joint_low, joint_high
        self._sum_sq = 0.0
        self._count = 0
        self.max_error = 0.0
        self.max_torque_ratio = 0.0
        self.joint_limit_violations = 0
        self.final_error = math.nan

    def tick(self, elapsed: float, error: float, torque_ratio: float, q: FloatArray, limits_active: bool) -> None:
        """Account for one control tick ``elapsed`` seconds after the start.

        ``limits_active``: MuJoCo has joint-limit constraints active (``data.nl > 0``); only then are
        the 7 arm joints compared with their limits (the common case costs one integer test).
        """
        if elapsed <= self.ref.duration:
            self._sum_sq += error * error
            self._count += 1
            if error > self.max_error:
                self.max_error = error
        if torque_ratio > self.max_torque_ratio:
            self.max_torque_ratio = torque_ratio
        if limits_active and ((q < self._low).any() or (q > self._high).any()):
            self.joint_limit_violations += 1
        self.final_error = error

    def result(self, now: float, wall_s: float, contacts: list[ContactEvent], executed: Trajectory) -> ExecutionResult:
        """The :class:`ExecutionResult` at sim time ``now`` after ``wall_s`` seconds of stepping."""
        sim_s = min(now, self.end_time) - self.start_time
        return ExecutionResult(
            rms_error_m=self.rms_error,
            max_error_m=self.max_error,
            final_error_m=self.final_error if math.isfinite(self.final_error) else 0.0,
            realtime_factor=sim_s / wall_s if wall_s > 0 else 0.0,  # JSON has no infinity
            max_torque_ratio=self.max_torque_ratio,
            joint_limit_violations=self.joint_limit_violations,
            contacts=list(contacts),
            executed=executed,
            duration_s=sim_s,
        )

    @property
    def rms_error(self) -> float:
        """RMS of the per-tick error while the plan ran (m)."""
        return math.sqrt(self._sum_sq / self._count) if self._count else 0.0


class ExecutionRun:
    """One execution of a plan in a simulator: its 1 kHz reference, the per-tick statistics, the
    contact episodes and the executed TCP path (sampled every ``period_steps`` ticks), and the wall
    and CPU seconds spent stepping it. :class:`robot.PandaSim` makes one per
    :meth:`~robot.PandaSim.start_execution`.

    Example:
        >>> from planner import Trajectory, load_scenario
        >>> from robot.scene import build_scene
        >>> ctx = load_scenario("scenario-1")
        >>> ref = TrajectoryReference(Trajectory(t=[0, 1], x=[ctx.start, ctx.start + [0, -0.1, 0]]), TIMESTEP_S)
        >>> tracker = ExecutionTracker(ref, start_time=0.0, settle_s=0.5, joint_low=-np.ones(7), joint_high=np.ones(7))
        >>> run = ExecutionRun(build_scene(ctx), tracker, period_steps=10, x_start=ctx.start)
        >>> run.finished(1.0), run.remaining_s(1.0)   # the plan is over; 0.5 s of settling is left
        (False, 0.5)
    """

    def __init__(self, scene: Scene, tracker: ExecutionTracker, period_steps: int, x_start: FloatArray) -> None:
        self.ref = tracker.ref
        self.tracker = tracker
        self.contacts = ContactMonitor(scene)
        self.executed = TcpRecorder(period_steps)
        self.executed.start(tracker.start_time)
        self.executed.sample(tracker.start_time, x_start, np.zeros(3))  # t = 0: the arm placed at rest
        self.wall_s = 0.0  # seconds spent stepping this run (wall clock, CPU)
        self.cpu_s = 0.0

    def finished(self, now: float) -> bool:
        """Whether the plan and its settle time are over at sim time ``now`` (s)."""
        return now >= self.tracker.end_time - 0.5 * TIMESTEP_S

    def reference(self, now: float) -> tuple[FloatArray, FloatArray, float]:
        """The reference position (m) and velocity (m/s) at sim time ``now``, and the time into the plan (s)."""
        elapsed = now - self.tracker.start_time
        k = self.ref.index(elapsed)
        return self.ref.x[k], self.ref.v[k], elapsed

    def remaining_s(self, now: float) -> float:
        """Simulated seconds left of the plan and its settle time at ``now`` (0 when over)."""
        return max(0.0, self.tracker.end_time - now)

    def result(
        self, now: float, context: Context, x_now: FloatArray, wall_seconds: float | None = None
    ) -> ExecutionResult:
        """The :class:`ExecutionResult` at sim time ``now``, TCP at ``x_now`` (m).

        ``wall_seconds`` (default: the time spent stepping) sets the realtime factor; the extras add
        the CPU realtime factor and the gripper's least clearance from ``context``'s obstacle (m).
        """
        executed = self.executed.snapshot() or Trajectory(t=np.array([0.0, 1e-3]), x=np.array([x_now] * 2))
        wall = self.wall_s if wall_seconds is None else wall_seconds
        result = self.tracker.result(now, wall, self.contacts.events, executed)
        # CPU seconds tell what an idle machine reaches when other processes share the cores
        result.extras["cpu_realtime_factor"] = result.duration_s / self.cpu_s if self.cpu_s > 0 else 0.0
        result.extras["min_gripper_clearance_m"] = float(
            gripper_clearance(executed.x, context.obstacle_center, context.obstacle_radius).min()
        )
        return result
