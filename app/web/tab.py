"""One connected browser: its scene, GUI and simulated arm, wired to a :class:`TeachingSession`.

The browser's clicks and drags become session calls; the session's state becomes the scene and
the GUI. Nothing a reload would lose lives here: after sign-in, everything is read back from the
session store (a pending, not yet learned demonstration is the only thing a reload drops).

A tab is cheap until it signs in: before, it has the sign-in page only (no arm, no scene, no
session, no loop), so tabs left at the sign-in page or reloaded in a burst cost the server next
to nothing. A successful sign-in (a seat is free, :mod:`app.web.claims`) starts the arm at the
session's scene and builds the teaching page; a tab closed while its arm starts has it closed.

Actions (:mod:`app.web.actions`) run one at a time, in click order, on a per-participant worker
thread; each ends by writing its outcome into "Status" (with what to do next, :mod:`app.web.wording`)
and the session state into the hidden "Session state".
"""

from __future__ import annotations

import contextlib
import json
import logging
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np
import viser

from app import ui_labels
from app.domain.exceptions import StoreFileLostError
from app.domain.recording_limits import MAX_RECORDING_S
from app.domain.snapshot import trajectory_of
from app.exceptions import expected_errors
from app.web import wording
from app.web.actions import Actions
from app.web.arm_loop import ArmLoop
from app.web.arms import ArmFactory, TabArm, sim_arms
from app.web.claims import OpenSessions
from app.web.exceptions import ArmProcessStoppedError, NotCreatedError, ServerFullError
from app.web.gui.plots import LearningPlots
from app.web.gui.scene_panel import ScenePanel
from app.web.gui.study_pages import NoticePage, SignInPage
from app.web.gui.teach_panel import TeachPanel
from app.web.live import LiveLoop
from app.web.logs import participant_context
from app.web.pushes_view import PushView
from app.web.questions import QuestionView
from app.web.rating_pages import RatingPages
from app.web.scene import EDITED_SUFFIX, ArmView, SceneEditor, TaskScene, TraceView, aim_camera
from app.web.teaching_page import build_teaching_page
from planner import Context, load_scenario

log = logging.getLogger(__name__)


