"""The viser server of the teaching app: one :class:`app.web.tab.ParticipantTab` per browser tab.

Each connection gets the sign-in page on connect and, once signed in, its own scene, GUI and
simulated arm (``client.scene``, ``client.gui``), dropped on disconnect (with ``robot="franka:HOST"``
every tab instead sees the server's one real arm, held by one tab at a time:
:mod:`app.web.arms.tab_real_arm`); a reload is a new connection that signs in again and resumes from
the session store. A tab opened with the experimenter link
(:attr:`TeachingServer.experimenter_url`) also gets the dashboard (:mod:`app.web.dashboard`);
one with a wrong secret gets a page saying so and nothing else.
"""

from __future__ import annotations

import logging
import os
import threading
import warnings
from collections.abc import Sequence
from pathlib import Path

import viser

import planner
from app import ui_labels
from app.domain.exceptions import StoreFileLostError
from app.domain.private_files import make_private_folders
from app.domain.recording_limits import MAX_RECORDING_S
from app.domain.store import FILE_CHECK_INTERVAL_S, Store
from app.web import wording
from app.web.access import check_token, new_token, opening_path, role_of
from app.web.arms import IN_PROCESS_DEFAULT, ArmFactory, sim_arms, start_fork_server
from app.web.claims import OpenSessions
from app.web.dashboard import ExperimenterDesk
from app.web.defaults import (
    DEFAULT_HOST,
    DEFAULT_MAX_CONNECTIONS,
    DEFAULT_MAX_PARTICIPANTS,
    DEFAULT_PORT,
    DEFAULT_SCENARIO,
)
from app.web.exceptions import ServerConfigError
from app.web.guard import guarded_viser, parse_origin
from app.web.gui.study_pages import NoticePage, refused_link_page
from app.web.scene import camera_pose
from app.web.scene.arm_view import shared_urdf
from app.web.tab import ParticipantTab
from planner import load_scenario

log = logging.getLogger(__name__)

# A pose push racing a tab's disconnect (before on_client_disconnect stops its loop) is harmless.
warnings.filterwarnings("ignore", message=r"Queued a \w+ on a closed connection", category=UserWarning)


