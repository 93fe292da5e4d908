"""Which arm each browser tab drives: its own simulated Panda (the default) or the server's one real arm.

A :class:`ArmFactory` is what :class:`app.web.server.TeachingServer` hands every tab: ``make``
builds the tab's arm (a :class:`TabArm`), ``execution_speeds`` are the speeds the page offers,
``release`` is told when a tab closed, ``close`` when the server stops. The simulated factory gives
every tab its own :class:`app.web.browser_arm.BrowserArm`; the real one
(:func:`app.web.real_arm.real_arms`) gives every tab a view of one shared arm, held by one tab at a time.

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
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

from app.web.gui.teach_panel import EXECUTION_SPEEDS
from planner import Context, Trajectory

if TYPE_CHECKING:
    from app.web.browser_arm import ArmSnapshot
    from robot import ExecutionResult


@runtime_checkable
class TabArm(Protocol):
    """What a tab does with its arm: :class:`app.web.browser_arm.BrowserArm`'s public methods.

    Positions in metres (world frame), times in seconds; ``advance(dt)`` is called by the tab's
    live loop every ≈ 1/30 s and returns what the page shows.
    """

    @property
    def mode(self) -> str: ...

    @property
    def context(self) -> Context: ...

    def check_reachable(self, context: Context) -> None: ...

    def set_context(self, context: Context) -> None: ...

    def reset(self) -> None: ...

    def begin_drag(self, mode: str) -> None: ...

    def hold(self) -> None: ...

    def set_hand_target(self, xyz: np.ndarray) -> np.ndarray: ...

    def start_recording(self) -> None: ...

    @property
    def recording(self) -> bool: ...

    def stop_recording(self) -> dict[str, list]: ...

    def cancel_recording(self) -> None: ...

    def recorded_points(self) -> np.ndarray: ...

    def play(self, plan: Trajectory, speed: float = 1.0) -> None: ...

    @property
    def execution_finished(self) -> bool: ...

    def finish_execution(self) -> ExecutionResult: ...

    def advance(self, dt: float) -> ArmSnapshot: ...

    def close(self) -> None: ...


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
    from app.web.browser_arm import BrowserArm

    return ArmFactory(make=lambda context, _client: BrowserArm(context))