class ParticipantTab:
    """Everything one browser tab sees and does. Created on connect, closed on disconnect.

    ``experimenter=True``: the experimenter's tab (free play may be chosen at sign-in, the weight
    charts and the tracking error are shown), built inside ``container`` (its "Free play" tab).
    ``sessions`` keeps one tab per participant ID; ``require_created`` refuses IDs the experimenter
    did not create (:mod:`app.domain.roster`). ``arms`` makes the tab's arm (default: its own simulated
    Panda; :func:`app.web.arms.real_arms`: a view of the server's one real arm). A recording stops
    by itself after ``max_recording_s`` (default :data:`app.domain.recording_limits.MAX_RECORDING_S`).

    Example:
        >>> tab = ParticipantTab(client, db_path=db_path, scenario="scenario-1")
        >>> tab.session is None, hasattr(tab, "arm")   # the sign-in page only: no arm, no scene yet
        (True, False)
        >>> tab.sign_in("TAB-01").startswith("Signed in as TAB-01"), tab.arm.mode   # the arm holds at the start
        (True, 'hold')
        >>> tab.close()
    """

    # built at sign-in
    arm: TabArm
    task: TaskScene
    view: ArmView
    traces: TraceView
    live: LiveLoop
    panel: TeachPanel
    scene_panel: ScenePanel
    plots: LearningPlots
    editor: SceneEditor
    pages: RatingPages
    questions: QuestionView
    pushes: PushView

    def __init__(
        self,
        client: viser.ClientHandle,
        *,
        db_path: str,
        scenario: str,
        experimenter: bool = False,
        sessions: OpenSessions | None = None,
        require_created: bool = False,
        container: Any = None,
        arms: ArmFactory | None = None,
        max_recording_s: float = MAX_RECORDING_S,
    ) -> None:
        self.client = client
        self.max_recording_s = max_recording_s  # a recording stops by itself after this long
        self.db_path = db_path
        self.experimenter = experimenter
        self.sessions = sessions or OpenSessions(alive=lambda _client_id: False)
        self.require_created = require_created
        self._container = container
        self.session: Any = None
        self.context: Context = load_scenario(scenario)
        self.state: dict[str, Any] = {}
        self.closed = threading.Event()
        self._arm_lock = threading.Lock()  # the arm is kept, or closed, on one side of the tab's close
        self._worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix=f"prefteach-actions-{client.client_id}")
        self.shown_plan: Any = None
        self.arm_loop = ArmLoop(self)
        self.executed_trace: list[np.ndarray] = []
        self._data_lost_lock = threading.Lock()
        self._data_lost_page: NoticePage | None = None
        self._aimed_at = _scenario_of(self.context)  # the server's initial camera frames this one
        self._aimed_step: Any = None
        self.arms = arms or sim_arms()  # each tab its simulated arm, or a view of the server's real one
        self.actions = Actions(self)
        with self.within():
            self.sign_in_page = SignInPage(
                client.gui, lambda pid, free: self.submit(self.sign_in, pid, free), experimenter=experimenter
            )

    def within(self) -> contextlib.AbstractContextManager:
        """GUI built inside this tab's container (the experimenter's "Free play" tab), or at the top level."""
        return self._container if self._container is not None else contextlib.nullcontext()

    # ---- plumbing -------------------------------------------------------------------------

    def submit(self, action: Callable[..., str | None], *args: Any) -> None:
        """Queue ``action(*args)`` on this participant's worker; its returned text goes to Status."""
        if not self.closed.is_set():
            self._worker.submit(self._run, action, *args)

    def _run(self, action: Callable[..., str | None], *args: Any) -> None:
        participant = self.session.participant if self.session is not None else None
        with participant_context(participant, self.state.get("step")):  # every record it logs names them
            self._act(action, *args)

    def _act(self, action: Callable[..., str | None], *args: Any) -> None:
        step_before = self.state.get("step")
        try:
            message = action(*args)
        except expected_errors() as exc:
            message = ui_labels.refused(_title(action), exc)
            self.notify(message, error=True)
            if isinstance(exc, StoreFileLostError):
                self.show_data_lost(str(exc))
        except Exception as exc:  # noqa: BLE001 - a bug must not take the participant's page down
            log.exception("%s failed", _title(action))
            message = ui_labels.failed_unexpectedly(_title(action), exc)
            self.notify(message, error=True)
        if self.session is None or self.closed.is_set():
            return
        try:
            self.panel.busy(False)
            self.refresh()
        except Exception:  # noqa: BLE001 - keep the page; the log has the traceback
            log.exception("refreshing the page after %s failed", _title(action))
        if message and step_before is not None and self.state.get("step") != step_before:
            message = wording.joined(message, wording.moved_on(self.state))  # what the new step asks
        elif message and getattr(action, "tells_what_next", False) and not ui_labels.is_refusal(message):
            message = wording.joined(message, wording.what_now(self.state))
        if message:
            self.panel.set_status(message)

    def notify(self, text: str, *, error: bool = False) -> None:
        """A notification in this tab only (red for refusals)."""
        self.client.add_notification(
            "Not accepted" if error else "Done", text, color="red" if error else "green", auto_close_seconds=8.0
        )

    def moved_on_by_experimenter(self) -> str:
        """The experimenter skipped this participant's step: drop what was pending and show the new step."""
        self.actions.pending = None
        return "The experimenter moved you on."

    def close(self) -> None:
        """Stop the arm loop, the arm and the worker; a demonstration in progress is dropped, nothing
        stored is touched. An arm still starting is closed by the sign-in that starts it."""
        with self._arm_lock:
            first = not self.closed.is_set()
            self.closed.set()
        if first and self.session is not None:
            self._worker.submit(self.session.close)  # after any running action: never under its feet
        if hasattr(self, "live"):
            self.live.stop()
        if hasattr(self, "arm"):
            with contextlib.suppress(ArmProcessStoppedError):
                self.arm.cancel_recording()
            self.arm.close()  # a simulated arm's process ends with its tab
        self.sessions.release(self.client.client_id)
        self._worker.shutdown(wait=False, cancel_futures=False)
        if hasattr(self, "editor"):
            self.editor.stop()

    def show_data_lost(self, why: str) -> None:
        """The database file is gone or unwritable: a page over everything says that nothing more can
        be saved and asks for the experimenter (shown once; the tab stays, nothing is confirmed)."""
        with self._data_lost_lock:
            if self._data_lost_page is None:
                self._data_lost_page = NoticePage(
                    self.client.gui, ui_labels.DATA_NOT_SAVED, wording.data_not_saved(why)
                )

    def arm_lost(self) -> None:
        """The arm's process died: this tab ends with a page saying so; a reload signs in and resumes
        (every confirmed action is in the database; only a pending demonstration is gone)."""
        if self.closed.is_set():
            return
        self.close()
        NoticePage(self.client.gui, ui_labels.ARM_STOPPED, wording.ARM_STOPPED_HOW_TO_RESUME)

    # ---- sign-in and refresh --------------------------------------------------------------

    def sign_in(self, text: str, free_play: bool = False) -> str:
        """Sign in as participant ``text``: claim a seat, open the session, start the arm at its scene
        and build the teaching page; returns the Status text (an expected error: the page says why)."""
        from app.domain.session import TeachingSession

        if self.session is not None or self.closed.is_set():  # a double click on "Sign in"; a closed tab
            return ""
        free_play = free_play and self.experimenter  # only the experimenter's tab offers free play
        try:
            with contextlib.ExitStack() as undo:  # a step that fails undoes the ones before it
                participant = self._claim(text)
                undo.callback(self.sessions.release, self.client.client_id)
                session = TeachingSession.open(
                    self.db_path,
                    participant,
                    mode="free" if free_play else None,
                    executor=self.actions.execute_on_arm,
                    create=False,  # the server made the file at start: a missing one is a fault, not a new study
                )
                undo.callback(session.close)
                if not self._start_arm(session):
                    return ""  # the tab closed while its arm started: nobody is left to tell
                undo.pop_all()
        except ServerFullError as exc:
            self.sign_in_page.refuse(str(exc))  # the answer to "Sign in"; the "full" page covers it
            self.close()  # the people signed in keep the machine
            NoticePage(self.client.gui, ui_labels.SERVER_FULL, str(exc))
            raise
        except expected_errors() as exc:
            self.sign_in_page.refuse(str(exc))
            raise
        self.sign_in_page.close()
        self._build_scene()
        build_teaching_page(self)
        self.refresh()
        log.info(
            "signed in (%s)",
            self.state.get("mode"),
            extra={"participant": session.participant, "step": self.state["step"]},
        )
        return wording.joined(ui_labels.signed_in(session.participant), wording.what_now(self.state))

    def _start_arm(self, session: Any) -> bool:
        """This tab's arm at ``session``'s scene; False (the arm closed again) if the tab closed meanwhile."""
        context = Context.from_dict(session.state()["context"])
        with self.within():  # a real arm's "Robot arm" line sits above the teaching panel
            arm = self.arms.make(context, self.client)
        with self._arm_lock:
            if not self.closed.is_set():
                self.arm, self.session, self.context = arm, session, context
                self._aimed_at = _scenario_of(context)
                return True
        arm.close()
        return False

    def _build_scene(self) -> None:
        """The task, the arm's meshes and gizmo, the traces, and the loop that pushes the arm's pose."""
        self.task = TaskScene(self.client.scene)
        self.task.show(self.context)
        self.view = ArmView(self.client, self.context.robot_base)
        self.traces = TraceView(self.client.scene)
        self.view.handle.on_update(self.arm_loop.on_handle)
        with self._arm_lock:  # a loop started after the tab's close would tick forever
            if not self.closed.is_set():
                self.live = LiveLoop(self.arm_loop.tick, name=str(self.client.client_id))
                self.live.start()

    def _claim(self, text: str) -> str:
        """The participant ID, once this tab may open it: a known one if required, and not open elsewhere."""
        from app.domain.roster import is_known
        from app.domain.store import Store
        from app.domain.validation import check_participant_id

        participant = check_participant_id(text)
        if self.require_created and not self.experimenter:
            store = Store.open(self.db_path, create=False)
            try:
                if not is_known(store, participant):
                    raise NotCreatedError(ui_labels.not_created(participant))
            finally:
                store.close()
        self.sessions.claim(participant, self.client.client_id)
        return participant

    def refresh(self) -> None:
        """Read the session state and redraw what depends on it."""
        state = self.session.state()
        questions = self.questions.state(state)  # free play only: the pending question, what is unsure
        pushes = self.pushes.state(state)  # free play only: what the last push taught
        extra = {"questions": questions, "pushes": pushes}
        state = {**state, **{k: v for k, v in extra.items() if v is not None}}
        self.state = state
        text = json.dumps(state, separators=(",", ":"), default=str)
        self.panel.session_state.value = text  # type: ignore[misc]  # viser's Props base hides the setter
        allowed = set(state.get("allowed", ()))
        self.panel.refresh(state, recording=self.arm.recording, pending=self.actions.pending is not None)
        self.scene_panel.refresh(allowed=allowed, scenario=state.get("scenario"))
        context = Context.from_dict(state["context"])
        if context.to_dict() != self.context.to_dict():
            self._show_context(context)
        if state.get("step") != self._aimed_step:  # every new step starts with start, goal and obstacle in view
            self._aimed_step = state.get("step")
            aim_camera(self.client, self.context)
        plan = state.get("plan")
        plan_id = plan.get("id") if plan else None
        if plan_id != self.shown_plan:
            self.shown_plan = plan_id
            if plan:
                self.traces.show_plan(trajectory_of(plan))
            else:
                self.traces.hide_plan()
        history = [h["weights"] for h in state.get("history") or []] or [state["weights"]]
        self.plots.show_weights(history)
        self.pages.refresh(state, allowed, plan_id)
        self.questions.refresh(questions)
        self.pushes.refresh(pushes)

    def _show_context(self, context: Context) -> None:
        self.context = context
        self.task.show(context)
        if _scenario_of(context) != self._aimed_at:  # a new task; an edit of this one keeps the view
            self._aimed_at = _scenario_of(context)
            aim_camera(self.client, context)
        self.editor.place(context)
        for which in ("demo", "executed", "guide"):  # traces of the old scene mean nothing in the new one
            self.traces.show_trace(which, np.zeros((0, 3)))
        try:
            self.arm.set_context(context)
        except expected_errors() as exc:  # a stored scene this arm cannot start in: say so, keep the page
            self.notify(f"The arm cannot be placed at this scene's start: {exc}", error=True)

    def close_likert(self) -> None:
        self.pages.close_likert()


def _scenario_of(context: Context) -> str:
    """The study scenario a context is, or was edited from."""
    return (context.name or "").removesuffix(EDITED_SUFFIX)


def _title(action: Callable) -> str:
    name = getattr(action, "__name__", "action").strip("_").replace("_", " ")
    return name[:1].upper() + name[1:] if name != "<lambda>" else "Action"
