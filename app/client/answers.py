"""How the client tells the server's answer to an action: done, refused, or not yet.

The app ends every action by writing its outcome into "Status" (after publishing the session
state), so an action is *done* once its effect is visible in the mirror AND a status newer than
the action arrived. It is *refused* when a new status or page note reads as a refusal, or when
one settles for :data:`REFUSAL_SETTLE_S` without the effect while the app is idle. Anything
else past the time limit is a :class:`ClientTimeoutError`.

Example (``server_url``: a running ``prefteach serve``):
    >>> from app.client.headless import HeadlessClient
    >>> with HeadlessClient(server_url, "A01") as client:
    ...     conn = client.connection
    ...     marks = conn.read(Mirror.marks)
    ...     conn.set_value(conn.read(lambda m: m.find(ui_labels.PLAN, "Button")), True)
    ...     await_answer(conn, "plan", lambda m: bool(m.state.get("plan")), marks, 60.0)   # returns once done
    ...     conn.read(lambda m: m.status.latest).startswith("New plan shown")
    True
"""

from __future__ import annotations

import time
from collections.abc import Callable

from app import ui_labels
from app.client.connection import ViserConnection
from app.client.exceptions import ActionRefusedError, ClientTimeoutError
from app.client.mirror import Mirror

# A refusal is a new, final status that stays put this long while the expected effect is absent.
REFUSAL_SETTLE_S = 0.6


def await_answer(
    conn: ViserConnection, action: str, done: Callable[[Mirror], bool], marks: tuple[int, int, int], limit: float
) -> None:
    """Block until the action that started at ``marks`` (see :meth:`Mirror.marks`) is answered."""
    deadline = time.monotonic() + limit

    def outcome(m: Mirror) -> str | None:
        news = m.news_since(marks)
        if news and ui_labels.is_refusal(news[-1]) and not m.busy():
            return "refused"
        if done(m) and m.status.seq > marks[0]:
            return "done"
        return "news" if news and not m.busy() else None

    while True:
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            raise ClientTimeoutError(action, limit, conn.read(lambda m: m.status.latest))
        result = conn.wait_for(outcome, action, remaining)
        news = conn.read(lambda m: m.news_since(marks))
        if result == "done":
            return
        if result == "refused":
            raise ActionRefusedError(action, ui_labels.refusal_reason(news[-1]))
        seen = conn.read(Mirror.marks)
        time.sleep(REFUSAL_SETTLE_S)  # a refusal stays; a success follows with its effect at once
        if conn.read(outcome) == "done":
            return
        if conn.read(Mirror.marks) == seen and conn.read(lambda m: not m.busy()) and not conn.read(done):
            raise ActionRefusedError(action, ui_labels.refusal_reason(news[-1]))
