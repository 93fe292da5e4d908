"""``HeadlessClient``: one simulated participant using the browser app over its websocket.

Every action is what a person does in the page — type the ID, pick from a dropdown, press a
button, drag the gizmo, answer a questionnaire page — and then waits for the server's answer:
the "Session state" text (its ``revision`` grows when the session changed), the "Status" text
(the app's outcome), the enabled buttons, the open modal. An action that the server does not
confirm in ``timeout`` seconds raises :class:`ClientTimeoutError`; one it answers with a new
status while idle and without the expected effect raises :class:`ActionRefusedError`.

Example (``server_url``: a running ``prefteach serve``):
    >>> with HeadlessClient(server_url, "H01") as client:
    ...     plan = client.plan()   # familiarisation: try anything
    ...     client.state()["step"], client.state()["plan"]["id"] == plan["id"]
    ('familiarisation', True)
"""

from __future__ import annotations

import functools
import time
from typing import Any

import numpy as np

from app import ui_labels
from app.client.connection import ViserConnection
from app.client.exceptions import (
    ActionRefusedError,
    ClientTimeoutError,
    ConnectionLostError,
    ScriptError,
    ServerFullError,
)
from app.client.gizmo import BROWSER_DRAG_RATE_HZ, drag_gizmo, settle
from app.client.lookups import answered, button_enabled, first_shown, likert_items, likert_matcher, prefix_matcher
from app.client.mirror import Mirror
from app.client.page import Page
from app.client.push import pushing
from planner.model import Trajectory


