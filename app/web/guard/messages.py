"""The client messages the study uses, and the gate that drops every other kind before viser sees it.

viser's browser client can send many kinds of message; viser's server acts on each it has a handler
for, whether or not the app uses that feature. Two matter on a lab's network: ``ShareUrlRequest``
makes the server ask viser's share service for a public tunnel to its port (the share button is
hidden, the handler is not), and ``GuiFormDirtyMessage`` is stored, one slot per id, and replayed
to every new tab. prefteach has no share button and no forms, so only the kinds in
:data:`ACCEPTED_CLIENT_MESSAGES` reach a handler; any other is dropped with one log line per
connection and kind. The handlers of :data:`UNUSED_HANDLERS` are also unregistered, so a gate
bypassed by a later viser still finds no share or form handler.

Example (a gated server has no share handler left):
    >>> import contextlib, io
    >>> with contextlib.redirect_stdout(io.StringIO()):   # viser prints a banner at start and stop
    ...     server = viser.ViserServer(port=0, verbose=False)
    ...     gate = MessageGate(server)
    ...     handlers = set(server._websock_server._incoming_handlers)
    ...     server.stop()
    >>> _messages.ShareUrlRequest in handlers, _messages.GuiUpdateMessage in handlers
    (False, True)
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable, Coroutine
from typing import Any

import viser
from viser import _messages
from viser.infra import ClientId, Message, WebsockClientConnection

from app.web.exceptions import ServerConfigError

# What a study tab sends: its camera, its inputs and buttons, and the gizmo drags (the arm, scene edits).
ACCEPTED_CLIENT_MESSAGES: frozenset[str] = frozenset(
    cls.__name__
    for cls in (
        _messages.ViewerCameraMessage,
        _messages.GuiUpdateMessage,
        _messages.TransformControlsUpdateMessage,
        _messages.TransformControlsDragStartMessage,
        _messages.TransformControlsDragEndMessage,
    )
)
# viser registers these on every server; prefteach uses none of them (no share button, no forms).
UNUSED_HANDLERS: tuple[type[_messages.Message], ...] = (
    _messages.ShareUrlRequest,
    _messages.ShareUrlDisconnect,
    _messages.GuiFormDirtyMessage,
    _messages.GuiFormSubmitMessage,
)
log = logging.getLogger(__name__)

Handler = Callable[[ClientId, Message], Coroutine[Any, Any, None]]


class MessageGate:
    """Drops every client message whose kind is not in :data:`ACCEPTED_CLIENT_MESSAGES`, on one viser server.

    viser hands each incoming message to the server's handlers and to its connection's; both are
    gated here. :attr:`dropped` counts the messages dropped, per kind.
    """

    def __init__(self, server: viser.ViserServer) -> None:
        websock = server._websock_server
        for cls in UNUSED_HANDLERS:
            if cls not in websock._incoming_handlers:
                raise ServerConfigError(
                    f"viser {viser.__version__} no longer registers a {cls.__name__} handler: prefteach's "
                    "message gate was written for viser 1.1.1; install the pinned viser (pip install .)"
                )
            websock.unregister_handler(cls)
        self.dropped: dict[str, int] = {}
        self._told: set[tuple[int, str]] = set()
        self._lock = threading.Lock()
        websock._handle_incoming_message = self._gated(websock._handle_incoming_message, tell=True)  # type: ignore[method-assign,assignment]
        websock.on_client_connect(self._gate_connection)
        websock.on_client_disconnect(self._forget)

    def _gate_connection(self, conn: WebsockClientConnection) -> None:
        # the connection's own handlers (its camera, its client-scoped GUI and scene) see the same messages
        conn._handle_incoming_message = self._gated(conn._handle_incoming_message, tell=False)  # type: ignore[method-assign,assignment]

    def _forget(self, conn: WebsockClientConnection) -> None:
        with self._lock:
            self._told = {told for told in self._told if told[0] != conn.client_id}

    def _gated(self, handle: Handler, *, tell: bool) -> Handler:
        async def gated(client_id: ClientId, message: Message) -> None:
            kind = type(message).__name__
            if kind in ACCEPTED_CLIENT_MESSAGES:
                await handle(client_id, message)
            elif tell:
                self._drop(client_id, kind)

        return gated

    def _drop(self, client_id: int, kind: str) -> None:
        with self._lock:
            self.dropped[kind] = self.dropped.get(kind, 0) + 1
            first = (client_id, kind) not in self._told
            self._told.add((client_id, kind))
        if first:
            log.warning(
                "prefteach: dropped a %s message from connection %d (the study does not use it; "
                "more of that kind from it are dropped without a line)",
                kind,
                client_id,
            )