class TeachingServer:
    """A running teaching app: ``TeachingServer(db_path).port``, then ``stop()``.

    ``port=0`` lets the OS choose a free port (read it back from :attr:`port`); viser moves to
    the next free port when the asked one is taken, so always read :attr:`port`.
    ``experimenter_token`` is the secret of the experimenter link (made here if not given);
    ``require_created_ids`` lets participants sign in only with IDs the experimenter created;
    ``max_participants`` bounds how many are signed in at once (a sign-in beyond it gets the "full" page).
    ``robot`` is ``"sim"`` (each tab its simulated Panda) or ``"franka:HOST"`` (one real arm).
    ``max_recording_s`` is when a demonstration stops by itself (tests shorten it).
    ``allow_origins`` are the pages' origins besides the server's own that may connect (a reverse
    proxy's, e.g. ``https://study.lab.example``); ``max_connections`` bounds the websockets open at
    once (:mod:`app.web.guard`: :attr:`guard` counts them, :attr:`gate` drops the messages the study does not use).

    Example:
        >>> import contextlib, io
        >>> with contextlib.redirect_stdout(io.StringIO()):   # viser prints a banner at start and stop
        ...     server = TeachingServer(db_path, port=0)
        ...     url, link = server.url, server.experimenter_url
        ...     server.stop()
        >>> url.startswith("http://127.0.0.1:"), link.startswith(f"{url}/?websocket=ws://")
        (True, True)
    """

    def __init__(
        self,
        db_path: str | os.PathLike,
        *,
        host: str = DEFAULT_HOST,
        port: int = DEFAULT_PORT,
        scenario: str = DEFAULT_SCENARIO,
        verbose: bool = False,
        experimenter_token: str | None = None,
        require_created_ids: bool = False,
        max_participants: int | None = DEFAULT_MAX_PARTICIPANTS,
        robot: str = "sim",
        max_recording_s: float = MAX_RECORDING_S,
        allow_origins: Sequence[str] = (),
        max_connections: int = DEFAULT_MAX_CONNECTIONS,
    ) -> None:
        if max_participants is not None and (isinstance(max_participants, bool) or max_participants < 1):
            raise ServerConfigError(f"max_participants: must be a positive integer or None, got {max_participants!r}")
        if isinstance(port, bool) or not isinstance(port, int) or not 0 <= port <= 65535:
            raise ServerConfigError(f"port: must be an integer between 0 and 65535, got {port!r}")
        if isinstance(max_connections, bool) or not isinstance(max_connections, int) or max_connections < 1:
            raise ServerConfigError(f"max_connections: must be a positive integer, got {max_connections!r}")
        for origin in allow_origins:
            parse_origin(origin)  # a malformed origin fails here, before the port opens
        self.experimenter_token = new_token() if experimenter_token is None else check_token(experimenter_token)
        self.require_created_ids = require_created_ids
        self.max_recording_s = max_recording_s
        load_scenario(scenario)  # an unknown scenario fails here, before the port opens
        self.db_path = str(db_path)
        make_private_folders(Path(self.db_path).parent)  # a folder made here is 0700; an existing one is left
        # Opened now: a wrong or newer database fails before the port opens; kept open, it is the file every
        # page's data goes to, watched for a deletion or replacement (_watch_file) that no commit may miss.
        self._file = Store.open(self.db_path)
        self.data_lost: str | None = None  # why nothing can be saved any more, once the file is lost
        self._stopped = threading.Event()
        # a real arm is connected now (an unreachable one fails before the port opens); simulated ones are
        # made at sign-in, at most one per seat
        self.arms = _arms(robot, max_participants)
        # simulated arms step in processes of their own; a real arm's state streams into this one
        self._arm_processes = not IN_PROCESS_DEFAULT and self.arms.robot == "sim"
        self.scenario = scenario
        self.participants: dict[int, ParticipantTab] = {}
        self.desks: dict[int, ExperimenterDesk] = {}
        self._lock = threading.Lock()
        self.host = host
        self.viser, self.guard, self.gate = guarded_viser(
            host, port, allow_origins=allow_origins, max_connections=max_connections, label="prefteach", verbose=verbose
        )
        self.viser.gui.configure_theme(control_width="large", show_share_button=False)
        position, look_at = camera_pose(load_scenario(scenario))
        self.viser.initial_camera.position = tuple(position)
        self.viser.initial_camera.look_at = tuple(look_at)
        self.sessions = OpenSessions(
            alive=lambda client_id: client_id in self.viser.get_clients(), capacity=max_participants
        )
        self.viser.on_client_connect(self._connected)
        self.viser.on_client_disconnect(self._disconnected)
        self.guard.open_doors()  # tabs connect only now that their connect callback is in place
        # a process's first plan builds the planner's CasADi functions (0.1–0.4 s): now, not at the first Learn
        self.warmed_up = threading.Event()
        threading.Thread(target=self._warm_up, name="planner-warm-up", daemon=True).start()
        threading.Thread(target=self._watch_file, name="prefteach-db-watch", daemon=True).start()

    def _watch_file(self) -> None:
        """Every FILE_CHECK_INTERVAL_S: if the database file is gone, replaced or unwritable, every
        tab (the dashboard's too) gets the page saying nothing more can be saved (the store logs it)."""
        while not self._stopped.wait(FILE_CHECK_INTERVAL_S):
            problem = self._file.file_problem()
            if problem is None:
                continue
            self.data_lost = str(StoreFileLostError(self.db_path, problem))
            with self._lock:
                tabs = list(self.participants.values())
            for tab in tabs:
                tab.show_data_lost(self.data_lost)
            return

    def _warm_up(self) -> None:
        try:
            if self._arm_processes:
                start_fork_server()  # the arms' processes come from it
            shared_urdf()  # the arm's meshes (1.5 s to load) are shown from the first sign-in on
            planner.plan(load_scenario(self.scenario))
        except Exception:  # noqa: BLE001 - a failed warm-up only costs the first plan its build time
            log.exception("the planner's warm-up failed (the first plan builds its functions instead)")
        finally:
            self.warmed_up.set()

    @property
    def port(self) -> int:
        return self.viser.get_port()

    @property
    def url(self) -> str:
        """Where a browser on this machine opens the app (a wildcard host is reached locally)."""
        return f"http://{'127.0.0.1' if self.host in ('0.0.0.0', '::', '') else self.host}:{self.port}"

    @property
    def experimenter_url(self) -> str:
        """The experimenter link: a tab opened with it gets the dashboard and free play."""
        return ui_labels.experimenter_link(self.url, self.experimenter_token)

    def _connected(self, client: viser.ClientHandle) -> None:
        role = role_of(opening_path(self.viser, client), self.experimenter_token)
        if role == "refused":
            refused_link_page(client.gui)
            return
        if self.data_lost is not None:  # no sign-in may start on a lost file: the page says why
            NoticePage(client.gui, ui_labels.DATA_NOT_SAVED, wording.data_not_saved(self.data_lost))
            return
        desk: ExperimenterDesk | None = None
        try:
            if role == "experimenter":
                desk = ExperimenterDesk(client, self.db_path, online=self.sessions.online, moved_on=self._moved_on)
            participant = ParticipantTab(
                client,
                db_path=self.db_path,
                scenario=self.scenario,
                experimenter=desk is not None,
                sessions=self.sessions,
                require_created=self.require_created_ids,
                container=desk.free_play_tab if desk is not None else None,
                arms=self.arms,
                max_recording_s=self.max_recording_s,
            )
        except Exception:  # noqa: BLE001 - one broken tab must not stop the server
            log.exception("setting up a tab failed")
            if desk is not None:
                desk.close()
            client.add_notification("Error", "This page could not be set up; reload it.", color="red")
            return
        with self._lock:
            stale = self.participants.pop(client.client_id, None)
            self.participants[client.client_id] = participant
            if desk is not None:
                self.desks[client.client_id] = desk
        if stale is not None:
            stale.close()
        if client.client_id not in self.viser.get_clients():  # closed while we were building
            self._disconnected(client)

    def _moved_on(self, participant: str) -> None:
        """The experimenter skipped ``participant``'s step: their open tab (if any) shows the new one."""
        holder = self.sessions.holder(participant)
        with self._lock:
            tab = self.participants.get(holder) if holder is not None else None
        if tab is not None:
            tab.submit(tab.moved_on_by_experimenter)

    def _disconnected(self, client: viser.ClientHandle) -> None:
        with self._lock:
            participant = self.participants.pop(client.client_id, None)
            desk = self.desks.pop(client.client_id, None)
        if participant is not None:
            participant.close()
        self.arms.release(client.client_id)  # a real arm this tab held is halted and free again
        if desk is not None:
            desk.close()

    def stop(self) -> None:
        """Close every tab and free the port."""
        with self._lock:
            participants = list(self.participants.values())
            desks = list(self.desks.values())
            self.participants.clear()
            self.desks.clear()
        for participant in participants:
            participant.close()
        for desk in desks:
            desk.close()
        self.arms.close()
        self._stopped.set()
        self._file.close()
        self.viser.stop()


def _arms(robot: str, seats: int | None) -> ArmFactory:
    """The arms of a ``--robot`` value: ``"sim"`` (at most ``seats`` alive) or ``"franka:HOST"``
    (connected now), else RobotSpecError."""
    from robot.connect import parse_robot

    kind, _host = parse_robot(robot)
    if kind == "sim":
        return sim_arms(seats)
    from app.web.arms import real_arms

    return real_arms(robot)
