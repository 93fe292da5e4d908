"""One open page of the app as a client drives it: read the published state, press, choose, await.

The mechanics under :class:`app.client.headless.HeadlessClient`: every press first waits (at most
:data:`ENABLE_WAIT_S`) for the control to be enabled, as a person waits for a refresh, and every
action then waits for the server's answer (:func:`app.client.answers.await_answer`): the expected
effect, or a new status while idle, which is a refusal.

Example (``server_url``: a running ``prefteach serve``):
    >>> page = Page(server_url, timeout=30.0)
    >>> page.conn = ViserConnection(server_url, timeout=30.0).open()
    >>> page.state().get("participant")   # nobody has signed in on this page yet
    >>> page.status() == ""
    True
    >>> page.conn.close()
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from app.client.answers import await_answer
from app.client.connection import ViserConnection
from app.client.elements import GuiElement
from app.client.exceptions import ActionRefusedError, ClientTimeoutError, ConnectionLostError
from app.client.lookups import first_shown
from app.client.mirror import Mirror

# actions end with their status, after the app refreshed the buttons: a button still disabled a
# moment later is disabled at this step (the wait only absorbs a slow refresh under load)
ENABLE_WAIT_S = 1.5


class Page:
    """The app's page at ``url`` over one websocket (``conn``, None until opened); ``timeout`` (s)
    bounds each wait for the server's answer.

    Example:
        >>> Page("http://127.0.0.1:8080", timeout=5.0).conn is None
        True
    """

    def __init__(self, url: str, timeout: float) -> None:
        self.url = url
        self.timeout = timeout
        self.conn: ViserConnection | None = None

    # -- reading -----------------------------------------------------------------------------
    def state(self) -> dict[str, Any]:
        """The session state the app publishes (``step``, ``allowed``, ``plan``, ``revision``, ...)."""
        return dict(self._conn().read(lambda m: m.state or {}))

    def status(self) -> str:
        """The app's latest outcome text."""
        return self._conn().read(lambda m: m.status.latest or "")

    @property
    def connection(self) -> ViserConnection:
        """The open websocket connection (for listeners that watch every frame); raises if closed."""
        return self._conn()

    # -- mechanics ---------------------------------------------------------------------------
    def _conn(self) -> ViserConnection:
        if self.conn is None or not self.conn.connected:
            raise ConnectionLostError(f"not connected to {self.url} (connect() or reconnect() first)")
        return self.conn

    def _select(self, label: str, value: str) -> None:
        conn = self._conn()
        element = conn.wait_for(lambda m: first_shown(m, label), f"the {label!r} control")
        if element.value != value and element.disabled:
            state = self.state()
            raise ActionRefusedError(
                f"choosing {value!r} in {label!r}",
                f"the control is disabled at step {state.get('step')!r} "
                f"(allowed now: {', '.join(state.get('allowed', [])) or 'nothing'})",
            )
        options = tuple(element.props.get("options", ()))
        if options and value not in options:
            raise ActionRefusedError(f"choosing {value!r} in {label!r}", f"the options now are {', '.join(options)}")
        if element.value != value:
            conn.set_value(element, value)

    def _choose(self, action: str, label: str, value: str, done: Callable[[Mirror], bool]) -> dict[str, Any]:
        if not self._conn().read(done):  # choosing what is already chosen sends nothing, as in a browser
            marks = self._marks()
            self._select(label, value)
            self._await(action, done, marks)
        return self.state()

    def _session_action(self, action: str, label: str, timeout: float | None = None) -> None:
        """Press a button whose effect is a session change: wait for a newer revision while idle."""
        revision = self.state().get("revision", -1)
        self._press_and_wait(
            action, label, lambda m: (m.state or {}).get("revision", -1) > revision and not m.busy(), timeout
        )

    def _submit_page(self, page: str, button: str) -> None:
        """Press a modal page's button; done when that page closed."""
        conn = self._conn()
        element = conn.read(lambda m: m.find(button, "Button"))
        modal = conn.read(lambda m: next(reversed(m.modals), None))
        marks = self._marks()
        self._press(page, element)
        self._await(f"submitting the {page}", lambda m: modal not in m.modals and not m.busy(), marks)

    def _press_and_wait(
        self, action: str, label: str, done: Callable[[Mirror], bool], timeout: float | None = None
    ) -> float:
        """Press the button ``label`` and wait for ``done``; returns when the press was sent (perf_counter)."""
        conn = self._conn()
        button = conn.wait_for(lambda m: first_shown(m, label, "Button"), f"the {label!r} button")
        marks = self._marks()
        self._press(action, button)
        pressed = time.perf_counter()
        self._await(action, done, marks, timeout)
        return pressed

    def _press(self, action: str, button: GuiElement) -> None:
        conn = self._conn()
        # a control may be disabled for a moment while the app refreshes after the last answer
        try:
            conn.wait_for(
                lambda m: not m.gui.get(button.uuid, button).disabled and not m.busy(),
                f"{button.label!r} to be enabled",
                ENABLE_WAIT_S,
            )
        except ClientTimeoutError:
            state = self.state()
            raise ActionRefusedError(
                action,
                f"{button.label!r} is disabled at step {state.get('step')!r} "
                f"(allowed now: {', '.join(state.get('allowed', [])) or 'nothing'}; status: {self.status()!r})",
            ) from None
        conn.set_value(button, True)

    def _marks(self) -> tuple[int, int, int]:
        return self._conn().read(Mirror.marks)

    def _await(
        self, action: str, done: Callable[[Mirror], bool], marks: tuple[int, int, int], timeout: float | None = None
    ) -> None:
        await_answer(self._conn(), action, done, marks, self.timeout if timeout is None else timeout)
