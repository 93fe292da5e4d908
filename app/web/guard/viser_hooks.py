"""Where the guard meets the pinned viser (1.1.1): its websocket server's start, and its log of a bad frame.

viser builds its ``websockets`` server inside ``ViserServer.__init__`` on a thread of its own and
keeps no handle to it, so the guard's ``process_request`` / ``process_response`` are handed to that
one ``websockets.asyncio.server.serve`` call: :func:`serving_through` replaces ``serve`` for the
time a ``ViserServer`` is being built, for viser's handler only, and fails loudly if viser did not
call it (a viser that starts its server another way would otherwise run unguarded).

A frame that viser cannot decode (an unknown message kind, not msgpack, a text frame) ends its
connection; ``websockets`` then logs a 20-line traceback. :func:`quiet_malformed_frames` turns that
record into one line naming the peer and the error.

Example:
    >>> import contextlib, io, viser
    >>> from app.web.guard.origins import OriginPolicy
    >>> guard = HandshakeGuard(OriginPolicy("127.0.0.1"), max_connections=4)
    >>> with contextlib.redirect_stdout(io.StringIO()), serving_through(guard):
    ...     server = viser.ViserServer(port=0, verbose=False)
    >>> guard.installed
    True
    >>> with contextlib.redirect_stdout(io.StringIO()):
    ...     server.stop()
"""

from __future__ import annotations

import contextlib
import logging
import threading
from collections.abc import Iterator
from typing import Any

import websockets.asyncio.server

from app.web.exceptions import ServerConfigError
from app.web.guard.handshake import HandshakeGuard

VISER_HANDLER = "WebsockServer._background_worker.<locals>.ws_handler"  # viser.infra._infra's connection handler
VISER_CONSUMER = "_message_consumer"  # the viser function that decodes a client's frames
_starting = threading.Lock()  # one ViserServer built at a time while ``serve`` is replaced


@contextlib.contextmanager
def serving_through(guard: HandshakeGuard) -> Iterator[None]:
    """Build a ``ViserServer`` inside this block: its port then answers through ``guard``."""
    original = websockets.asyncio.server.serve

    def serve(handler: Any, *args: Any, **kwargs: Any) -> Any:
        if getattr(handler, "__qualname__", "") == VISER_HANDLER:
            kwargs["process_request"] = guard.wrap(kwargs.get("process_request"))
            kwargs["process_response"] = guard.process_response
            guard.installed = True
        return original(handler, *args, **kwargs)

    guard.installed = False
    with _starting:
        websockets.asyncio.server.serve = serve  # type: ignore[misc,assignment]
        try:
            yield
        finally:
            websockets.asyncio.server.serve = original  # type: ignore[misc]
    if not guard.installed:
        raise ServerConfigError(
            "viser did not start its websocket server through websockets.asyncio.server.serve, so its port "
            "would be unguarded: prefteach's guard was written for viser 1.1.1; install the pinned viser"
        )


class _MalformedFrameLine(logging.Filter):
    """Rewrites "connection handler failed" from a frame viser could not decode as one line, no traceback."""

    def filter(self, record: logging.LogRecord) -> bool:
        exc = record.exc_info[1] if record.exc_info else None
        if record.msg != "connection handler failed" or exc is None or not _raised_in_decoder(exc):
            return True
        peer = getattr(getattr(record, "websocket", None), "remote_address", None)
        record.msg = "prefteach: closed the connection from %s: it sent a frame that is no viser message (%s: %s)"
        record.args = (peer[0] if peer else "an unknown peer", type(exc).__name__, exc)
        record.exc_info = record.exc_text = None
        return True


def _raised_in_decoder(exc: BaseException) -> bool:
    tb = exc.__traceback__
    while tb is not None:
        if tb.tb_frame.f_code.co_name == VISER_CONSUMER:
            return True
        tb = tb.tb_next
    return False


_FILTER = _MalformedFrameLine()


def quiet_malformed_frames() -> None:
    """Log a malformed frame as one line (idempotent: the filter is added to websockets' server log once)."""
    logger = logging.getLogger("websockets.server")
    if _FILTER not in logger.filters:
        logger.addFilter(_FILTER)
