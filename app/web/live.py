"""The paced loop that steps one participant's simulated arm and pushes its pose to the browser.

viser delivers pose updates reliably at ≈ 30 Hz but drops them above ≈ 50 Hz, and an unpaced loop
starves its delivery thread; so ticks are paced: at most every :data:`MIN_PERIOD_S`, at least
every :data:`PERIOD_S`, and woken early by a gizmo update so the arm answers a drag promptly.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable

log = logging.getLogger(__name__)

PERIOD_S = 1 / 30  # 30 Hz: smooth motion in the browser, half of viser's drop threshold
MIN_PERIOD_S = 1 / 45  # an early wake-up never pushes faster than 45 Hz (below the ≈ 50 Hz drop)
MAX_STEP_S = 0.1  # a stalled tick (GC, busy CPU) advances the sim at most this much at once
MAX_BACKLOG_S = 1.0  # wall time beyond MAX_STEP_S is made up in the next ticks, up to this much


class WallClock:
    """Wall seconds to step by since the last :meth:`elapsed`: at most :data:`MAX_STEP_S` at once, the
    rest (up to :data:`MAX_BACKLOG_S`) carried to the next calls, so a stepped clock keeps wall time.

    Example:
        >>> clock = WallClock()
        >>> 0.0 <= clock.elapsed() <= MAX_STEP_S
        True
    """

    def __init__(self) -> None:
        self.last = time.perf_counter()
        self._backlog = 0.0

    def restart(self) -> None:
        """Nothing is owed from before now (the stepped thing was at rest)."""
        self.last = time.perf_counter()
        self._backlog = 0.0

    def elapsed(self) -> float:
        now = time.perf_counter()
        owed = self._backlog + now - self.last
        dt, self.last = min(owed, MAX_STEP_S), now
        self._backlog = min(owed - dt, MAX_BACKLOG_S)
        return dt


class LiveLoop:
    """Calls ``tick(dt)`` on its own thread with the wall time ``dt`` (s) since the previous tick.

    ``dt`` is capped at :data:`MAX_STEP_S` so a stall never makes the arm jump; the time beyond the
    cap (up to :data:`MAX_BACKLOG_S`) is added to the next ticks, so the arm's clock keeps the
    person's and a recorded demonstration lasts as long as it was shown. A tick that raises is
    logged and the loop keeps running: one bad frame must not freeze a participant's arm.

    Example:
        >>> loop = LiveLoop(lambda dt: None, name="participant-1")
        >>> loop.start(); loop.wake(); loop.stop()
    """

    def __init__(self, tick: Callable[[float], None], *, name: str = "live") -> None:
        self._tick = tick
        self._wake = threading.Event()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name=f"prefteach-live-{name}", daemon=True)
        self.ticks = 0

    def start(self) -> None:
        """Start ticking."""
        self._thread.start()

    def wake(self) -> None:
        """Tick as soon as the pacing allows (a gizmo moved)."""
        self._wake.set()

    def stop(self, timeout: float = 2.0) -> None:
        """Stop and join the thread (idempotent)."""
        self._stop.set()
        self._wake.set()
        if self._thread.is_alive() and threading.current_thread() is not self._thread:
            self._thread.join(timeout)

    def _run(self) -> None:
        clock = WallClock()
        last_error = ""
        while not self._stop.is_set():
            self._wake.wait(max(0.0, clock.last + PERIOD_S - time.perf_counter()))
            self._wake.clear()
            if self._stop.is_set():
                break
            since = time.perf_counter() - clock.last
            if since < MIN_PERIOD_S:
                time.sleep(MIN_PERIOD_S - since)
            dt = clock.elapsed()
            try:
                self._tick(dt)
                last_error = ""
            except Exception as exc:  # noqa: BLE001 - keep the arm alive; the traceback goes to the log
                if repr(exc) != last_error:  # once per run of the same failure, not 30 times a second
                    log.exception("the arm loop's tick failed (logged once while it fails the same way)")
                last_error = repr(exc)
            self.ticks += 1
