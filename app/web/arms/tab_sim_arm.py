"""The server's handle on one participant's simulated arm: drag, demonstrate, play a plan.

The arm itself (:class:`app.web.arms.sim_arm.SimArm`: a :class:`robot.PandaSim` stepped at
1 kHz) runs in a process of its own (:mod:`app.web.arms.sim_process`), so eight participants' physics
use every core instead of queueing behind the web server's GIL. :class:`TabSimArm` has the
arm's methods and forwards each call; a dead arm process raises
:class:`app.web.exceptions.ArmProcessStoppedError` (only that participant is affected).
``in_process=True`` keeps the arm in this process (one participant, or an example).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from app.web.arms.sim_arm import SimArm, clamp_to_workspace
from app.web.arms.sim_process import SimArmProcess
from app.web.arms.tab_arm import ArmSnapshot, TabArmBase
from planner import Context, Trajectory

if TYPE_CHECKING:
    from robot import ExecutionResult

# PREFTEACH_ARM_PROCESSES=0 keeps every arm in the server process (what the load bench compares against).
IN_PROCESS_DEFAULT = os.environ.get("PREFTEACH_ARM_PROCESSES", "1") == "0"


class TabSimArm(TabArmBase):
    """One participant's simulated Panda (modes ``hold``, ``kinesthetic``, ``velocity``, ``execute``),
    stepped in its own process; the methods are :class:`app.web.arms.sim_arm.SimArm`'s. ``on_close``
    is called once, after :meth:`close` stopped that process (the factory's slot is free again).

    Example:
        >>> import time
        >>> from planner import load_scenario
        >>> arm = TabSimArm(load_scenario("scenario-1"))
        >>> arm.begin_drag("kinesthetic")
        >>> target = arm.set_hand_target(np.array([0.45, 0.1, 0.25]))
        >>> for _ in range(60):   # two seconds of 30 Hz ticks (the arm's process keeps wall time)
        ...     time.sleep(1 / 30)
        ...     snap = arm.advance(1 / 30)
        >>> bool(np.linalg.norm(snap.tcp - target) < 0.05), arm.mode   # the compliant arm follows the hand
        (True, 'kinesthetic')
        >>> arm.close()
    """

    def __init__(
        self, context: Context, *, in_process: bool | None = None, on_close: Callable[[], None] | None = None
    ) -> None:
        super().__init__(context)  # mode and context mirrored here: no round trip to the arm's process
        self._on_close = on_close
        local = IN_PROCESS_DEFAULT if in_process is None else in_process
        self._local: SimArm | None = SimArm(context) if local else None
        self._process: SimArmProcess | None = None if local else SimArmProcess(context)
        self._recording = False

    def _call(self, name: str, *args: Any) -> Any:
        if self._local is not None:
            attr = getattr(self._local, name)
            return attr(*args) if callable(attr) else attr
        assert self._process is not None
        return self._process.call(name, *args)

    @property
    def pid(self) -> int:
        """The id of the process that steps this arm (this one when in process)."""
        return os.getpid() if self._process is None or self._process.pid is None else self._process.pid

    def check_reachable(self, context: Context) -> None:
        """Raise ``robot.UnreachableTargetError`` (naming start or goal) if the arm cannot reach them."""
        self._call("check_reachable", context)

    def set_context(self, context: Context) -> None:
        """Rebuild the scene for an edited or new context and put the arm back at its start."""
        self._mode = "hold"
        self._call("set_context", context)
        self._context = context

    def reset(self) -> None:
        """Arm at the context's start, gripper down, holding still."""
        self._mode = "hold"
        self._call("reset")

    def begin_drag(self, mode: str) -> None:
        """Make the arm compliant: ``"kinesthetic"`` (everywhere) or ``"velocity"`` (along start→goal)."""
        self._call("begin_drag", mode)
        self._mode = mode

    def hold(self) -> None:
        """Stiff again where the arm is now."""
        self._mode = "hold"
        self._call("hold")

    def set_hand_target(self, xyz: np.ndarray) -> np.ndarray:
        """Pull the TCP toward ``xyz`` (clamped into the workspace); returns the target used."""
        ctx = self._context
        target = clamp_to_workspace(xyz, ctx.table_height, ctx.robot_base, anchor=ctx.start)
        if self._process is None:
            return self._call("set_hand_target", target)
        self._process.notify("set_hand_target", target)  # clamped again there: the same point
        return target

    def let_go(self) -> None:
        """The hand leaves the arrows: no more pull (a push during execution ends)."""
        self._call("let_go")

    def take_push(self) -> Any:
        """A push that ended during the execution (:class:`app.web.arms.push_watch.EndedPush`), once; or None."""
        return self._call("take_push")

    def continue_with(self, plan: Trajectory) -> None:
        """Go on along ``plan``, which starts at the state the push left the arm in (no jump)."""
        self._call("continue_with", plan)

    def resume_plan(self) -> None:
        """Go on along the plan being executed (nothing was learned from the push)."""
        self._call("resume_plan")

    def start_recording(self) -> None:
        """Record the TCP path (sim time, 100 Hz) from now on."""
        self._call("start_recording")
        self._recording = True

    @property
    def recording(self) -> bool:
        return self._recording

    def stop_recording(self) -> dict[str, list]:
        """End the recording: ``{"t", "x", "v"}`` from t = 0; raises ``robot.exceptions.ModeError``
        when fewer than 2 samples were taken."""
        self._recording = False
        recorded: dict[str, list] = self._call("stop_recording")
        return recorded

    def cancel_recording(self) -> None:
        """Drop a recording in progress, if any."""
        self._recording = False
        self._call("cancel_recording")

    def recorded_points(self) -> np.ndarray:
        """The TCP path recorded so far, (N, 3)."""
        points: np.ndarray = self._call("recorded_points")
        return points

    def play(self, plan: Trajectory, speed: float = 1.0) -> None:
        """Execute ``plan`` on the impedance controller from its first point, ``speed`` × real time."""
        self._call("play", plan, speed)
        self._mode = "execute"

    @property
    def execution_finished(self) -> bool:
        """True once a plan played by :meth:`play` (and its settle time) is over."""
        return self._mode != "execute"

    def finish_execution(self) -> ExecutionResult:
        """Run what is left of the current execution at full speed, then its result (metrics)."""
        result: ExecutionResult = self._call("finish_execution")
        self._mode = "hold"
        return result

    def advance(self, dt: float) -> ArmSnapshot:
        """The arm now; a finished execution returns to hold. An idle arm at rest is not stepped.

        In its own process the arm keeps wall time by its own clock (a busy web server cannot slow
        a recording down) and ``dt`` is not used; in this process it is stepped by ``dt`` s.
        """
        snap: ArmSnapshot = self._call("advance", dt)
        if self._mode == "execute" and not snap.executing:
            self._mode = "hold"
        return snap

    def close(self) -> None:
        """Stop the arm's process (idempotent); the arm is unusable afterwards."""
        if self._process is not None:
            self._process.close()
        on_close, self._on_close = self._on_close, None
        if on_close is not None:
            on_close()
