"""The study's port on a lab's network: who may connect, what they may send, what every answer carries.

- :mod:`~app.web.guard.origins`: the page's ``Origin`` and the ``Host`` must be the server's own
  (or allowed with ``--allow-origin``);
- :mod:`~app.web.guard.handshake`: every HTTP request and websocket handshake is checked before
  viser answers it (403, 414, 503 beyond ``--max-connections``) and carries the security headers;
- :mod:`~app.web.guard.messages`: only the client messages the study uses reach viser's handlers;
- :mod:`~app.web.guard.viser_hooks`: where all this is attached to the pinned viser.

:func:`guarded_viser` builds a ``ViserServer`` with all of it in place (its doors still closed).

Example:
    >>> import contextlib, io
    >>> with contextlib.redirect_stdout(io.StringIO()):
    ...     guarded = guarded_viser("127.0.0.1", 0, allow_origins=(), max_connections=4)
    ...     guarded.server.stop()
    >>> guarded.handshake.installed, guarded.handshake.max_connections, guarded.messages.dropped
    (True, 4, {})
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import viser

from app.web.guard.handshake import MAX_URL_CHARS, SECURITY_HEADERS, HandshakeGuard
from app.web.guard.messages import ACCEPTED_CLIENT_MESSAGES, UNUSED_HANDLERS, MessageGate
from app.web.guard.origins import Origin, OriginError, OriginPolicy, parse_origin
from app.web.guard.viser_hooks import quiet_malformed_frames, serving_through

__all__ = [
    "ACCEPTED_CLIENT_MESSAGES",
    "MAX_URL_CHARS",
    "SECURITY_HEADERS",
    "UNUSED_HANDLERS",
    "HandshakeGuard",
    "MessageGate",
    "Origin",
    "OriginError",
    "OriginPolicy",
    "GuardedViser",
    "guarded_viser",
    "parse_origin",
]


class GuardedViser(NamedTuple):
    """A guarded ``ViserServer``, the guard of its port (its websockets' count) and its message gate."""

    server: viser.ViserServer
    handshake: HandshakeGuard
    messages: MessageGate


def guarded_viser(
    host: str,
    port: int,
    *,
    allow_origins: Sequence[str],
    max_connections: int,
    **viser_options: object,
) -> GuardedViser:
    """A ``ViserServer`` on ``host:port`` whose port is guarded and whose messages are gated.

    Its websockets are refused (503) until ``guard.open_doors()``: call it once the app's connect
    callbacks are in place, so no tab connects to a server that does not answer it yet.

    ``allow_origins`` are full origins (``https://study.lab.example``; :class:`OriginError` if not);
    ``viser_options`` go to ``ViserServer`` (``label``, ``verbose``).
    """
    policy = OriginPolicy(host, tuple(parse_origin(text) for text in allow_origins))
    guard = HandshakeGuard(policy, max_connections=max_connections)
    quiet_malformed_frames()
    with serving_through(guard):
        server = viser.ViserServer(host=host, port=port, **viser_options)  # type: ignore[arg-type]
    return GuardedViser(server, guard, MessageGate(server))
