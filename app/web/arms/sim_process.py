"""One participant's simulated arm in a process of its own, so the 1 kHz loops of many participants
run on every core instead of under the server's one GIL.

:class:`SimArmProcess` starts the process (from a fork server that imported MuJoCo and the planner
once, so a start costs a fork and the scene build, ≈ 0.2 s) and calls the arm's methods there:
``call("advance", dt)`` sends the name and arguments down a pipe and waits for the answer. An
exception raised in the process is raised again here with its own class and message. A process
that died (killed, crashed) raises :class:`app.web.exceptions.ArmProcessStoppedError` at the next
call: only that participant's arm is gone.
"""

from __future__ import annotations

import multiprocessing
import threading
from multiprocessing.connection import Connection
from typing import Any

from app.web.exceptions import ArmProcessStoppedError
from app.web.live import PERIOD_S, WallClock
from planner import Context

# The process's imports are paid once, in the fork server, not at every participant's start.
_PRELOAD = ["app.web.arms.sim_arm"]
_POLL_S = 0.5  # how often a waiting call checks that the process is still alive
_REST_POLL_S = 0.5  # an arm at rest is only looked at this often (a request wakes it at once)
_START_LOCK = threading.Lock()
_context: Any = None


def _mp_context() -> Any:
    global _context
    with _START_LOCK:
        if _context is None:
            # fork server: the server's threads (viser's event loop) are never forked with the child
            _context = multiprocessing.get_context("forkserver")
            _context.set_forkserver_preload(_PRELOAD)
        return _context


def start_fork_server() -> None:
    """Start the fork server now (it imports MuJoCo and the planner once: seconds on a busy machine),
    so the first participant's arm does not wait for it."""
    _mp_context()
    from multiprocessing import forkserver

    forkserver.ensure_running()


def _serve(conn: Connection, context: Context) -> None:
    """The arm process: build the arm, then keep it at wall time (stepped at least at 30 Hz unless at
    rest) and answer ``(name, args, answer)`` requests between steps until told to stop. The arm's
    clock is this process's own, so a busy web server cannot slow a recording down."""
    from app.web.arms.sim_arm import SimArm

    arm = SimArm(context)
    clock = WallClock()
    while True:
        try:
            request = conn.recv() if conn.poll(_REST_POLL_S if arm.resting else PERIOD_S) else ()
        except (EOFError, OSError):  # the server went away: nothing left to serve
            return
        if request is None:
            return
        if arm.resting:  # the time at rest is not owed to the arm once it moves again
            clock.restart()
        snapshot = arm.advance(clock.elapsed())
        if not request:
            continue
        name, args, answer = request
        try:
            attr = getattr(arm, name)
            # "advance": the arm was stepped to now above; the caller's dt is the web server's clock
            result = snapshot if name == "advance" else attr(*args) if callable(attr) else attr
            if answer:
                conn.send((True, result))
        except Exception as exc:  # noqa: BLE001 - every error goes back to the caller, who raises it
            if answer:
                conn.send((False, (type(exc), str(exc))))


class SimArmProcess:
    """A :class:`app.web.arms.sim_arm.SimArm` for ``context`` living in its own process.

    Example:
        >>> from planner import load_scenario
        >>> process = SimArmProcess(load_scenario("scenario-1"))
        >>> process.call("mode")
        'hold'
        >>> process.call("advance", 1 / 30).q.shape   # the arm as its process stepped it, 7 joints and the finger
        (8,)
        >>> process.close(); process.alive
        False
    """

    def __init__(self, context: Context) -> None:
        mp = _mp_context()
        self._conn, child = mp.Pipe()
        self._lock = threading.Lock()  # one call waiting for its answer at a time
        self._send_lock = threading.Lock()  # a notice may be sent while a call waits
        self.process = mp.Process(target=_serve, args=(child, context), name="prefteach-arm", daemon=True)
        self.process.start()
        child.close()

    @property
    def alive(self) -> bool:
        """Whether the arm's process is running."""
        return self.process.is_alive()

    @property
    def pid(self) -> int | None:
        """The arm process's id (the CPU figures of ``prefteach bench`` read it)."""
        return self.process.pid

    def call(self, name: str, *args: Any) -> Any:
        """``arm.name(*args)`` (or the attribute ``arm.name``) in the arm's process; its errors raised here."""
        with self._lock:
            try:
                with self._send_lock:
                    self._conn.send((name, args, True))
                while not self._conn.poll(_POLL_S):
                    if not self.process.is_alive():
                        raise ArmProcessStoppedError()
                ok, value = self._conn.recv()
            except (EOFError, OSError) as exc:
                raise ArmProcessStoppedError() from exc
        if ok:
            return value
        cls, message = value
        raise _rebuilt(cls, message)

    def notify(self, name: str, *args: Any) -> None:
        """``arm.name(*args)`` in the arm's process without waiting (a gizmo update on viser's event loop)."""
        try:
            with self._send_lock:
                self._conn.send((name, args, False))
        except OSError as exc:
            raise ArmProcessStoppedError() from exc

    def close(self) -> None:
        """Stop the process (idempotent); a dead one is only reaped."""
        with self._lock:
            if self.process.is_alive():
                try:
                    with self._send_lock:
                        self._conn.send(None)
                except OSError:
                    pass
                self.process.join(2.0)
            if self.process.is_alive():
                self.process.kill()
                self.process.join(2.0)
            self._conn.close()


def _rebuilt(cls: type[BaseException], message: str) -> BaseException:
    """The arm's error as its own class with its own message (its __init__ may take other arguments)."""
    exc = cls.__new__(cls)
    BaseException.__init__(exc, message)
    return exc
