"""The experimenter's tab: the dashboard (all participants, what the robot is unsure of about each
one it asked questions, new IDs, skip a step, export) and free play.

Only a tab that presented the experimenter secret gets one (:mod:`app.web.access`). The list is
read from the study database every :data:`POLL_S` seconds (other tabs and other processes write
it) and after each dashboard action; the actions run one at a time on the desk's own worker.
"""

from __future__ import annotations

import io
import logging
import tempfile
import threading
import zipfile
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import viser

from app import ui_labels
from app.domain.comparisons import confidences
from app.domain.exceptions import ProtocolError
from app.domain.export import export_zip
from app.domain.roster import create_ids, list_participants, skip_step
from app.domain.store import Store
from app.exceptions import expected_errors
from app.web import wording
from app.web.exceptions import ActionNotPossibleError
from app.web.gui.dashboard import NOBODY, DashboardPanel

log = logging.getLogger(__name__)

POLL_S = 2.0
EXPORT_NAME = "prefteach-study.zip"
ANALYSIS_NAME = "prefteach-analysis.zip"


class ExperimenterDesk:
    """The dashboard of one experimenter tab, in a tab group whose second tab (:attr:`free_play_tab`)
    holds the sign-in for a free-play session.

    ``online()`` names the participant IDs open in a tab now; ``moved_on(pid)`` is told after a skip,
    so that participant's open tab can show its new step.

    Example (the buttons call these methods on the desk's worker):
        >>> desk = ExperimenterDesk(client, db_path, online=list, moved_on=print)
        >>> desk.panel.prefix.value = "D"
        >>> desk.create_ids()
        'Created D01. Give each participant one ID: they type it at sign-in.'
        >>> desk.refresh()   # as after every action, and every POLL_S seconds
        >>> "| D01 | not signed in yet |" in desk.panel.table.content
        True
        >>> desk.export().startswith("Exported everyone's data")
        True
        >>> desk.close()
    """

    def __init__(
        self,
        client: viser.ClientHandle,
        db_path: str,
        *,
        online: Callable[[], list[str]],
        moved_on: Callable[[str], None],
    ) -> None:
        self.client, self.db_path = client, db_path
        self._online, self._moved_on = online, moved_on
        self._store = Store.open(db_path, create=False)  # the server made it: a missing file is a fault
        self._closed = threading.Event()
        self._worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix=f"prefteach-desk-{client.client_id}")
        tabs = client.gui.add_tab_group()
        with tabs.add_tab(ui_labels.DASHBOARD_TAB):
            self.panel = DashboardPanel(client.gui)
        self.free_play_tab = tabs.add_tab(ui_labels.FREE_PLAY_TAB)
        for button, action in (
            (self.panel.create, self.create_ids),
            (self.panel.skip, self.skip),
            (self.panel.export, self.export),
            (self.panel.analyze, self.analyze),
        ):
            button.on_click(self._clicker(action, str(button.label)))
        self.refresh()
        self._poller = threading.Thread(target=self._poll, name=f"prefteach-desk-poll-{client.client_id}", daemon=True)
        self._poller.start()

    # ---- actions (each returns the dashboard message) -------------------------------------

    def create_ids(self) -> str:
        training = str(self.panel.training.value)
        ids = create_ids(
            self._store,
            int(self.panel.count.value),
            prefix=str(self.panel.prefix.value),
            training_scenario=None if training == ui_labels.TRAINING_ALTERNATE else training,
        )
        return f"Created {', '.join(ids)}. Give each participant one ID: they type it at sign-in."

    def skip(self) -> str:
        who = str(self.panel.skip_who.value)
        if who == NOBODY:
            raise ActionNotPossibleError("choose a participant who has signed in")
        try:
            state = skip_step(self.db_path, who)
        except ProtocolError:
            raise ActionNotPossibleError(
                f"{who}'s step ends with their own demonstration, so it cannot be skipped"
            ) from None
        self._moved_on(who)
        return f"Moved {who} on. {who} is now at {wording.progress(state).lower()}: {wording.step_title(state)}."

    def export(self) -> str:
        content = export_zip(self.db_path)
        self.client.send_file_download(EXPORT_NAME, content, save_immediately=True)  # the browser saves it
        count = len(list_participants(self._store))
        return f"Exported everyone's data ({count} IDs) as {EXPORT_NAME}: one CSV file per table."

    def analyze(self) -> str:
        # imported here: matplotlib and scipy.stats would add ≈ 0.8 s to every server start
        from app.domain.analysis.output import write_analysis
        from app.domain.analysis.study import analyse_study

        # the domain's analysis, as prefteach analyze runs it; the database is only read
        with tempfile.TemporaryDirectory(prefix="prefteach-analysis-") as out:
            analysis = analyse_study(self.db_path)
            write_analysis(analysis, out)
            buffer = io.BytesIO()
            with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as zf:
                for path in sorted(Path(out).rglob("*")):
                    if path.is_file():
                        zf.write(path, str(path.relative_to(out)))
        self.client.send_file_download(ANALYSIS_NAME, buffer.getvalue(), save_immediately=True)
        cohort = analysis.cohort
        return (
            f"Analysed experiment 1 (n = {len(cohort.experiment1)}) and experiment 2 (n = {len(cohort.experiment2)}),"
            f" {len(cohort.excluded)} exclusion(s): {ANALYSIS_NAME} holds report.md, the figures and the tables."
        )

    # ---- plumbing -------------------------------------------------------------------------

    def refresh(self) -> None:
        """Read the list and the confidences of everyone with a belief afresh and redraw them."""
        self.panel.show(list_participants(self._store), self._online(), confidences(self._store))

    def _clicker(self, action: Callable[[], str], title: str) -> Callable:
        async def clicked(_event: viser.GuiEvent) -> None:  # async: clicks are queued in the order they came
            if not self._closed.is_set():
                self._worker.submit(self._run, action, title)

        return clicked

    def _run(self, action: Callable[[], str], title: str) -> None:
        try:
            message = action()
        except expected_errors() as exc:
            message = ui_labels.refused(title, exc)
        except Exception as exc:  # noqa: BLE001 - a bug must not take the dashboard down
            log.exception("experimenter action %r failed", title)
            message = ui_labels.failed_unexpectedly(title, exc)
        if self._closed.is_set():
            return
        try:
            self.refresh()
        except Exception:  # noqa: BLE001 - keep the page; the log has the traceback
            log.exception("refreshing the dashboard after %r failed", title)
        self.panel.say(message)

    def _poll(self) -> None:
        while not self._closed.wait(POLL_S):
            try:
                self.refresh()
            except Exception:  # noqa: BLE001 - a failed poll is retried at the next one
                if not self._closed.is_set():
                    log.exception("polling the dashboard failed")

    def close(self) -> None:
        """Stop polling and the worker and close the database connection (without waiting: called on disconnect)."""
        self._closed.set()
        self._worker.shutdown(wait=False, cancel_futures=True)
        self._store.close()
