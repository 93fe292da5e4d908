"""The server's one real arm, shared by its tabs: one tab at a time holds it, the others watch it.

A tab takes the arm (:meth:`SharedRealArm.claim`) with its first request to move it (Start
demonstration, a gizmo drag, Execute) and keeps it until it closes (:meth:`SharedRealArm.release`,
which halts it and leaves it holding where it is); another tab's request meanwhile is refused
with :class:`app.web.exceptions.ArmInUseError`. Every tab reads the arm's pose from its streamed
state (:meth:`SharedRealArm.pose`), so the waiting tabs see it move.

Threads: a tab's worker drives the arm through short calls under :attr:`SharedRealArm.lock`; a long
motion (an execution, the approach before a demonstration) runs in :meth:`SharedRealArm.motion` without
the lock, so the live loops keep showing the pose. Faults that happen outside a motion (a reflex
while guided, a lost connection) are collected by :meth:`SharedRealArm.poll` (every tick) and counted
in :attr:`SharedRealArm.fault_count`, so the holding tab says each one once; a lost connection is
retried every :data:`RECONNECT_S` in the background, and the arm holds again once it is back.

Example (offline: a stand-in for the connected arm, since franky needs a server):
    >>> from robot.arm import ArmInfo
    >>> class Arm:
    ...     alive, info = True, ArmInfo(robot="franka", model="fr3", host="127.0.0.7")
    ...     def pose(self): return np.zeros(3), np.zeros(7), 0.0
    ...     def hold(self): pass
    ...     def stop(self): pass
    ...     recording = False
    >>> shared = SharedRealArm(lambda: Arm())
    >>> shared.describe()
    'Franka fr3 at 127.0.0.7 (TCP offset 0 m)'
    >>> shared.claim(1); shared.holder, shared.held_by_other(2)
    (1, True)
    >>> shared.release(1); shared.holder is None
    True
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np

from app.web.exceptions import ArmInUseError, ArmOfflineError

RECONNECT_S = 3.0  # s between attempts to reach an arm whose connection was lost
T = TypeVar("T")


class SharedRealArm:
    """One connected arm (``open_arm()`` returns a :class:`robot.franka.FrankaArm`) and who holds it."""

    def __init__(self, open_arm: Callable[[], Any]) -> None:
        self._open = open_arm
        self.arm: Any = open_arm()  # the first connection's error stops the server's start
        self.info = self.arm.info  # robot.arm.ArmInfo: backend, model, host
        self.lock = threading.RLock()
        self.holder: int | None = None
        self.moving = False  # a motion runs: its own thread reports its fault
        self.fault_count = 0
        self.fault_text = ""
        self.offline: str | None = None  # why the arm is not connected now
        self._reported = ""  # a motion's fault, already told: not told again when polled
        self._last_pose: tuple[np.ndarray, np.ndarray, float] = self.arm.pose()
        self._reconnecting = False
        self._closed = False

    @property
    def model(self) -> str:
        """The connected arm's model ("fr3", "panda" or "unknown"), as franky told it at the first connection."""
        return str(self.info.model)

    def describe(self) -> str:
        """One line for the server's start banner, e.g. "Franka fr3 at 172.16.0.2"."""
        return f"Franka {self.info.model} at {self.info.host} (TCP offset {self.info.tcp_offset_m:g} m)"

    # ---- who holds it -----------------------------------------------------------------------
    def claim(self, tab: int) -> None:
        """Give the arm to ``tab`` unless another tab holds it (:class:`ArmInUseError`)."""
        with self.lock:
            if self.holder not in (None, tab):
                raise ArmInUseError()
            self.holder = tab

    def held_by_other(self, tab: int) -> bool:
        return self.holder not in (None, tab)

    def release(self, tab: int) -> None:
        """``tab`` closed: if it held the arm, halt it in a hold (a recording is dropped) and free it."""
        with self.lock:
            if self.holder != tab:
                return
            self.halt()
            self.holder = None

    def halt(self, by: int | None = None) -> None:
        """Stop whatever the arm does (a motion ends with StopRequestedError), drop a recording, hold.

        ``by``: the tab whose Stop robot was pressed; if another tab holds the arm, it is told as a fault.
        """
        with self.lock:
            arm = self.arm
            if arm is None:
                return
            arm.stop()
            if self.moving:
                return  # the motion's thread ends it in a hold and reports it
            if by is not None and self.holder not in (None, by):
                self.fault_count += 1
                self.fault_text = "Stop robot was pressed in another tab; it holds where it is"
            try:
                if arm.recording:
                    arm.stop_recording()
                arm.hold()
            except Exception:  # noqa: BLE001 - a fault here is polled and told like any other
                pass

    # ---- driving it -------------------------------------------------------------------------
    def driving(self) -> Any:
        """The connected arm, or :class:`ArmOfflineError` saying why there is none (call with the lock)."""
        if self.arm is None or not self.arm.alive:
            self.poll()
            raise ArmOfflineError(self.offline or "the connection was lost")
        return self.arm

    def motion(self, run: Callable[[Any], T]) -> T:
        """``run(arm)`` (a blocking motion) outside the lock; its fault is raised here, not polled."""
        with self.lock:
            arm = self.driving()
            if self.moving:
                raise ArmInUseError("a motion of the arm is already running")
            self.moving = True
        try:
            return run(arm)
        except Exception as exc:
            self._reported = str(exc)
            raise
        finally:
            with self.lock:
                self.moving = False

    def pose(self) -> tuple[np.ndarray, np.ndarray, float]:
        """TCP (m), joints (rad), robot time (s) as last streamed (the last known if disconnected)."""
        arm = self.arm
        if arm is not None:
            self._last_pose = arm.pose()
        return self._last_pose

    def poll(self) -> None:
        """Collect a fault that happened outside a motion; start reconnecting a lost arm (every tick)."""
        with self.lock:
            arm = self.arm
            if self.moving or arm is None or self._closed:
                return
            try:
                arm.advance(0.0)  # raises the fault the control thread kept, once
                return
            except Exception as exc:  # noqa: BLE001 - every fault becomes one message
                text = str(exc)
            if not arm.alive:
                self.arm, self.offline = None, text
                self._reconnect_later(arm)
            if text != self._reported:
                self.fault_count, self.fault_text = self.fault_count + 1, text
            self._reported = ""

    def _reconnect_later(self, dead: Any) -> None:
        if self._reconnecting:
            return
        self._reconnecting = True

        def close_dead() -> None:
            try:
                dead.close()
            except Exception:  # noqa: BLE001 - the link is gone already
                pass

        def run() -> None:
            # closing a dead link may wait on libfranka's timeouts: never let it hold up the reconnection
            threading.Thread(target=close_dead, name="franka-close-lost", daemon=True).start()
            while not self._closed:
                time.sleep(RECONNECT_S)
                try:
                    arm = self._open()
                except Exception as exc:  # noqa: BLE001 - not back yet: say why, try again
                    self.offline = str(exc)
                    continue
                with self.lock:
                    self.arm, self.offline = arm, None
                break
            self._reconnecting = False

        threading.Thread(target=run, name="franka-reconnect", daemon=True).start()

    def close(self) -> None:
        """The server stops: halt, then disconnect (the arm is left holding where it is)."""
        self._closed = True
        self.halt()
        with self.lock:
            arm, self.arm = self.arm, None
        if arm is not None:
            arm.close()
