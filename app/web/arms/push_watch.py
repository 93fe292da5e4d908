"""Pushes while the simulated arm executes: read the force, freeze for the re-plan, go on along it.

:class:`PushWatch` steps an executing :class:`robot.PandaSim` in :data:`WATCH_DT_S` chunks and feeds
the impedance-error force estimate (:func:`robot.pushes.estimated_force`) to a
:class:`robot.pushes.PushDetector`. When a push ends the simulation is frozen, in simulated time,
at that instant: the server learns from the push and re-plans from the arm's position and velocity
(:meth:`EndedPush.position`, :meth:`EndedPush.velocity`) and :meth:`PushWatch.continue_with` tracks
the new plan from exactly that state, so the hand-over has no jump however long planning took. A
plan that does not come within :data:`REPLAN_WAIT_S` wall seconds is given up: the old one goes on.
A force over :data:`robot.pushes.FORCE_LIMIT_N` holds the arm where it is, with one message.

Example:
    >>> from planner import load_scenario, plan
    >>> ctx = load_scenario("scenario-1")
    >>> sim = PandaSim(ctx)
    >>> watch = PushWatch(sim)
    >>> watch.begin(plan(ctx).trajectory)
    >>> watch.step(2.0); sim.set_hand_target(sim.tcp_position + [0, 0, 0.05]); watch.step(0.3)
    >>> sim.set_hand_target(None); watch.step(0.2)
    >>> push = watch.take(); push.time_s, push.force_n.shape[1], round(float(push.force_n[:, 2].mean()))
    (2.01, 3, 11)
"""

from __future__ import annotations

import time
from dataclasses import dataclass

from planner import Trajectory
from planner.arrays import FloatArray
from robot import PandaSim
from robot.pushes import FORCE_LIMIT_N, PushDetector, estimated_force

WATCH_DT_S = 0.01  # s of motion between force readings: a push's onset (50 ms) is 5 of them
REPLAN_WAIT_S = 2.0  # wall s a pushed arm waits for its new plan (planning takes tens of ms) before going on


@dataclass(frozen=True)
class EndedPush:
    """A push that just ended: ``time_s`` into the executing plan, ``motion_s`` into the whole motion
    (since Execute), its K×3 ``force_n`` trace every ``dt_s`` s, and the arm's state when it ended."""

    time_s: float
    motion_s: float
    force_n: FloatArray
    dt_s: float
    position: FloatArray
    velocity: FloatArray


class PushWatch:
    """Watches one executing simulator for pushes (module doc)."""

    def __init__(self, sim: PandaSim) -> None:
        self.sim = sim
        self.detector = PushDetector(WATCH_DT_S)
        self.waiting: EndedPush | None = None  # ended, not yet taken or answered
        self.held: str | None = None  # why the arm holds (over the force limit), once
        self._taken = False
        self._since = 0.0  # wall time the arm froze
        self._motion_t0 = 0.0
        self._plan_t0 = 0.0  # motion time at which the executing plan began
        self._plan_s = 0.0  # the executing plan's duration: a push after it (settling) teaches nothing

    def begin(self, trajectory: Trajectory) -> None:
        """Start executing ``trajectory`` from its first point, watching for pushes."""
        self.sim.start_execution(trajectory)
        self.detector.reset()
        self.waiting, self.held, self._taken = None, None, False
        self._motion_t0 = self.sim.time
        self._plan_t0, self._plan_s = 0.0, trajectory.duration

    @property
    def frozen(self) -> bool:
        """Whether the arm waits (in simulated time) for the plan after a push."""
        return self.waiting is not None

    def step(self, seconds: float) -> None:
        """Step ``seconds`` of motion in :data:`WATCH_DT_S` chunks, unless frozen for a re-plan."""
        sim = self.sim
        if self.frozen and time.monotonic() - self._since > REPLAN_WAIT_S:
            self.resume()  # no plan came: the old one goes on
        left = seconds
        while left > 1e-9 and not self.frozen and sim.mode == "execute" and not sim.execution_finished:
            chunk = min(WATCH_DT_S, left)
            sim.step(chunk)
            left -= chunk
            x_ref, v_ref, _ = sim.reference_now()
            ctl = sim.controller
            force = estimated_force(sim.tcp_position, sim.tcp_velocity, x_ref, v_ref, ctl.stiffness, ctl.damping)
            seen = self.detector.feed(sim.time - self._motion_t0, force)
            if seen == "over_limit":
                sim.set_mode("hold")
                self.held = f"the push went over {FORCE_LIMIT_N:g} N: the arm holds where it was"
            elif seen == "ended" and self.detector.last is not None:
                last = self.detector.last
                if last.time_s - self._plan_t0 >= self._plan_s:
                    continue
                self.waiting = EndedPush(
                    round(last.time_s - self._plan_t0, 9),
                    last.time_s,
                    last.force_n,
                    last.dt_s,
                    sim.tcp_position,
                    sim.tcp_velocity,
                )
                self._taken, self._since = False, time.monotonic()
        if self.frozen or sim.mode != "execute":
            return
        if left > 1e-9:
            sim.step(left)  # the settle time after the plan: nothing more is learned from it

    def take(self) -> EndedPush | None:
        """The ended push waiting for its re-plan, once (None when there is none or it was taken)."""
        if self.waiting is None or self._taken:
            return None
        self._taken = True
        return self.waiting

    def continue_with(self, trajectory: Trajectory) -> None:
        """Track ``trajectory`` (it starts at the frozen state) from now on."""
        self.sim.start_execution(trajectory, from_here=True)
        self._plan_t0, self._plan_s = self.sim.time - self._motion_t0, trajectory.duration
        self.resume()

    def resume(self) -> None:
        """Go on along the plan being executed (nothing was learned, or no plan was found)."""
        self.waiting = None
        self.detector.reset()
