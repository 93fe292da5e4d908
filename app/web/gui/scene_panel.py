"""Scenario picker and scene editing (gizmos on start, goal and obstacle)."""

from __future__ import annotations

from dataclasses import dataclass

import viser

from app import ui_labels
from planner import scenario_names


@dataclass
class ScenePanel:
    """The "Scene" folder: the scenario dropdown and the "Edit scene" switch.

    Example:
        >>> panel = ScenePanel(client.gui)
        >>> panel.refresh(allowed={"set_scenario"}, scenario="scenario-2")
        >>> panel.scenario.value, panel.edit.disabled
        ('scenario-2', False)
        >>> panel.refresh(allowed=set(), scenario="scenario-2")   # a step that fixes the scene
        >>> panel.edit.disabled
        True
    """

    gui: viser.GuiApi

    def __post_init__(self) -> None:
        with self.gui.add_folder("Scene", expand_by_default=False):
            self.scenario = self.gui.add_dropdown(
                ui_labels.SCENARIO, scenario_names(), initial_value=scenario_names()[0]
            )
            self.edit = self.gui.add_checkbox(
                ui_labels.EDIT_SCENE, False, hint="Drag start, goal and obstacle; the plan follows live."
            )
            self.info = self.gui.add_markdown("")

    def refresh(self, *, allowed: set[str], scenario: str | None) -> None:
        """Show the session's scenario; editing and picking only where the protocol allows it."""
        can = "set_scenario" in allowed
        if scenario in self.scenario.options and self.scenario.value != scenario:
            self.scenario.value = scenario  # type: ignore[misc]  # viser's Props base hides the setter
        self.scenario.disabled = not can
        self.edit.disabled = not can
        if not can and self.edit.value:
            self.edit.value = False  # type: ignore[misc]  # viser's Props base hides the setter
        self.info.content = "" if can else "_The study protocol fixes the scene at this step._"
