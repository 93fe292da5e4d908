"""The main control panel: protocol step, demonstration, learning, execution, status.

Layout only: the handles are public so :mod:`app.web.tab` can wire them, and
:meth:`TeachPanel.refresh` enables exactly what the session allows at this step.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import viser

from app import ui_labels
from app.domain.exceptions import InvalidSessionInputError
from app.domain.speed_sliders import SPEED_RANGE
from app.domain.validation import check_choice
from app.web import wording
from app.web.defaults import EXECUTION_SPEEDS
from app.web.gui.assets import help_text
from planner.learning import PARTS


@dataclass
class TeachPanel:
    """Buttons and read-outs of one participant's teaching session.

    The heading names the step in plain words (:mod:`app.web.wording`); the session state the
    headless client reads travels in a hidden text element ("Session state"), which no page shows.
    ``experimenter=True`` (free play in the experimenter's tab) also shows the tracking error;
    ``speeds`` are the execution speeds offered.

    Example:
        >>> from app.domain.session import TeachingSession
        >>> panel = TeachPanel(client.gui)
        >>> session = TeachingSession.open(db_path, "P08")   # a study participant: familiarisation first
        >>> panel.refresh(session.state(), recording=False, pending=False)
        >>> panel.start.disabled, panel.stop.disabled, panel.continue_.disabled
        (False, True, False)
        >>> panel.refresh(session.state(), recording=True, pending=False)   # while a demonstration records
        >>> panel.start.disabled, panel.stop.disabled, panel.continue_.disabled
        (True, False, True)
    """

    gui: viser.GuiApi
    experimenter: bool = False
    speeds: tuple[str, ...] = EXECUTION_SPEEDS  # a real arm offers "1×" only

    def __post_init__(self) -> None:
        g = self.gui
        self.instructions = g.add_markdown("")
        self.continue_ = g.add_button(ui_labels.CONTINUE, color="green")
        self.status = g.add_text(ui_labels.STATUS, "Ready.", disabled=True, multiline=True)
        self.progress = g.add_progress_bar(100.0, animated=True, visible=False)
        with g.add_folder("Demonstration"):
            self.kind = g.add_dropdown(ui_labels.DEMO_KIND, PARTS, initial_value="path")
            self.start = g.add_button(ui_labels.START_DEMO, color="blue")
            self.stop = g.add_button(ui_labels.STOP_DEMO)
            self.discard = g.add_button(ui_labels.DISCARD_DEMO, color="gray")
            lo, hi = SPEED_RANGE
            self.speed_near = g.add_slider(ui_labels.SPEED_NEAR, min=lo, max=hi, step=0.01, initial_value=0.08)
            self.speed_far = g.add_slider(ui_labels.SPEED_FAR, min=lo, max=hi, step=0.01, initial_value=0.25)
            self.use_sliders = g.add_button(ui_labels.USE_SLIDER_SPEEDS)
        with g.add_folder("Robot"):
            self.learn = g.add_button(ui_labels.LEARN, color="green")
            self.plan = g.add_button(ui_labels.PLAN)
            self.execution_speed = g.add_button_group(ui_labels.EXECUTION_SPEED, self.speeds)
            self.execute = g.add_button(ui_labels.EXECUTE, color="orange")
            self.tracking = g.add_markdown("", visible=self.experimenter)
        with g.add_folder("Help", expand_by_default=False):
            g.add_markdown(help_text("teach"))
        # for the headless client only: viser still sends a hidden element's value to the page
        self.session_state = g.add_text(ui_labels.SESSION_STATE, "{}", disabled=True, visible=False)
        self.speed_factor = 1.0
        self.execution_speed.on_click(self._speed_chosen)

    async def _speed_chosen(self, event: viser.GuiEvent) -> None:
        try:  # only a speed this page offers: a forged "0", "-5" or "1e9" would reach the arm
            choice = check_choice(event.target.value, self.speeds, "execution speed")
        except InvalidSessionInputError as exc:
            self.set_status(ui_labels.refused("Execution speed", exc))
            return
        self.speed_factor = float(choice.rstrip("×"))
        self.execution_speed.label = ui_labels.execution_speed_label(choice)

    def set_status(self, text: str) -> None:
        """Show ``text`` as the latest outcome; the same text twice is sent twice (blank between), as it is news."""
        if self.status.value == text:
            self.status.value = ""  # type: ignore[misc]  # viser skips an unchanged value
        self.status.value = text  # type: ignore[misc]  # viser's Props base hides the setter

    def busy(self, on: bool) -> None:
        """Show the progress bar (learning/planning) and block the buttons that would interfere."""
        self.progress.visible = on
        for button in (self.learn, self.plan, self.execute):
            button.disabled = on or button.disabled

    def refresh(self, state: dict[str, Any], *, recording: bool, pending: bool) -> None:
        """Enable exactly the controls the session allows now (``state["allowed"]``)."""
        allowed = set(state.get("allowed", ()))
        self.instructions.content = wording.heading(state)
        kinds = tuple(state.get("demo_kinds") or PARTS)
        if tuple(self.kind.options) != kinds:
            self.kind.options = kinds
        if self.kind.value not in kinds:
            # e.g. the velocity step offers "velocity" only
            self.kind.value = kinds[0]  # type: ignore[misc]  # viser's Props base hides the setter
        demonstrate = "demonstrate" in allowed
        self.continue_.disabled = "advance" not in allowed or recording
        self.start.disabled = not demonstrate or recording
        self.stop.disabled = not recording
        self.discard.disabled = not (recording or pending)
        self.use_sliders.disabled = not demonstrate or recording or "velocity" not in kinds and "both" not in kinds
        self.learn.disabled = not (demonstrate and pending)
        self.plan.disabled = "plan" not in allowed or recording
        self.execute.disabled = "execute" not in allowed or recording
