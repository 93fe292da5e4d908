"""Which arm each browser tab drives: its own simulated Panda (the default) or the server's one real arm.

A :class:`ArmFactory` is what :class:`app.web.server.TeachingServer` hands every tab: ``make``
builds the tab's arm (a :class:`TabArm`), ``execution_speeds`` are the speeds the page offers,
``release`` is told when a tab closed, ``close`` when the server stops. The simulated factory gives
every tab its own :class:`app.web.arms.tab_sim_arm.TabSimArm`; the real one
(:func:`app.web.arms.tab_real_arm.real_arms`) gives every tab a view of one shared arm, held by one tab at a time.

Example:
    >>> from planner import load_scenario
    >>> arms = sim_arms()
    >>> arm = arms.make(load_scenario("scenario-1"), None)   # the simulator needs no client
    >>> arms.robot, arms.execution_speeds, arm.mode, isinstance(arm, TabArm)
    ('sim', ('1×', '2×', '4×'), 'hold', True)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from app.web.arms.tab_arm import TabArm
from app.web.defaults import EXECUTION_SPEEDS
from planner import Context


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


def sim_arms() -> ArmFactory:
    """Every tab its own simulated Panda at the task's start."""
    from app.web.arms.tab_sim_arm import TabSimArm

    return ArmFactory(make=lambda context, _client: TabSimArm(context))
