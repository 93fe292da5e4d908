"""What ``prefteach serve`` uses when it is not told otherwise: address, port, scene, database, capacities,
execution speeds.

Kept apart from the server so the command line can show them in ``--help`` without importing viser.
"""

from __future__ import annotations

import os
from pathlib import Path

# what a simulated arm offers (a real one: 1× only); the page's labels are its one definition
from app.ui_labels import EXECUTION_SPEEDS as EXECUTION_SPEEDS

DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 8080
DEFAULT_SCENARIO = "scenario-1"
# Signed in at once: the most a 2-core machine serves at full speed, by what the web server and the
# arms' processes use (`prefteach bench --only app`, key `client.load`, its `cpu` and `targets`).
DEFAULT_MAX_PARTICIPANTS = 8
# Websockets open at once: the seats' tabs, the experimenter's and reloads in flight with room to
# spare; beyond it a flood of sockets is refused at the handshake instead of costing the server.
DEFAULT_MAX_CONNECTIONS = 64


def default_db_path() -> Path:
    """``$XDG_DATA_HOME/prefteach/study.sqlite`` (default ``~/.local/share/prefteach/study.sqlite``)."""
    base = os.environ.get("XDG_DATA_HOME") or os.path.join(os.path.expanduser("~"), ".local", "share")
    return Path(base) / "prefteach" / "study.sqlite"
