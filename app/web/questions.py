"""One tab's comparison questions in free play: the panel's buttons become session calls, the pending
question becomes two lines in the scene (A orange, B blue, dots every 0.25 s for the speeds), and
"Open that scene" switches to the scene the robot is least sure of.

Each answer is committed by :meth:`app.domain.session.TeachingSession.answer_question` before its
status is written, so the page never confirms an answer that is not stored. The question state
travels to the headless client as the ``questions`` key of the published "Session state".
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import viser

from app import ui_labels
from app.domain.exceptions import InvalidSessionInputError
from app.web.gui.compare_panel import COLORS, ComparePanel
from app.web.scene.traces import line_segments, time_markers
from planner import Trajectory

FREE_STEP_KIND = "free"  # the step kind that offers questions


class QuestionView:
    """The comparison panel and the two motions of one tab; ``submit`` queues an action on the tab's worker.

    Example:
        >>> from app.domain.session import TeachingSession
        >>> session = TeachingSession.open(db_path, "QV01", mode="free")
        >>> view = QuestionView(client, lambda: session, lambda action: None)
        >>> view.state(session.state())["answered"]
        0
    """

    def __init__(
        self, client: viser.ClientHandle, session: Callable[[], Any], submit: Callable[[Callable[[], str]], None]
    ) -> None:
        self.scene = client.scene
        self._session = session
        self.panel = ComparePanel(client.gui)
        self._drawn: int | None = None
        self._submit = submit
        self._ranking = False  # a ranking of the next scene is queued
        self.panel.ask.on_click(self._clicked(submit, self.ask))
        for answer, button in self.panel.answers.items():
            button.on_click(self._clicked(submit, functools.partial(self.answer, answer)))
        self.panel.undo.on_click(self._clicked(submit, self.undo))
        self.panel.open_next.on_click(self._clicked(submit, self.open_next))

    @staticmethod
    def _clicked(submit: Callable[[Callable[[], str]], None], action: Callable[[], str]) -> Callable:
        async def clicked(_event: viser.GuiEvent) -> None:  # async: clicks are queued in the order they came
            submit(action)

        return clicked

    # ---- actions (run on the tab's worker; each returns its status text) ------------------------

    def ask(self) -> str:
        """Ask the question that tells the robot most in this scene (the path first, then the speeds)."""
        question = self._session().ask_question()
        if question is None:
            return "I have nothing more to ask in this scene: show me again, or try another scene."
        return f"Question {question['id']}: which do you prefer, A (orange) or B (blue)?"

    def answer(self, answer: str) -> str:
        """Store the answer to the pending question; the plan follows it."""
        pending = self._session().questions_state()["pending"]
        if pending is None:
            raise InvalidSessionInputError("question_id", f"no question is waiting: press {ui_labels.ASK_QUESTION!r}")
        self._session().answer_question(pending["id"], answer)
        return f"Answer stored ({ui_labels.ANSWER_LABELS[answer]}); the plan now follows it."

    def undo(self) -> str:
        """Take the last answer back (it stays in the record, marked undone)."""
        self._session().undo_answer()
        return "Last answer undone; the plan follows your other answers."

    def open_next(self) -> str:
        """Open the scene the robot is least sure of, and plan there."""
        state = self._session().open_next_scene()
        if "plan" in state.get("allowed", ()):
            self._session().plan()  # the scene's plan from what was taught, as after a scene edit
        return f"Scene switched to {state['scenario']}: show me how you would carry it here."

    def rank(self) -> str:
        """Rank the scenes to teach next for the evidence now (queued after the action that changed it)."""
        try:
            self._session().rank_next_scene()
        finally:
            self._ranking = False
        return ""  # nothing to say: the panel shows the suggestion

    # ---- drawing --------------------------------------------------------------------------------

    def state(self, session_state: dict[str, Any]) -> dict[str, Any] | None:
        """The session's question state in free play, else None."""
        if session_state.get("step_kind") != FREE_STEP_KIND:
            return None
        result: dict[str, Any] = self._session().questions_state()
        return result

    def refresh(self, questions: dict[str, Any] | None) -> None:
        """Redraw the panel and, when the pending question changed, the two motions."""
        self.panel.refresh(questions)
        if questions and questions.get("next_scene_due") and not self._ranking:
            self._ranking = True  # after this action, not inside it: the answer is confirmed at once
            self._submit(self.rank)
        pending = questions["pending"] if questions else None
        shown = pending["id"] if pending else None
        if shown == self._drawn:
            return
        self._drawn = shown
        for key, node in ui_labels.QUESTION_NODES.items():
            if pending is None:
                self.scene.add_frame(node, show_axes=False)  # replacing by an empty frame removes it
                self.scene.add_frame(f"{node}_markers", show_axes=False)
                continue
            motion = Trajectory.from_dict(pending[key])
            self.scene.add_line_segments(node, line_segments(motion.x), COLORS[key], thickness=0.01)
            self.scene.add_point_cloud(
                f"{node}_markers", time_markers(motion), COLORS[key], point_size=0.012, point_shape="circle"
            )
