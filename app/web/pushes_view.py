"""One tab's pushes in free play: what the last push taught, and "Undo last push".

A push is a drag of the arrows while the arm executes (:mod:`app.web.arms.push_watch` feels it,
:meth:`app.web.actions.Actions.execute_on_arm` learns from it). The push state travels to the
headless client as the ``pushes`` key of the published "Session state".
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import viser

from app import ui_labels
from app.web.questions import FREE_STEP_KIND  # pushes teach where questions are asked

HINT = "While the robot moves, drag the arrows to push it: up or down, aside, on or back."


class PushView:
    """The pushes folder of one tab; ``submit`` queues an action on the tab's worker.

    Example:
        >>> from app.domain.session import TeachingSession
        >>> session = TeachingSession.open(db_path, "PV01", mode="free")
        >>> view = PushView(client, lambda: session, lambda action: None)
        >>> view.state(session.state())
        {'count': 0, 'can_undo': False, 'last': None}
    """

    def __init__(
        self, client: viser.ClientHandle, session: Callable[[], Any], submit: Callable[[Callable[[], str]], None]
    ) -> None:
        self._session = session
        gui = client.gui
        self.folder = gui.add_folder(ui_labels.PUSHES_FOLDER)
        with self.folder:
            self.said = gui.add_markdown(HINT)
            self.undo = gui.add_button(ui_labels.UNDO_PUSH, color="gray", disabled=True)

        async def clicked(_event: viser.GuiEvent) -> None:  # async: clicks are queued in the order they came
            submit(self.undo_push)

        self.undo.on_click(clicked)

    def undo_push(self) -> str:
        """Take the last push back (it stays in the record, marked undone)."""
        self._session().undo_push()
        return "Last push undone; the plan is as it was before it."

    def state(self, session_state: dict[str, Any]) -> dict[str, Any] | None:
        """The session's push state in free play, else None."""
        if session_state.get("step_kind") != FREE_STEP_KIND:
            return None
        result: dict[str, Any] = self._session().pushes_state()
        return result

    def refresh(self, pushes: dict[str, Any] | None) -> None:
        """Show the folder in free play only, with the last push's words; Undo when there is one."""
        self.folder.visible = pushes is not None
        if pushes is None:
            return
        self.said.content = pushes["last"] or HINT
        self.undo.disabled = not pushes["can_undo"]