class HeadlessClient(Page):
    """A participant session driven over viser's protocol (see the module docstring).

    ``speed`` scales demonstration time (5 plays a 10 s demonstration in 2 s);
    ``timeout`` (s) bounds each wait for the server; ``free_play`` signs in without the protocol
    (only the experimenter link offers it).

    Example (``server_url``: a running ``prefteach serve``):
        >>> with HeadlessClient(server_url, "HC01") as client:   # a study participant: familiarisation first
        ...     client.state()["step"], client.set_scenario("scenario-2")["scenario"], client.status()
        ('familiarisation', 'scenario-2', 'Scene switched to scenario-2.')
    """

    def __init__(
        self,
        url: str,
        participant: str,
        *,
        timeout: float = 60.0,
        speed: float = 1.0,
        drag_rate_hz: float = BROWSER_DRAG_RATE_HZ,
        free_play: bool = False,
    ) -> None:
        if not isinstance(participant, str) or not participant.strip():
            raise ScriptError("participant", "must be a non-empty ID")
        for name, value in (("speed", speed), ("drag_rate_hz", drag_rate_hz), ("timeout", timeout)):
            if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
                raise ScriptError(name, f"must be a positive number, got {value!r}")
        if free_play and ui_labels.EXPERIMENTER_PATH not in url:
            raise ScriptError("free_play", "only the experimenter link opens free play (prefteach serve prints it)")
        super().__init__(url, timeout)
        self.participant = participant.strip()
        self.speed = speed
        self.drag_rate_hz = drag_rate_hz
        self.free_play = free_play

    # -- connection and sign-in --------------------------------------------------------------
    def __enter__(self) -> HeadlessClient:
        self.connect()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def connect(self) -> dict[str, Any]:
        """Open the page and sign in; returns the session state (resumed if the ID is known)."""
        self.conn = ViserConnection(self.url, timeout=self.timeout).open()
        return self.sign_in()

    def reconnect(self, within: float = 60.0) -> dict[str, Any]:
        """Reload the page (retrying until the server is back, at most ``within`` s) and sign in again."""
        self.close()
        deadline = time.monotonic() + within
        while True:
            try:
                return self.connect()
            except (ConnectionLostError, ClientTimeoutError):  # not up yet, or still starting
                self.close()
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.5)

    def close(self) -> None:
        if self.conn is not None:
            self.conn.close()
            self.conn = None

    def sign_in(self) -> dict[str, Any]:
        """Type the participant ID, press "Sign in", wait until the state names this participant."""
        conn = self._conn()
        field = conn.wait_for(lambda m: first_shown(m, ui_labels.PARTICIPANT_ID), "the sign-in page")
        conn.set_value(field, self.participant)
        if self.free_play:
            # the checkbox may come in a later frame than the ID field: wait for it, do not just look
            checkbox = conn.wait_for(
                lambda m: first_shown(m, ui_labels.FREE_PLAY, "Checkbox"), "the free-play checkbox"
            )
            conn.set_value(checkbox, True)
        # the sign-in's own Status must have arrived, or it would read as the answer to the next action
        signed_in, me = ui_labels.signed_in(self.participant), self.participant
        try:
            self._press_and_wait(
                "sign-in",
                ui_labels.SIGN_IN,
                lambda m: (m.state or {}).get("participant") == me and (m.status.latest or "").startswith(signed_in),
            )
        except ActionRefusedError as exc:
            if exc.status.startswith(ui_labels.SERVER_FULL):
                raise ServerFullError(exc.action, exc.status) from None
            raise
        conn.wait_for(
            lambda m: not m.busy() and m.effective_node(ui_labels.HANDLE_NODE) is not None, "the teaching scene"
        )
        return self.state()

    # -- reading -----------------------------------------------------------------------------
    def arm_stopped(self) -> bool:
        """Whether the page says this participant's arm process stopped (:meth:`reconnect` resumes)."""
        return self._conn().read(lambda m: ui_labels.ARM_STOPPED in m.modals.values())

    # -- protocol ----------------------------------------------------------------------------
    def set_scenario(self, name: str) -> dict[str, Any]:
        """Pick a scenario from the "Scenario" dropdown; waits until the state shows it."""
        return self._choose("scenario", ui_labels.SCENARIO, name, lambda m: (m.state or {}).get("scenario") == name)

    def continue_(self) -> dict[str, Any]:
        """Press "Continue" (the step's instructions are followed); waits for the next step."""
        step = self.state().get("step")
        self._press_and_wait("continue", ui_labels.CONTINUE, lambda m: (m.state or {}).get("step") != step)
        return self.state()

    # -- demonstrations ----------------------------------------------------------------------
    def demonstrate(self, trajectory: Trajectory | dict[str, Any], kind: str = "path") -> dict[str, Any]:
        """Record one demonstration: pick ``kind``, "Start demonstration", drag, "Stop demonstration".

        "Start demonstration" puts the arm at the scenario's start; the gizmo then follows the
        samples at their timestamps divided by ``speed``. Returns what was sent, ``held_s`` (wall
        seconds from pressing Start to pressing Stop: what the recording should last) and the status;
        the demonstration is then pending until :meth:`learn`.
        """
        traj = trajectory if isinstance(trajectory, Trajectory) else Trajectory.from_dict(trajectory)
        conn = self._conn()
        self._select(ui_labels.DEMO_KIND, kind)
        # held: pressing Start to pressing Stop (each press takes as long to reach the arm)
        held_from = self._press_and_wait(
            "start demonstration", ui_labels.START_DEMO, lambda m: button_enabled(m, ui_labels.STOP_DEMO)
        )
        handle = conn.wait_for(lambda m: m.effective_node(ui_labels.HANDLE_NODE), f"the gizmo {ui_labels.HANDLE_NODE}")
        sent = drag_gizmo(conn, traj.x, (traj.t - traj.t[0]) / self.speed, handle.owner, self.drag_rate_hz)
        settle(conn, traj.x[-1])
        held_to = self._press_and_wait(
            "stop demonstration", ui_labels.STOP_DEMO, lambda m: button_enabled(m, ui_labels.LEARN)
        )
        held_s = held_to - held_from
        return {
            "kind": kind,
            "samples_sent": sent,
            "duration_s": traj.duration / self.speed,
            "held_s": held_s,
            "status": self.status(),
        }

    def set_speeds(self, near: float, far: float) -> dict[str, Any]:
        """A velocity demonstration from the two speed sliders (m/s) and "Use slider speeds"."""
        conn = self._conn()
        for label, value in ((ui_labels.SPEED_NEAR, near), (ui_labels.SPEED_FAR, far)):
            conn.set_value(conn.read(functools.partial(Mirror.find, label=label, kind="Slider")), float(value))
        self._press_and_wait(
            "use slider speeds", ui_labels.USE_SLIDER_SPEEDS, lambda m: button_enabled(m, ui_labels.LEARN)
        )
        return {"near": near, "far": far, "status": self.status()}

    def discard(self) -> str:
        """Drop the pending demonstration."""
        self._press_and_wait(
            "discard demonstration", ui_labels.DISCARD_DEMO, lambda m: not button_enabled(m, ui_labels.LEARN)
        )
        return self.status()

    def learn(self, part: str = "both") -> dict[str, Any]:
        """Learn from the pending demonstration (``part``: path | velocity | both); returns the state."""
        self._select(ui_labels.DEMO_KIND, part)
        self._session_action("learn", ui_labels.LEARN)
        return self.state()

    # -- robot -------------------------------------------------------------------------------
    def plan(self) -> dict[str, Any]:
        """Press "Plan"; returns the plan the state now shows (a dict with its ``id``)."""
        self._session_action("plan", ui_labels.PLAN)
        return dict(self.state().get("plan") or {})

    def execute(self, speed: float | None = None, timeout: float | None = None) -> dict[str, Any]:
        """Press "Execute" (at ``speed`` × real time if given: one of the app's choices, e.g. 4)
        and wait until the arm finished; returns the state."""
        if speed is not None:
            self.set_execution_speed(speed)
        self._session_action("execute", ui_labels.EXECUTE, timeout)
        return self.state()

    def execute_with_push(self, at_s: float, duration_s: float, force_n: Any, speed: float | None = None) -> dict:
        """Press "Execute" and, from ``at_s`` s after the press for ``duration_s`` s, push the hand with
        ``force_n`` (N, world) through the arrows (:mod:`app.client.push`); the state once the arm finished."""
        if speed is not None:
            self.set_execution_speed(speed)
        with pushing(self._conn(), at_s, duration_s, np.asarray(force_n, dtype=float), self.drag_rate_hz):
            self._session_action("execute", ui_labels.EXECUTE)
        return self.state()

    def undo_push(self) -> dict[str, Any]:
        """Press "Undo last push" (free play); returns the state once the weights before it are back."""
        self._session_action("undo push", ui_labels.UNDO_PUSH)
        return self.state()

    def set_execution_speed(self, speed: float) -> None:
        """Choose "Execution speed" (one of :data:`app.ui_labels.EXECUTION_SPEEDS`); waits until the label shows it."""
        conn = self._conn()
        is_speed = prefix_matcher(ui_labels.EXECUTION_SPEED)
        group = conn.wait_for(
            lambda m: first_shown(m, is_speed, "ButtonGroup"), f"the {ui_labels.EXECUTION_SPEED!r} choice"
        )
        option = next((o for o in group.props.get("options", ()) if ui_labels.execution_speed_factor(o) == speed), None)
        if option is None:
            raise ActionRefusedError(
                f"execution speed {speed:g}", f"the app offers {', '.join(group.props.get('options', ()))}"
            )
        if group.label != ui_labels.execution_speed_label(option):
            conn.set_value(group, option)
            conn.wait_for(
                lambda m: m.gui[group.uuid].label == ui_labels.execution_speed_label(option),
                f"the execution speed {option}",
            )

    # -- a real arm (prefteach serve --robot franka:HOST) -------------------------------------
    def stop_robot(self) -> float:
        """Press "Stop robot" at once, even while Execute runs (the app halts the arm in a hold).

        Returns the ``time.monotonic()`` at which the press was sent; the stop's message follows
        in "Status" (mid-execution: as Execute's answer) or as a notification.
        """
        conn = self._conn()
        button = conn.wait_for(lambda m: first_shown(m, ui_labels.STOP_ROBOT, "Button"), "the Stop robot button")
        sent = time.monotonic()
        conn.set_value(button, True)  # not after the busy wait of other buttons: a stop cannot wait
        return sent

    def arm_notice(self) -> str:
        """The "Robot arm" line: whether this tab holds the real arm or waits for it ("" when simulated)."""
        element = self._conn().read(lambda m: first_shown(m, ui_labels.ROBOT_ARM))
        return "" if element is None else str(element.value or "")

    # -- questionnaires ----------------------------------------------------------------------
    def rate(self, statement: str, value: int) -> dict[str, Any]:
        """Answer one Likert item on the open page; presses "Next" once every item is answered."""
        lo, hi = ui_labels.LIKERT_MIN, ui_labels.LIKERT_MAX
        if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
            raise ScriptError("rate.value", f"must be an integer {lo}..{hi}, got {value!r}")
        conn = self._conn()
        conn.wait_for(likert_items, f"a Likert page (to rate {statement!r})")
        group = conn.read(lambda m: first_shown(m, likert_matcher(statement), "ButtonGroup"))
        if group is None:
            asked = [ui_labels.likert_statement(g.label or "") for g in conn.read(likert_items)]
            raise ActionRefusedError(f"rating {statement!r}", f"the open page asks about {asked}")
        conn.set_value(group, str(value))
        chosen = ui_labels.likert_label(statement, str(value))
        conn.wait_for(
            lambda m: m.gui.get(group.uuid) is None or m.gui[group.uuid].label == chosen, f"the answer to {statement!r}"
        )
        page_done = conn.read(lambda m: all(answered(g) for g in likert_items(m)))
        if page_done:
            self._submit_page("Likert page", ui_labels.LIKERT_NEXT)
        return {"statement": statement, "value": value, "page_submitted": page_done}

    def rate_all(self, answers: dict[str, int]) -> dict[str, Any]:
        """Answer every item of the open Likert page (``statement -> LIKERT_MIN..LIKERT_MAX``)."""
        return {"answers": [self.rate(s, v) for s, v in answers.items()]}

    def pending_statements(self) -> list[str]:
        """Statements on the open Likert page that are not answered yet."""
        items = self._conn().read(likert_items)
        return [g.label for g in items if g.label and not answered(g)]

    def submit_tlx(self, values: dict[str, int]) -> dict[str, Any]:
        """Set the six NASA-TLX sliders (0–100, step 5) and press "Submit"."""
        missing = [k for k in ui_labels.TLX_SCALES if k not in values]
        if missing or set(values) - set(ui_labels.TLX_SCALES):
            raise ScriptError("tlx", f"needs exactly {', '.join(ui_labels.TLX_SCALES)} (missing {missing or 'none'})")
        conn = self._conn()
        for key, label in ui_labels.TLX_SCALES.items():
            value = values[key]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 <= value <= 100:
                raise ScriptError(f"tlx.{key}", f"must be a number 0..100, got {value!r}")
            find_slider = functools.partial(first_shown, label=label, kind="Slider")
            slider = conn.wait_for(find_slider, f"the TLX slider {label!r}")
            conn.set_value(slider, float(value))
        self._submit_page("NASA-TLX page", ui_labels.TLX_SUBMIT)
        return self.state()

    # -- comparison questions (free play) ----------------------------------------------------
    def ask(self) -> dict[str, Any]:
        """Press "Ask me a question"; the pending question (``id``, ``part``, ``a``, ``b``, ...).

        Raises :class:`ActionRefusedError` when the robot has nothing more to ask in this scene.
        """
        self._session_action("ask", ui_labels.ASK_QUESTION)
        pending = (self.state().get("questions") or {}).get("pending")
        if pending is None:
            raise ActionRefusedError("ask", self.status())
        return dict(pending)

    def compare(self, answer: str) -> dict[str, Any]:
        """Answer the pending question (asking one first if none waits): ``"a"``, ``"b"`` or ``"same"``;
        returns the state once the answer is stored and the plan follows it."""
        if answer not in ui_labels.ANSWER_LABELS:
            raise ScriptError("answer", f"must be one of {', '.join(ui_labels.ANSWER_LABELS)}, got {answer!r}")
        if (self.state().get("questions") or {}).get("pending") is None:
            self.ask()
        self._session_action(f"answer {answer}", ui_labels.ANSWER_LABELS[answer])
        return self.state()

    def open_next_scene(self) -> dict[str, Any]:
        """Press "Open that scene" (free play): the state once the scene the robot is least sure of is shown."""
        self._session_action("open next scene", ui_labels.OPEN_NEXT_SCENE)
        return self.state()

    def undo_answer(self) -> dict[str, Any]:
        """Press "Undo last answer"; returns the state once the belief was rebuilt without it."""
        self._session_action("undo answer", ui_labels.UNDO_ANSWER)
        return self.state()
