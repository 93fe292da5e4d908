"""The viser server of the teaching app: one :class:`app.web.tab.ParticipantTab` per browser tab.

Each connection gets its own scene, GUI and simulated arm (``client.scene``, ``client.gui``),
built on connect and dropped on disconnect; a reload is a new connection that signs in again
and resumes from the session store.
"""

from __future__ import annotations

import os
import threading
import traceback
import warnings
from pathlib import Path

import viser

import planner
from app.domain.store import Store
from app.web.exceptions import ServerConfigError
from app.web.tab import ParticipantTab
from app.web.task_scene import camera_pose
from planner import load_scenario

# A pose push racing a tab's disconnect (before on_client_disconnect stops its loop) is harmless.
warnings.filterwarnings("ignore", message=r"Queued a \w+ on a closed connection", category=UserWarning)

DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 8080
DEFAULT_SCENARIO = "scenario-1"


def default_db_path() -> Path:
    """``$XDG_DATA_HOME/prefteach/study.sqlite`` (default ``~/.local/share/prefteach/study.sqlite``)."""
    base = os.environ.get("XDG_DATA_HOME") or os.path.join(os.path.expanduser("~"), ".local", "share")
    return Path(base) / "prefteach" / "study.sqlite"


class TeachingServer:
    """A running teaching app: ``TeachingServer(db_path).port``, then ``stop()``.

    ``port=0`` lets the OS choose a free port (read it back from :attr:`port`); viser moves to
    the next free port when the asked one is taken, so always read :attr:`port`.

    Example:
        >>> import contextlib, io
        >>> with contextlib.redirect_stdout(io.StringIO()):   # viser prints a banner at start and stop
        ...     server = TeachingServer(db_path, port=0)
        ...     url = server.url
        ...     server.stop()
        >>> url.startswith("http://127.0.0.1:")
        True
    """

    def __init__(
        self,
        db_path: str | os.PathLike,
        *,
        host: str = DEFAULT_HOST,
        port: int = DEFAULT_PORT,
        scenario: str = DEFAULT_SCENARIO,
        verbose: bool = False,
    ) -> None:
        if isinstance(port, bool) or not isinstance(port, int) or not 0 <= port <= 65535:
            raise ServerConfigError(f"port: must be an integer between 0 and 65535, got {port!r}")
        load_scenario(scenario)  # an unknown scenario fails here, before the port opens
        self.db_path = str(db_path)
        Path(self.db_path).parent.mkdir(parents=True, exist_ok=True)
        Store.open(self.db_path).close()  # a wrong or newer database fails now, not at the first sign-in
        self.scenario = scenario
        self.participants: dict[int, ParticipantTab] = {}
        self._lock = threading.Lock()
        self.host = host
        self.viser = viser.ViserServer(host=host, port=port, label="prefteach", verbose=verbose)
        self.viser.gui.configure_theme(control_width="large", show_share_button=False)
        position, look_at = camera_pose(load_scenario(scenario))
        self.viser.initial_camera.position = tuple(position)
        self.viser.initial_camera.look_at = tuple(look_at)
        self.viser.on_client_connect(self._connected)
        self.viser.on_client_disconnect(self._disconnected)
        # a process's first plan builds the planner's CasADi functions (0.1–0.4 s): now, not at the first Learn
        self.warmed_up = threading.Event()
        threading.Thread(target=self._warm_up, name="planner-warm-up", daemon=True).start()

    def _warm_up(self) -> None:
        try:
            planner.plan(load_scenario(self.scenario))
        except Exception:  # noqa: BLE001 - a failed warm-up only costs the first plan its build time
            traceback.print_exc()
        finally:
            self.warmed_up.set()

    @property
    def port(self) -> int:
        return self.viser.get_port()

    @property
    def url(self) -> str:
        """Where a browser on this machine opens the app (a wildcard host is reached locally)."""
        return f"http://{'127.0.0.1' if self.host in ('0.0.0.0', '::', '') else self.host}:{self.port}"

    def _connected(self, client: viser.ClientHandle) -> None:
        try:
            participant = ParticipantTab(client, db_path=self.db_path, scenario=self.scenario)
        except Exception:  # noqa: BLE001 - one broken tab must not stop the server
            traceback.print_exc()
            client.add_notification("Error", "This page could not be set up; reload it.", color="red")
            return
        with self._lock:
            stale = self.participants.pop(client.client_id, None)
            self.participants[client.client_id] = participant
        if stale is not None:
            stale.close()
        if client.client_id not in self.viser.get_clients():  # closed while we were building
            self._disconnected(client)

    def _disconnected(self, client: viser.ClientHandle) -> None:
        with self._lock:
            participant = self.participants.pop(client.client_id, None)
        if participant is not None:
            participant.close()

    def stop(self) -> None:
        """Close every participant and free the port."""
        with self._lock:
            participants = list(self.participants.values())
            self.participants.clear()
        for participant in participants:
            participant.close()
        self.viser.stop()
