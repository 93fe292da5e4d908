"""The comparison panel of free play: "Ask me a question", the answers, "Undo last answer", and which
scene to show the robot next ("Open that scene").

Layout only: :mod:`app.web.questions` wires the buttons and calls :meth:`ComparePanel.refresh`
with the session's question state (:meth:`app.domain.session.TeachingSession.questions_state`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import viser

from app import ui_labels
from app.web.scene.traces import MARKER_INTERVAL_S

# the two motions' colours (RGB 0-255): one warm, one cool, told apart by colour-blind people too
COLORS: dict[str, tuple[int, int, int]] = {"a": (230, 120, 20), "b": (30, 110, 220)}


@dataclass
class ComparePanel:
    """What the robot is unsure of (plain words), the question's two motions and the answer buttons.

    Example:
        >>> panel = ComparePanel(client.gui)
        >>> panel.refresh(None)   # not free play: the folder is hidden
        >>> panel.folder.visible
        False
    """

    gui: viser.GuiApi
    answers: dict[str, viser.GuiButtonHandle] = field(default_factory=dict)

    def __post_init__(self) -> None:
        g = self.gui
        self.folder = g.add_folder("Questions")
        with self.folder:
            self.unsure = g.add_markdown("")
            self.ask = g.add_button(ui_labels.ASK_QUESTION, color="violet")
            self.question = g.add_markdown("")
            for answer, label in ui_labels.ANSWER_LABELS.items():
                self.answers[answer] = g.add_button(label, color=COLORS.get(answer))
            self.undo = g.add_button(ui_labels.UNDO_ANSWER, color="gray")
            self.next_line = g.add_markdown("")
            self.open_next = g.add_button(ui_labels.OPEN_NEXT_SCENE, color="teal", visible=False)

    def refresh(self, questions: dict[str, Any] | None) -> None:
        """Show ``questions`` (None outside free play hides the panel); enable what may be pressed now."""
        self.folder.visible = questions is not None
        if questions is None:
            return
        self.unsure.content = questions["uncertainty_line"]
        pending = questions["pending"]
        self.question.content = _question_text(pending)
        for button in self.answers.values():
            button.disabled = pending is None
        self.undo.disabled = not questions["can_undo"]
        suggestion = questions.get("next_scene")
        self.next_line.content = suggestion["line"] if suggestion else ""
        self.open_next.visible = suggestion is not None and not suggestion["current"]


def _question_text(pending: dict[str, Any] | None) -> str:
    if pending is None:
        return ""
    what = "path" if pending["part"] == "path" else f"speed (the dots mark every {MARKER_INTERVAL_S:g} s)"
    return f"Which **{what}** do you prefer: **A** (orange) or **B** (blue)?"
