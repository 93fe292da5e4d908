"""The teaching page a tab builds at sign-in: its panels, rating pages and scene editor, wired up.

Every button and dropdown becomes a queued action on the tab's worker (clicks run one at a time,
in the order they came: :meth:`app.web.tab.ParticipantTab.submit`); nothing here holds state.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import viser

from app import ui_labels
from app.web.gui.plots import LearningPlots
from app.web.gui.scene_panel import ScenePanel
from app.web.gui.teach_panel import TeachPanel
from app.web.pushes_view import PushView
from app.web.questions import QuestionView
from app.web.rating_pages import RatingPages
from app.web.scene import SceneEditor


def build_teaching_page(tab: Any) -> None:
    """Give ``tab`` (a signed-in :class:`~app.web.tab.ParticipantTab`) its panels and wire them to its actions."""
    gui = tab.client.gui
    with tab.within():
        tab.panel = TeachPanel(gui, experimenter=tab.experimenter, speeds=tab.arms.execution_speeds)
        tab.scene_panel = ScenePanel(gui)
        tab.plots = LearningPlots(gui, weights=tab.experimenter)
        tab.questions = QuestionView(tab.client, lambda: tab.session, tab.submit)
        tab.pushes = PushView(tab.client, lambda: tab.session, tab.submit)
    tab.pages = RatingPages(
        gui,
        rate=lambda plan_id, answers: tab.submit(tab.actions.rate_all, plan_id, answers),
        submit_tlx=lambda values: tab.submit(tab.actions.submit_tlx, values),
    )
    tab.editor = SceneEditor(
        tab.client.scene,
        tab.actions.preview_context,
        tab.actions.commit_context,
        refuse=lambda why: tab.panel.set_status(ui_labels.refused("Scene edit", why)),
    )
    _wire(tab)


def _wire(tab: Any) -> None:
    p, scene, actions = tab.panel, tab.scene_panel, tab.actions
    buttons: list[tuple[Any, Callable[[], str | None]]] = [
        (p.start, actions.start_demo),
        (p.stop, actions.stop_demo),
        (p.discard, actions.discard_demo),
        (p.learn, actions.learn),
        (p.plan, actions.plan),
        (p.execute, actions.execute),
        (p.continue_, actions.advance),
        (p.use_sliders, actions.use_slider_speeds),
    ]
    for handle, action in buttons:
        handle.on_click(_clicker(tab, action))
    scene.scenario.on_update(_clicker(tab, lambda: actions.set_scenario(scene.scenario.value)))
    scene.edit.on_update(_clicker(tab, lambda: tab.editor.enable(scene.edit.value, tab.context)))


def _clicker(tab: Any, action: Callable[[], str | None]) -> Callable:
    async def clicked(_event: viser.GuiEvent) -> None:  # async: clicks are queued in the order they came
        tab.submit(action)

    return clicked
