"""The experimenter panel: protocol step, participant, progress, export of the study data."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import viser

from app import ui_labels
from app.web.gui.assets import help_text


@dataclass
class ExperimenterPanel:
    """A collapsed "Experimenter" folder: who, which step, what was recorded, and an export button.

    Example:
        >>> from app.domain.session import TeachingSession
        >>> panel = ExperimenterPanel(client.gui)
        >>> panel.refresh(TeachingSession.open(db_path, "P07", mode="free").state())
        >>> print(panel.summary.content.splitlines()[0])
        - participant: `P07`
    """

    gui: viser.GuiApi

    def __post_init__(self) -> None:
        with self.gui.add_folder("Experimenter", expand_by_default=False):
            self.summary = self.gui.add_markdown("")
            self.gui.add_markdown(help_text("experimenter"))
            self.export = self.gui.add_button(
                ui_labels.EXPORT,
                hint="Download this participant's tidy CSV tables as a zip file (all participants: prefteach export)",
            )

    def refresh(self, state: dict[str, Any]) -> None:
        demos = state.get("demonstrations") or []
        lines = [
            f"- participant: `{state.get('participant', '?')}`",
            f"- mode: {state.get('mode', '?')}",
            f"- protocol step: `{state.get('step', '?')}`",
            f"- scenario: {state.get('scenario', '?')}",
            f"- demonstrations: {len(demos)}",
            f"- weight updates: {len(state.get('history') or [])}",
            f"- revision: {state.get('revision', '?')}",
        ]
        self.summary.content = "\n".join(lines)
