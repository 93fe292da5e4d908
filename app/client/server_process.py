"""``prefteach serve`` as a subprocess on a free port, for end-to-end tests and benchmarks.

The server prints ``prefteach: serving http://HOST:PORT`` on stderr once it listens, then its
experimenter link; the port is read from the first line, so ``--port 0`` works and a restart can
ask for the same port again (with the same ``experimenter_token``, the same link).
See :class:`ServerProcess` for an example (one start: it takes about 2 s).
"""

from __future__ import annotations

import re
import subprocess
import sys
import threading
import time

from app.client.exceptions import ClientError


class ServerProcess:
    """``prefteach serve --port 0 --db DB`` as a subprocess; ``url`` once it listens (tests, bench).

    ``startup_s`` (s) bounds the wait for the "serving" line; ``log`` keeps the server's stderr;
    ``experimenter_url`` is the experimenter link it printed; ``extra`` are more ``serve`` options.

    Example (``db_path``: where the server keeps its study database):
        >>> with ServerProcess(db_path) as server:
        ...     server.url == f"http://127.0.0.1:{server.port}", "serving" in "".join(server.log)
        (True, True)
        >>> server.proc.poll() is not None   # stopped on leaving the block
        True
    """

    def __init__(
        self,
        db: str,
        port: int = 0,
        startup_s: float = 90.0,
        experimenter_token: str | None = None,
        extra: tuple[str, ...] = (),
    ) -> None:
        self.db, self.port, self.startup_s = db, port, startup_s
        self.experimenter_token, self.extra = experimenter_token, extra
        self.proc: subprocess.Popen | None = None
        self.url = ""
        self.experimenter_url = ""
        self.log: list[str] = []

    def start(self) -> ServerProcess:
        cmd = [sys.executable, "-m", "app.cli.main", "serve", "--port", str(self.port), "--db", self.db, *self.extra]
        if self.experimenter_token is not None:
            cmd += ["--experimenter-token", self.experimenter_token]
        self.proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, bufsize=1)
        found = threading.Event()
        self.url = self.experimenter_url = ""

        def read() -> None:
            assert self.proc is not None and self.proc.stderr is not None
            for line in self.proc.stderr:
                self.log.append(line)
                match = re.search(r"serving (http://[\d.]+:(\d+))", line)
                if match and not self.url:
                    self.url, self.port = match.group(1), int(match.group(2))
                link = re.search(r"experimenter link (\S+)", line)
                if link and not found.is_set():
                    self.experimenter_url = link.group(1)
                    found.set()

        threading.Thread(target=read, daemon=True).start()
        deadline = time.monotonic() + self.startup_s
        while not found.wait(0.2):
            if self.proc.poll() is not None or time.monotonic() > deadline:
                self.stop()
                raise ClientError("prefteach serve did not start: " + "".join(self.log[-20:]))
        return self

    def kill(self) -> None:
        """SIGKILL: the server gets no chance to clean up (the fault test)."""
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait(10)

    def stop(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.kill()

    def __enter__(self) -> ServerProcess:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()
