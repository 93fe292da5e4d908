"""What each button of the teaching app does: one method per action, returning the Status text.

Every method runs on the participant's worker thread (:class:`app.web.tab.ParticipantTab`), so
actions never overlap. A method raises an expected error (:func:`app.exceptions.expected_errors`)
to refuse; the tab shows it in "Status".
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from app import ui_labels
from app.domain.snapshot import trajectory_of
from app.domain.speed_sliders import slider_demonstration
from app.exceptions import expected_errors
from app.web import wording
from app.web.exceptions import ActionNotPossibleError
from planner import Context, Trajectory

if TYPE_CHECKING:
    import viser

    from app.web.arms import TabArm
    from app.web.gui.plots import LearningPlots
    from app.web.gui.teach_panel import TeachPanel
    from app.web.scene import TraceView

EXECUTION_GRACE_S = 30.0  # a real-time execution may lag its plan by this much before finishing headless


def tells_what_next(action: Callable[..., str]) -> Callable[..., str]:
    """Mark an action whose Status the tab completes with what to do next (``wording.what_now``)."""
    action.tells_what_next = True  # type: ignore[attr-defined]
    return action


class TabParts(Protocol):
    """What the actions use of a participant's tab: its page, its arm and its session.

    A structural type: :class:`app.web.tab.ParticipantTab` satisfies it without naming it, so
    :class:`Actions` can be checked (and tested) against this narrower view.

    Example (``client``: a connected tab):
        >>> from app.web.tab import ParticipantTab
        >>> def where_the_arm_waits(tab: TabParts) -> str:   # reads only what TabParts declares
        ...     return f"{tab.arm.mode} at {tab.context.start.round(2).tolist()} m, signed in: {bool(tab.session)}"
        >>> tab = ParticipantTab(client, db_path=db_path, scenario="scenario-1")
        >>> _ = tab.sign_in("PARTS-01")   # a tab has its arm once signed in
        >>> where_the_arm_waits(tab)
        'hold at [0.45, 0.5, 0.1] m, signed in: True'
        >>> tab.close()
    """

    client: viser.ClientHandle
    db_path: str
    session: Any  # a TeachingSession once signed in
    context: Context
    state: dict[str, Any]
    panel: TeachPanel
    plots: LearningPlots
    arm: TabArm
    traces: TraceView
    closed: threading.Event
    executed_trace: list[np.ndarray]
    shown_plan: Any

    def notify(self, text: str, *, error: bool = False) -> None: ...

    def submit(self, action: Callable[..., str | None], *args: Any) -> None: ...

    def close_likert(self) -> None: ...


class Actions:
    """The participant's actions on one tab, and the demonstration recorded but not yet learned.

    Composed into :class:`app.web.tab.ParticipantTab`, which it reaches only through
    :class:`TabParts`. Each action returns the text for "Status" or raises an expected error.

    Example:
        >>> from app.web.tab import ParticipantTab
        >>> tab = ParticipantTab(client, db_path=db_path, scenario="scenario-1")
        >>> _ = tab.sign_in("ACTIONS-01")
        >>> tab.actions.discard_demo()
        'Demonstration discarded. Press Start demonstration to record a new one.'
        >>> tab.actions.pending is None
        True
        >>> tab.close()
    """

    def __init__(self, tab: TabParts) -> None:
        self.tab = tab
        self.pending: dict[str, Any] | None = None  # recorded (or slider-made), not yet learned
        self.pending_kind = "path"
        self.noted: list[str] = []  # what the pushes of the running execution taught, in plain words
        self._recording_since: float | None = None  # monotonic time the recording started, until its stop is queued

    def _require(self, action: str) -> None:
        allowed = self.tab.state.get("allowed", ())
        if action not in allowed:
            raise ActionNotPossibleError(
                f"not possible at this step ({self.tab.state.get('step')}); "
                f"allowed now: {', '.join(allowed) or 'nothing'}"
            )

    # ---- demonstrations -------------------------------------------------------------------

    def start_demo(self) -> str:
        self._require("demonstrate")
        kind = str(self.tab.panel.kind.value)
        self.pending, self.pending_kind = None, kind
        self.tab.arm.reset()  # every demonstration starts with the gripper at the start marker
        self.tab.arm.begin_drag("velocity" if kind == "velocity" else "kinesthetic")
        self.tab.traces.show_trace("demo", np.zeros((0, 3)))
        line = np.stack([self.tab.context.start, self.tab.context.goal]) if kind == "velocity" else np.zeros((0, 3))
        self.tab.traces.show_trace("guide", line)  # a velocity demonstration moves along this line only
        self.tab.arm.start_recording()
        self._recording_since = time.monotonic()
        where = "along the straight line" if kind == "velocity" else "from start to goal"
        return (
            f"Recording a {kind} demonstration: drag the arrows at the gripper {where}, then press Stop demonstration."
        )

    def stop_demo(self) -> str:
        self._recording_since = None
        if not self.tab.arm.recording:
            raise ActionNotPossibleError("no demonstration is being recorded; press Start demonstration first")
        try:
            doc = self.tab.arm.stop_recording()
            self.tab.traces.show_trace("demo", np.array(doc["x"]).reshape(-1, 3))
            self._validate(doc)
        except expected_errors() as exc:
            self.pending = None
            message = ui_labels.demonstration_rejected(exc)
            self.tab.notify(message, error=True)
            return message
        finally:
            self.tab.arm.hold()
            self.tab.traces.show_trace("guide", np.zeros((0, 3)))
        self.pending = doc
        self._show_profiles(doc)  # the demonstrated height and speed profile, next to the current plan
        return (
            f"Demonstration recorded ({len(doc['t'])} samples, {doc['t'][-1]:.1f} s). "
            "Press Learn from this demonstration, or Discard demonstration."
        )

    def stop_if_too_long(self, cap_s: float) -> None:
        """Queue the stop of a recording that has run ``cap_s`` seconds (the arm loop asks at 6 Hz)."""
        since = self._recording_since
        if since is not None and time.monotonic() - since >= cap_s:
            self._recording_since = None  # queued once: the loop keeps asking until the stop runs
            self.tab.submit(self._stop_at_cap, cap_s)

    def _stop_at_cap(self, cap_s: float) -> str:
        if not self.tab.arm.recording:  # stopped or discarded meanwhile
            return ""
        return wording.joined(self.stop_demo(), ui_labels.recording_capped(cap_s))  # the outcome first, as always

    def _validate(self, doc: dict[str, Any]) -> Trajectory:
        import planner

        return planner.validate_demonstration(self.tab.context, Trajectory.from_dict(doc))

    def discard_demo(self) -> str:
        self._recording_since = None
        self.tab.arm.cancel_recording()
        self.tab.arm.hold()
        self.pending = None
        for which in ("demo", "guide"):
            self.tab.traces.show_trace(which, np.zeros((0, 3)))
        return "Demonstration discarded. Press Start demonstration to record a new one."

    def use_slider_speeds(self) -> str:
        self._require("demonstrate")
        # the sliders' values as they came from the page: slider_demonstration checks each (a forged "nan" is refused)
        doc = slider_demonstration(self.tab.context, self.tab.panel.speed_near.value, self.tab.panel.speed_far.value)
        self.pending, self.pending_kind = doc, "sliders"
        self.tab.traces.show_trace("demo", np.array(doc["x"]))
        return (
            f"Slider speeds ready as a velocity demonstration ({doc['t'][-1]:.1f} s). "
            "Press Learn from this demonstration."
        )

    # ---- learning, planning, execution ----------------------------------------------------

    @tells_what_next
    def learn(self) -> str:
        if self.pending is None:
            raise ActionNotPossibleError("there is no recorded demonstration to learn from: Start, drag, Stop first")
        # The part to learn is the dropdown's at Learn time; slider speeds are velocity-only.
        doc = self.pending
        kind = "velocity" if self.pending_kind == "sliders" else str(self.tab.panel.kind.value)
        self.pending = None  # taken before learning: a double click cannot learn one demonstration twice
        self.tab.panel.busy(True)
        try:
            demo_id = self.tab.session.add_demonstration(doc, kind)
        except expected_errors() as exc:
            from app.domain.exceptions import LearningFailedError

            if not isinstance(exc, LearningFailedError):  # refused, nothing stored: keep it for another try
                self.pending = doc
            raise
        self.tab.state = self.tab.session.state()
        stored: dict[str, Any] = next(
            (d for d in self.tab.state.get("demonstrations", []) if d.get("id") == demo_id), {}
        )
        planned = "plan" in self.tab.state.get("allowed", ())
        if planned:
            self.tab.session.plan()
        self._show_profiles(doc)
        then = " The robot's new plan is shown." if planned else ""
        purpose = stored.get("purpose")
        if purpose == "practice":  # practice and ground truth are stored, not learned from
            return f"Practice demonstration saved (nothing is learned in this step).{then}"
        if purpose == "ground_truth":
            return f"Your demonstration is saved.{then}"
        return f"Learned from your {kind} demonstration.{then}"

    @tells_what_next
    def plan(self) -> str:
        self.tab.panel.busy(True)
        self.tab.session.plan()
        self._show_profiles(None)
        return "New plan shown: blue is slow, red is fast; dots are 0.25 s apart."

    def _show_profiles(self, demo: dict[str, Any] | None) -> None:
        plan = self.tab.session.state().get("plan")
        demo_traj = Trajectory.from_dict(demo) if demo else None
        self.tab.plots.show_profiles(trajectory_of(plan) if plan else None, demo_traj, self.tab.context.table_height)

    @tells_what_next
    def execute(self) -> str:
        self.tab.panel.busy(True)
        self.noted = []
        metrics = self.tab.session.execute()  # runs execute_on_arm below: the run you watch is the one measured
        rms, peak = metrics["rms_error_m"] * 1000, metrics["max_error_m"] * 1000
        self.tab.panel.tracking.content = f"Tracking error: RMS {rms:.1f} mm, max {peak:.1f} mm"  # experimenter
        contacts = sorted({c["with"] for c in metrics.get("contacts") or []})
        touched = f"; it touched the {', '.join(contacts)}" if contacts else ""
        factor = self.tab.panel.speed_factor
        return " ".join([f"The robot carried out its plan at {factor:g}× speed{touched}.", *self.noted])

    def execute_on_arm(self, context: Context, trajectory: Trajectory) -> Any:
        """The session's executor: play the plan on this tab's arm, paced by the live loop."""
        self.tab.executed_trace = []
        self.tab.traces.show_trace("executed", np.zeros((0, 3)))
        speed = getattr(getattr(self.tab, "panel", None), "speed_factor", 1.0)
        self.tab.arm.play(trajectory, speed)
        deadline = trajectory.duration / speed + EXECUTION_GRACE_S
        waited = 0.0
        while not self.tab.arm.execution_finished:
            if self.tab.closed.is_set() or waited > deadline:
                break  # the tab closed (or the loop starved): finish the run headless, still measured
            self.tab.closed.wait(0.05)
            waited += 0.05
            push = self.tab.arm.take_push()
            if push is not None:
                trajectory = self._learn_push(push, trajectory)
        result = self.tab.arm.finish_execution()
        self.tab.traces.show_trace("executed", np.asarray(result.executed.x))
        return result

    def _learn_push(self, push: Any, executing: Trajectory) -> Trajectory:
        """A push ended (the arm waits): learn, re-plan from the arm's state, go on; the trajectory now executing."""
        doc = {
            "time_s": push.time_s,
            "motion_s": push.motion_s,
            "force_n": push.force_n.tolist(),
            "dt_s": push.dt_s,
            "position": push.position.tolist(),
            "velocity": push.velocity.tolist(),
        }
        try:
            learned = self.tab.session.add_push(doc, executing)  # committed before the page says it
        except expected_errors() as exc:
            self.tab.arm.resume_plan()
            self.tab.notify(ui_labels.refused("Push", str(exc)), error=True)
            return executing
        plan = learned["plan"]
        if plan is None:
            self.tab.arm.resume_plan()
        else:
            executing = trajectory_of(plan)
            self.tab.arm.continue_with(executing)
            self.tab.traces.show_plan(executing)
            self.tab.shown_plan = plan["id"]
        self.noted.append(learned["noted"])
        self.tab.panel.set_status(learned["noted"])
        return executing

    # ---- protocol and questionnaires ------------------------------------------------------

    def advance(self) -> str:
        done = wording.progress(self.tab.state)
        self.tab.session.advance()
        self.pending = None
        return f"{done} done."  # the tab adds what the new step asks

    def set_scenario(self, name: str) -> str:
        if name == self.tab.state.get("scenario"):
            return ""
        self.tab.session.set_scenario(name)
        return f"Scene switched to {name}."

    @tells_what_next
    def rate_all(self, plan_id: Any, answers: dict[str, int]) -> str:
        self.tab.session.rate_all(plan_id, answers)  # the page is stored at once or not at all
        self.tab.close_likert()
        return "Thank you, your ratings are saved."

    @tells_what_next
    def submit_tlx(self, values: dict[str, float]) -> str:
        self.tab.session.submit_tlx(values)
        return "Thank you, your workload ratings are saved."

    # ---- scene editing --------------------------------------------------------------------

    def preview_context(self, context: Context) -> None:
        """Draw the plan for a scene being dragged (editor thread; not stored)."""
        import planner

        plan = planner.plan(context, planner.Weights.from_dict(self.tab.state["weights"]))
        self.tab.traces.show_plan(plan.trajectory)
        self.tab.shown_plan = "preview"

    def commit_context(self, context: Context) -> None:
        self.tab.submit(self._store_context, context)

    def _store_context(self, context: Context) -> str:
        self.tab.arm.check_reachable(context)  # refuse a scene the arm cannot work in, before it is stored
        state = self.tab.session.set_scenario(context)
        if "plan" in state.get("allowed", ()):
            self.tab.session.plan()  # the live preview becomes the stored plan of the new scene
        return "Scene changed; the plan follows it."
