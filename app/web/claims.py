"""One tab per participant ID: a second tab signing in with an ID that is open is refused; and at
most ``capacity`` IDs open at once (``prefteach serve --max-participants``): a sign-in beyond it is
refused with :func:`app.ui_labels.server_full`, so the people signed in keep their arm's speed.

A reload is a new connection: the old one's disconnect releases the ID, usually before the new
tab's "Sign in" arrives; a sign-in that races the old tab's teardown waits up to
:data:`RELOAD_GRACE_S` for it before refusing.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

from app import ui_labels
from app.web.exceptions import IdInUseError, ServerFullError

RELOAD_GRACE_S = 3.0


class OpenSessions:
    """Which tab (viser client id) holds which participant ID; ``alive(client_id)`` says if a tab is still there.

    ``capacity``: how many IDs may be open at once (None: no limit).

    Example:
        >>> sessions = OpenSessions(alive=lambda client_id: True)
        >>> sessions.claim("P01", 1)
        >>> sessions.claim("P01", 2)
        Traceback (most recent call last):
        ...
        app.web.exceptions.IdInUseError: P01 is already open in another tab or window. ...
        >>> sessions.release(1); sessions.claim("P01", 2); sessions.holder("P01")
        2
        >>> full = OpenSessions(alive=lambda client_id: True, capacity=1)
        >>> full.claim("P01", 1); full.claim("P02", 2)
        Traceback (most recent call last):
        ...
        app.web.exceptions.ServerFullError: The study server is full (1 signed in, ...
    """

    def __init__(
        self, alive: Callable[[int], bool], grace_s: float = RELOAD_GRACE_S, capacity: int | None = None
    ) -> None:
        self._alive = alive
        self._grace_s = grace_s
        self.capacity = capacity
        self._holders: dict[str, int] = {}
        self._cond = threading.Condition()

    def claim(self, participant: str, client_id: int) -> None:
        """Give ``participant`` to this tab, or raise :class:`IdInUseError` if another live tab holds it."""
        deadline = time.monotonic() + self._grace_s
        with self._cond:
            while True:
                holder = self._holders.get(participant)
                if holder is None or holder == client_id or not self._alive(holder):
                    self._check_room(participant, client_id)
                    self._holders[participant] = client_id
                    return
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    raise IdInUseError(ui_labels.already_open(participant))
                self._cond.wait(min(remaining, 0.1))

    def _check_room(self, participant: str, client_id: int) -> None:
        others = {c for p, c in self._holders.items() if p != participant and c != client_id and self._alive(c)}
        if self.capacity is not None and len(others) >= self.capacity:
            raise ServerFullError(ui_labels.server_full(self.capacity))

    def release(self, client_id: int) -> None:
        """The tab closed: every ID it held is free again."""
        with self._cond:
            for participant in [p for p, c in self._holders.items() if c == client_id]:
                del self._holders[participant]
            self._cond.notify_all()

    def holder(self, participant: str) -> int | None:
        """The tab that has ``participant`` open, if any."""
        with self._cond:
            return self._holders.get(participant)

    def online(self) -> list[str]:
        """The participant IDs open in a tab now, sorted."""
        with self._cond:
            return sorted(self._holders)
