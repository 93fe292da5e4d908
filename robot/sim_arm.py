"""SimArm: the :class:`robot.arm.Arm` interface on the MuJoCo simulator (:class:`robot.PandaSim`).

A thin adapter: modes map onto :meth:`PandaSim.set_mode`, :meth:`SimArm.execute` onto
:func:`robot.execute_plan` on the same simulator (as fast as possible, or ``pace`` = 1.0 for a
viewer, calling ``on_frame``), and :meth:`SimArm.advance` steps the physics. :meth:`SimArm.stop`
(any thread) ends an execution at its next frame in a hold, raising
:class:`robot.exceptions.StopRequestedError`, as on a real arm.

Example:
    >>> from planner import Trajectory, load_scenario
    >>> ctx = load_scenario("scenario-1")
    >>> arm = SimArm(ctx)
    >>> result = arm.execute(ctx, Trajectory(t=[0, 1], x=[ctx.start, ctx.start + [0, -0.2, 0]]))
    >>> result.to_dict()["robot"], result.rms_error_m < 0.005, arm.mode
    ('sim', True, 'execute')
    >>> arm.hold(); arm.mode
    'hold'
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Sequence

import numpy as np

from planner import Context, Trajectory
from planner.arrays import FloatArray
from robot.arm import ArmInfo
from robot.controller import ImpedanceGains
from robot.exceptions import StopRequestedError
from robot.execute import execute_plan
from robot.modes import Mode
from robot.sim import SETTLE_S, PandaSim
from robot.tracking import ExecutionResult

Point = Sequence[float] | FloatArray


class SimArm:
    """A simulated Panda behind the :class:`robot.arm.Arm` interface (module doc).

    ``pace``: None runs executions as fast as possible, 1.0 at real time; ``on_frame(sim)`` is called
    at ``frame_hz`` of simulated time during an execution (a viewer's frame).
    """

    def __init__(
        self,
        context: Context,
        gains: ImpedanceGains | None = None,
        *,
        pace: float | None = None,
        on_frame: Callable[[PandaSim], None] | None = None,
        frame_hz: float = 30.0,
    ) -> None:
        self.sim = PandaSim(context, gains)
        self.pace, self.on_frame, self.frame_hz = pace, on_frame, frame_hz
        self._stop = threading.Event()

    @property
    def info(self) -> ArmInfo:
        """``ArmInfo(robot="sim", model="panda")``."""
        return ArmInfo(robot="sim", model="panda")

    @property
    def mode(self) -> Mode:
        """The simulator's mode."""
        return self.sim.mode

    def hold(self) -> None:
        """Stiff hold at the current TCP."""
        self.sim.set_mode("hold")

    def begin_kinesthetic(self) -> None:
        """Gravity compensation only; :meth:`set_hand_target` is the hand."""
        self.sim.set_mode("kinesthetic")

    def begin_velocity(self, start: Point, goal: Point) -> None:
        """Compliant along start→goal (the context's start and goal move there if they differ)."""
        a, b = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
        ctx = self.sim.context
        if not (np.allclose(a, ctx.start) and np.allclose(b, ctx.goal)):
            self.sim.set_context(ctx.replace(start=a, goal=b))
        self.sim.set_mode("velocity")

    def set_hand_target(self, xyz: Point | None) -> None:
        """The hand's pull target (m) in kinesthetic/velocity mode; None lets go."""
        self.sim.set_hand_target(xyz)

    def start_recording(self) -> None:
        """Record the TCP at 100 Hz of simulated time."""
        self.sim.start_recording()

    def stop_recording(self) -> Trajectory:
        """The recorded demonstration."""
        return self.sim.stop_recording()

    def execute(self, context: Context, trajectory: Trajectory, settle_s: float = SETTLE_S) -> ExecutionResult:
        """:func:`robot.execute_plan` on this simulator; :meth:`stop` ends it in a hold."""
        self._stop.clear()

        def frame(sim: PandaSim) -> None:
            if self.on_frame is not None:
                self.on_frame(sim)
            if self._stop.is_set():
                sim.set_mode("hold")
                raise StopRequestedError("stopped on request; the arm holds where it stopped", _tuple(sim.tcp_position))

        return execute_plan(
            context, trajectory, settle_s=settle_s, pace=self.pace, on_frame=frame, frame_hz=self.frame_hz, sim=self.sim
        )

    def stop(self) -> None:
        """From any thread: end a running execution at its next frame."""
        self._stop.set()

    def advance(self, seconds: float) -> None:
        """Step ``seconds`` of simulated physics."""
        self.sim.step(seconds)

    def current_tcp(self) -> FloatArray:
        """The simulated TCP (m)."""
        return self.sim.tcp_position

    def joint_positions(self) -> FloatArray:
        """The 7 simulated joint angles (rad)."""
        return self.sim.joint_positions

    def close(self) -> None:
        """Nothing to release."""


def _tuple(x: FloatArray) -> tuple[float, float, float]:
    return float(x[0]), float(x[1]), float(x[2])
