"""``ExperimenterClient``: the experimenter's dashboard driven over viser's websocket, as a browser would.

It opens the experimenter link, reads the participant list the dashboard publishes (the hidden
"Dashboard state"), creates IDs, skips a participant's step and downloads the export. A link
with a wrong secret gets only a page saying so: :class:`ActionRefusedError` on connect.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

from viser import _messages

from app import ui_labels
from app.client.connection import ViserConnection
from app.client.exceptions import ActionRefusedError, ConnectionLostError
from app.client.lookups import first_shown
from app.client.mirror import Mirror


class ExperimenterClient:
    """One experimenter tab: ``participants()``, ``create_ids(...)``, ``skip(pid)``, ``export()``.

    Example (``db_path``: where a server of its own keeps its study database):
        >>> from app.client.server_process import ServerProcess
        >>> with ServerProcess(db_path) as server, ExperimenterClient(server.experimenter_url) as desk:
        ...     new = desk.create_ids(2, prefix="X")
        ...     zip_bytes = desk.export()
        ...     new, [p["participant"] for p in desk.participants()], zip_bytes[:2]
        (['X01', 'X02'], ['X01', 'X02'], b'PK')
    """

    def __init__(self, link: str, *, timeout: float = 60.0) -> None:
        self.link = link
        self.timeout = timeout
        self.conn: ViserConnection | None = None
        self._files: dict[str, dict[str, Any]] = {}
        self._files_cond = threading.Condition()

    def __enter__(self) -> ExperimenterClient:
        return self.connect()

    def __exit__(self, *exc: object) -> None:
        self.close()

    def connect(self) -> ExperimenterClient:
        """Open the link; returns once the dashboard is there (a wrong secret is refused)."""
        self.conn = ViserConnection(self.link, timeout=self.timeout).open()
        self.conn.add_listener(self._on_message)
        shown = self.conn.wait_for(
            lambda m: "dashboard" if m.dashboard is not None else ui_labels.INVALID_LINK in m.modals.values() and "no",
            "the experimenter dashboard",
        )
        if shown != "dashboard":
            self.close()
            raise ActionRefusedError("opening the experimenter link", "the server does not accept this secret")
        return self

    def close(self) -> None:
        if self.conn is not None:
            self.conn.close()
            self.conn = None

    # -- reading -----------------------------------------------------------------------------
    def participants(self) -> list[dict[str, Any]]:
        """Every participant as the dashboard lists them (``ParticipantSummary.to_dict()`` each)."""
        return list(self._conn().read(lambda m: (m.dashboard or {}).get("participants", [])))

    def online(self) -> list[str]:
        """The participant IDs open in a tab now."""
        return list(self._conn().read(lambda m: (m.dashboard or {}).get("online", [])))

    def confidence(self) -> dict[str, dict[str, float]]:
        """Per participant with a belief (asked a question): the robot's confidence per preference, as shown."""
        return dict(self._conn().read(lambda m: (m.dashboard or {}).get("confidence", {})))

    def message(self) -> str:
        """What the dashboard said about its last action."""
        return self._conn().read(lambda m: m.dashboard_status.latest or "")

    # -- actions -----------------------------------------------------------------------------
    def create_ids(self, count: int, *, prefix: str = "P", training_scenario: str | None = None) -> list[str]:
        """Create ``count`` IDs (``training_scenario``: what experiment 2 trains on; None alternates)."""
        before = {p["participant"] for p in self.participants()}

        def created(rows: list[dict[str, Any]]) -> list[str]:
            # only IDs with the prefix: a participant signing in meanwhile also joins the list
            return [
                r["participant"] for r in rows if r["participant"] not in before and r["participant"].startswith(prefix)
            ]

        self._set(ui_labels.NEW_IDS_COUNT, count)
        self._set(ui_labels.NEW_IDS_PREFIX, prefix)
        self._set(ui_labels.NEW_IDS_TRAINING, training_scenario or ui_labels.TRAINING_ALTERNATE)
        self._press(ui_labels.CREATE_IDS, lambda m: len(created((m.dashboard or {}).get("participants", []))) >= count)
        return created(self.participants())

    def skip(self, participant: str) -> dict[str, Any]:
        """Skip ``participant``'s current step; their line of the list afterwards."""
        step = next((p.get("step") for p in self.participants() if p["participant"] == participant), None)
        self._set(ui_labels.SKIP_WHO, participant)
        self._press(ui_labels.SKIP_STEP, lambda m: _step_of(m, participant) not in (None, step))
        return next(p for p in self.participants() if p["participant"] == participant)

    def export(self) -> bytes:
        """Press the export button; the zip file the dashboard sends (every participant's CSV tables)."""
        return self._download(ui_labels.EXPORT_ALL, "the export")

    def analyze(self) -> bytes:
        """Press "Run the analysis"; the zip file the dashboard sends (report.md, figures, statistics)."""
        return self._download(ui_labels.RUN_ANALYSIS, "the analysis")

    def _download(self, button: str, what: str) -> bytes:
        with self._files_cond:
            known = set(self._files)
        self._press(button, lambda m: True)
        with self._files_cond:
            done = self._files_cond.wait_for(lambda: any(self._complete(u) for u in set(self._files) - known), 120.0)
            if not done:
                raise ConnectionLostError(f"{what}'s file did not arrive")
            uuid = next(u for u in set(self._files) - known if self._complete(u))
            return b"".join(self._files[uuid]["parts"][i] for i in range(self._files[uuid]["count"]))

    # -- mechanics ---------------------------------------------------------------------------
    def _conn(self) -> ViserConnection:
        if self.conn is None or not self.conn.connected:
            raise ConnectionLostError(f"not connected to {self.link} (connect() first)")
        return self.conn

    def _set(self, label: str, value: Any) -> None:
        conn = self._conn()
        element = conn.wait_for(lambda m: first_shown(m, label), f"the {label!r} control")
        options = tuple(element.props.get("options", ()))
        if options and value not in options:
            raise ActionRefusedError(f"choosing {value!r} in {label!r}", f"the options are {', '.join(options)}")
        conn.set_value(element, value)

    def _press(self, label: str, done: Callable[[Mirror], Any]) -> None:
        """Press a dashboard button; done once its message arrived and ``done(mirror)`` holds."""
        conn = self._conn()
        button = conn.wait_for(lambda m: first_shown(m, label, "Button"), f"the {label!r} button")
        seen = conn.read(lambda m: m.dashboard_status.seq)
        conn.set_value(button, True)

        def answered(m: Mirror) -> bool:
            news = m.dashboard_status.values[seen:]
            if news and ui_labels.is_refusal(news[-1]):
                raise ActionRefusedError(label, ui_labels.refusal_reason(news[-1]))
            return bool(news) and bool(done(m))

        conn.wait_for(answered, f"the dashboard's answer to {label!r}")

    def _on_message(self, message: _messages.Message, _arrived: float) -> None:
        if isinstance(message, _messages.FileTransferStartDownload):
            with self._files_cond:
                self._files[message.transfer_uuid] = {"count": message.part_count, "parts": {}}
                self._files_cond.notify_all()
        elif isinstance(message, _messages.FileTransferPart) and message.transfer_uuid in self._files:
            with self._files_cond:
                self._files[message.transfer_uuid]["parts"][message.part_index] = bytes(message.content)
                self._files_cond.notify_all()

    def _complete(self, uuid: str) -> bool:
        file = self._files[uuid]
        return len(file["parts"]) == file["count"]


def _step_of(m: Mirror, participant: str) -> str | None:
    return next(
        (p.get("step") for p in (m.dashboard or {}).get("participants", []) if p["participant"] == participant), None
    )
