"""``prefteach serve`` as a subprocess on a free port, for end-to-end tests and benchmarks.

The server prints ``prefteach: serving http://HOST:PORT`` on stderr once it listens, then its
experimenter link; the port is read from the first line, so ``--port 0`` works and a restart can
ask for the same port again (with the same ``experimenter_token``, the same link).
See :class:`ServerProcess` for an example (one start: it takes about 2 s).
"""

from __future__ import annotations

import re
import sys

from app.client.child_process import ChildProcess


class ServerProcess(ChildProcess):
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
        super().__init__()
        self.url = ""
        self.experimenter_url = ""

    def start(self) -> ServerProcess:
        cmd = [sys.executable, "-m", "app.cli.main", "serve", "--port", str(self.port), "--db", self.db, *self.extra]
        if self.experimenter_token is not None:
            cmd += ["--experimenter-token", self.experimenter_token]
        self.url = self.experimenter_url = ""

        def ready(line: str) -> bool:  # the experimenter link is the last line printed at start
            match = re.search(r"serving (http://[\d.]+:(\d+))", line)
            if match and not self.url:
                self.url, self.port = match.group(1), int(match.group(2))
            link = re.search(r"experimenter link (\S+)", line)
            if link:
                self.experimenter_url = link.group(1)
            return link is not None

        self.spawn(cmd, ready, what="prefteach serve", timeout=self.startup_s, stderr=True)
        return self
