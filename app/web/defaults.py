"""What ``prefteach serve`` uses when it is not told otherwise: address, port, scene, database, capacities.

Kept apart from the server so the command line can show them in ``--help`` without importing viser.
"""

from __future__ import annotations

import os
from pathlib import Path

DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 8080
DEFAULT_SCENARIO = "scenario-1"
# Signed in at once: at 8 the web server and the arms' processes took 1.2 of this 2-core machine's
# cores (README, "Many participants at once"); the load bench (app.bench.load) checks what they feel.
DEFAULT_MAX_PARTICIPANTS = 8
# Websockets open at once: the seats' tabs, the experimenter's and reloads in flight with room to
# spare; beyond it a flood of sockets is refused at the handshake instead of costing the server.
DEFAULT_MAX_CONNECTIONS = 64


def default_db_path() -> Path:
    """``$XDG_DATA_HOME/prefteach/study.sqlite`` (default ``~/.local/share/prefteach/study.sqlite``)."""
    base = os.environ.get("XDG_DATA_HOME") or os.path.join(os.path.expanduser("~"), ".local", "share")
    return Path(base) / "prefteach" / "study.sqlite"
