"""Which arm each browser tab drives: its own simulated Panda (the default) or the server's one real arm.

A :class:`ArmFactory` is what :class:`app.web.server.TeachingServer` hands every tab: ``make``
builds the tab's arm (a :class:`TabArm`), ``execution_speeds`` are the speeds the page offers,
``release`` is told when a tab closed, ``close`` when the server stops. The simulated factory gives
every tab its own :class:`app.web.arms.tab_sim_arm.TabSimArm`; the real one
(:func:`app.web.arms.tab_real_arm.real_arms`) gives every tab a view of one shared arm, held by one tab at a time.

A tab asks for its arm only once signed in, so at most ``--max-participants`` tabs want one; the
simulated factory also holds :class:`ArmSlots`, so a burst of sign-ins and disconnects cannot have
more arm processes alive than seats (a seat freed by a closing tab is reused once its arm is reaped).

Example:
    >>> from planner import load_scenario
    >>> arms = sim_arms()
    >>> arm = arms.make(load_scenario("scenario-1"), None)   # the simulator needs no client
    >>> arms.robot, arms.execution_speeds, arm.mode, isinstance(arm, TabArm)
    ('sim', ('1×', '2×', '4×'), 'hold', True)
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from app.web.arms.tab_arm import TabArm
from app.web.defaults import EXECUTION_SPEEDS
from app.web.exceptions import ArmsBusyError
from planner import Context

# s a sign-in waits for an arm a closing tab still reaps (its process is killed after 2 s + 2 s)
ARM_SLOT_WAIT_S = 10.0


def _nothing(*_args: object) -> None:
    return None


@dataclass(frozen=True)
class ArmFactory:
    """How a server equips its tabs with arms (module doc). ``robot``: ``"sim"`` or ``"franka"``."""

    make: Callable[[Context, Any], TabArm]  # (the tab's context, its viser client) -> the tab's arm
    robot: str = "sim"
    execution_speeds: tuple[str, ...] = EXECUTION_SPEEDS
    release: Callable[[int], None] = _nothing  # a tab (viser client id) closed
    close: Callable[[], None] = _nothing  # the server stops
    describe: Callable[[], str] = lambda: "the simulated Panda (one per tab)"  # for the start banner


class ArmSlots:
    """At most ``limit`` arms alive at once (None: no limit): :meth:`take` one before an arm is made,
    :meth:`give_back` it once the arm is closed.

    Example:
        >>> slots = ArmSlots(1, wait_s=0.01)
        >>> slots.take(); slots.in_use
        1
        >>> slots.take()
        Traceback (most recent call last):
        ...
        app.web.exceptions.ArmsBusyError: all 1 simulated arms are in use ...
        >>> slots.give_back(); slots.in_use
        0
    """

    def __init__(self, limit: int | None, wait_s: float = ARM_SLOT_WAIT_S) -> None:
        self.limit, self.wait_s = limit, wait_s
        self.in_use = 0
        self._cond = threading.Condition()

    def take(self) -> None:
        """One slot, waiting up to ``wait_s`` for a closing tab's arm; else :class:`ArmsBusyError`."""
        with self._cond:
            if not self._cond.wait_for(lambda: self.limit is None or self.in_use < self.limit, self.wait_s):
                raise ArmsBusyError(self.in_use)
            self.in_use += 1

    def give_back(self) -> None:
        with self._cond:
            self.in_use = max(0, self.in_use - 1)
            self._cond.notify()


def sim_arms(limit: int | None = None) -> ArmFactory:
    """Every tab its own simulated Panda at the task's start; at most ``limit`` alive at once."""
    from app.web.arms.tab_sim_arm import TabSimArm

    slots = ArmSlots(limit)

    def make(context: Context, _client: Any) -> TabArm:
        slots.take()
        try:
            return TabSimArm(context, on_close=slots.give_back)
        except BaseException:
            slots.give_back()
            raise

    return ArmFactory(make=make)
