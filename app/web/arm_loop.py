"""A signed-in tab's arm, stepped and shown: the live loop's tick and the gizmo's drags.

Each tick (:class:`app.web.live.LiveLoop`, ``dt`` in seconds) advances the arm, pushes its pose to
the page and, every ``TRACE_EVERY`` ticks, sends the new part of the live trace; a gizmo drag moves
the hand target the arm follows (m, world frame). A pose from the wire that is not three finite
numbers is dropped: a forged one must not reach the arm.

Example:
    >>> finite_point([0.4, "0.1", 0.2]).tolist(), finite_point(["x", 0, 0]), finite_point([0, 0, float("nan")])
    ([0.4, 0.1, 0.2], None, None)
"""

from __future__ import annotations

import threading
from typing import Any, Protocol

import numpy as np
import viser

from app.web.arms import TabArm
from app.web.exceptions import ArmProcessStoppedError
from app.web.scene import ArmView, TraceView

TRACE_EVERY = 5  # redraw the live trace every 5th tick (6 Hz): a line resend costs more than a pose


class _Tab(Protocol):
    closed: threading.Event
    arm: TabArm
    view: ArmView
    traces: TraceView
    live: Any
    actions: Any
    max_recording_s: float
    executed_trace: list[np.ndarray]

    def arm_lost(self) -> None: ...


class ArmLoop:
    """The tab's arm loop: ``tick(dt)`` for the live loop, ``on_handle(event)`` for the gizmo."""

    def __init__(self, tab: _Tab) -> None:
        self.tab = tab
        self.dragging = False
        self._ticks = 0

    def tick(self, dt: float) -> None:
        tab = self.tab
        if tab.closed.is_set():
            return
        try:
            snap = tab.arm.advance(dt)
        except ArmProcessStoppedError:
            tab.arm_lost()
            return
        tab.view.show(snap.q, snap.tcp, move_handle=not self.dragging)
        self._ticks += 1
        if snap.executing:
            tab.executed_trace.append(snap.tcp)
        if self._ticks % TRACE_EVERY == 0:
            if tab.arm.recording:
                tab.traces.extend_trace("demo", tab.arm.recorded_points())
                tab.actions.stop_if_too_long(tab.max_recording_s)
            elif snap.executing:
                tab.traces.extend_trace("executed", np.array(tab.executed_trace))

    async def on_handle(self, event: viser.TransformControlsEvent) -> None:
        """Gizmo drags (≈ 20 Hz, in order on the event loop): move the hand target, wake the loop."""
        arm = self.tab.arm
        if event.phase == "start":
            self.dragging = True
            if arm.mode == "hold":
                arm.begin_drag("kinesthetic")  # outside a demonstration the arm can still be felt
        target = finite_point(event.target.position)
        if target is not None:
            arm.set_hand_target(target)  # a finite one is clamped into the workspace there
            self.tab.live.wake()
        if event.phase == "end":
            self.dragging = False
            if not arm.recording and arm.mode == "kinesthetic":
                arm.hold()  # a feel-the-arm drag outside a demonstration: stiff again where released
            elif arm.mode == "execute":
                arm.let_go()  # a push on the moving arm ends when the hand leaves the arrows


def finite_point(value: object) -> np.ndarray | None:
    """``value`` as three finite floats (m), or None when it is anything else (a forged pose)."""
    try:
        point = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return None
    return point if point.shape == (3,) and bool(np.all(np.isfinite(point))) else None
