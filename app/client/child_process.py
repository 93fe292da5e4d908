"""A command run as a child process until it prints that it is ready, then stopped or killed.

What the end-to-end tests and benchmarks need of a server they start (``prefteach serve``,
franky-sim): wait for its "ready" line, keep what it printed for the error that says why it did
not start, and stop it politely (``stop``) or as a crash would (``kill``).
"""

from __future__ import annotations

import signal
import subprocess
import threading
import time
from collections.abc import Callable
from typing import Self

from app.client.exceptions import ClientError


class ChildProcess:
    """``cmd`` in a child process whose output lines are read on a thread into ``log``.

    :meth:`spawn` returns once ``ready(line)`` is true for a line (a ``ClientError`` with the last
    lines printed if it exits or ``timeout`` s pass first); :meth:`stop` sends ``stop_signal`` and
    waits up to 10 s before killing it. A subclass says how it starts (:meth:`start`, which calls
    :meth:`spawn`) and is then a context manager: started on entry, stopped on leaving.

    Example:
        >>> import sys
        >>> child = ChildProcess()
        >>> script = "import time; print('ready', flush=True); time.sleep(60)"
        >>> child.spawn([sys.executable, "-c", script], lambda line: "ready" in line, what="the example")
        >>> child.log, child.proc.poll() is None
        (['ready\\n'], True)
        >>> child.stop(); child.proc.returncode is not None
        True
    """

    def __init__(self, stop_signal: int = signal.SIGTERM) -> None:
        self.stop_signal = stop_signal
        self.proc: subprocess.Popen[str] | None = None
        self.log: list[str] = []

    def spawn(
        self,
        cmd: list[str],
        ready: Callable[[str], bool],
        *,
        what: str,
        timeout: float = 60.0,
        stderr: bool = False,
    ) -> None:
        """Start ``cmd`` (``what`` names it in the error) and wait for its ready line, read from stdout
        (or from stderr, with ``stderr``)."""
        if stderr:
            self.proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, bufsize=1)
        else:
            self.proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, bufsize=1)
        stream = self.proc.stderr if stderr else self.proc.stdout
        found = threading.Event()

        def read() -> None:
            assert stream is not None
            for line in stream:
                self.log.append(line)
                if not found.is_set() and ready(line):
                    found.set()

        threading.Thread(target=read, daemon=True).start()
        deadline = time.monotonic() + timeout
        while not found.wait(0.2):
            if self.proc.poll() is not None or time.monotonic() > deadline:
                self.stop()
                raise ClientError(f"{what} did not start: " + "".join(self.log[-20:]))

    def start(self) -> Self:
        """Spawn the command and wait until it is ready (a subclass knows its command and its ready line)."""
        raise NotImplementedError(f"{type(self).__name__} must say how it starts (start() calls spawn())")

    def __enter__(self) -> Self:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def kill(self) -> None:
        """SIGKILL: the child gets no chance to clean up, as in a crash."""
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait(10)

    def stop(self) -> None:
        """``stop_signal``, then SIGKILL if it has not exited after 10 s (idempotent)."""
        if self.proc is not None and self.proc.poll() is None:
            self.proc.send_signal(self.stop_signal)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.kill()
