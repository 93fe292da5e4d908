"""The real arm's lines on a page: who holds the arm (``ui_labels.ROBOT_ARM``) and the Stop robot button.

Only a server with a real arm (``prefteach serve --robot franka:HOST``) shows them, at the top of
every tab (a waiting tab reads there that another tab holds the arm). The button's handler runs on
viser's event loop, not on the tab's action worker, so it halts the arm while an Execute is running.

Example:
    >>> stops = []
    >>> panel = ArmPanel(client.gui, on_stop=lambda: stops.append("stop"))
    >>> panel.show("This tab holds the robot arm."), panel.show("This tab holds the robot arm.")
    (True, False)
    >>> panel.notice.value
    'This tab holds the robot arm.'
"""

from __future__ import annotations

from collections.abc import Callable

import viser

from app import ui_labels


class ArmPanel:
    """The "Robot arm" read-only text and the red "Stop robot" button; ``on_stop()`` is called on a press."""

    def __init__(self, gui: viser.GuiApi, on_stop: Callable[[], None]) -> None:
        self.notice = gui.add_text(ui_labels.ROBOT_ARM, "", disabled=True, multiline=True)
        self.stop = gui.add_button(ui_labels.STOP_ROBOT, color="red")
        self._on_stop = on_stop

        async def pressed(_event: viser.GuiEvent) -> None:
            self._on_stop()

        self.stop.on_click(pressed)

    def show(self, text: str) -> bool:
        """Put ``text`` on the "Robot arm" line; False when it already says that (nothing is sent)."""
        if self.notice.value == text:
            return False
        self.notice.value = text  # type: ignore[misc]  # viser's Props base hides the setter
        return True
