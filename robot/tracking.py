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

from planner import Trajectory
from planner.arrays import FloatArray
from robot.contacts import ContactEvent
from robot.reference import TrajectoryReference


@dataclass
class ExecutionResult:
    """What one execution did (metres, seconds; JSON shape in :meth:`to_dict` is a contract).

    Made by :meth:`ExecutionTracker.result` (its example builds one) or :func:`robot.execute_plan`.
    """

    rms_error_m: float
    max_error_m: float
    final_error_m: float
    realtime_factor: float
    max_torque_ratio: float
    joint_limit_violations: int
    contacts: list[ContactEvent]
    executed: Trajectory
    duration_s: float
    extras: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """``{"rms_error_m", "max_error_m", "final_error_m", "realtime_factor", "max_torque_ratio",
        "joint_limit_violations", "contacts": [{"with", "t", "depth_m"}], "executed": {"t", "x"}, ...}``."""
        return {
            "rms_error_m": self.rms_error_m,
            "max_error_m": self.max_error_m,
            "final_error_m": self.final_error_m,
            "realtime_factor": self.realtime_factor,
            "max_torque_ratio": self.max_torque_ratio,
            "joint_limit_violations": self.joint_limit_violations,
            "contacts": [c.to_dict() for c in self.contacts],
            # µm and 0.1 ms: far below the tracking error, and a third of the JSON of full floats
            "executed": {"t": np.round(self.executed.t, 4).tolist(), "x": np.round(self.executed.x, 6).tolist()},
            "duration_s": self.duration_s,
            **self.extras,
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
