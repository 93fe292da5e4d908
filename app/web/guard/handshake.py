"""The HTTP side of the study's port: every request and websocket handshake passes here first.

viser serves its page and its websocket on one port through ``websockets``' server; this module
gives that server a ``process_request`` that answers before viser does and a ``process_response``
that adds the security headers to every answer. A request is refused, before anything of the study
is sent, when:

- its URL is longer than :data:`MAX_URL_CHARS` (414; viser would fail on the file name, a 500);
- its ``Host`` is not one of the server's names, or its ``Origin`` is not the study's own page (403,
  :mod:`app.web.guard.origins`);
- it opens a websocket beyond ``max_connections`` open at once (503), or before the server's
  message gate is in place (503).

Example (a refusal is a plain answer, and every answer carries the headers):
    >>> from websockets.http11 import Request, Response
    >>> from websockets.datastructures import Headers
    >>> gate = HandshakeGuard(OriginPolicy("127.0.0.1"), max_connections=2)
    >>> gate.too_long(Request("/" + "a" * 3000, Headers())), gate.too_long(Request("/", Headers()))
    (True, False)
    >>> answer = Response(200, "OK", Headers())
    >>> gate.process_response(None, None, answer)
    >>> answer.headers["X-Frame-Options"], answer.headers["Referrer-Policy"]
    ('DENY', 'no-referrer')
"""

from __future__ import annotations

import asyncio
import http
import logging
from collections.abc import Callable
from typing import Any

from websockets.asyncio.server import ServerConnection
from websockets.http11 import Request, Response

from app.web.guard.origins import OriginPolicy

# The longest address prefteach makes, the experimenter link (an IPv6 host, a 128-character secret),
# is under 400 characters: 2048 leaves room for a proxy's prefix and refuses what no page asks for.
MAX_URL_CHARS = 2048
# Sent with every answer: no other site may frame the page (clickjacking), a file is what its type
# says, and a followed link does not carry the experimenter page's address (it holds the secret).
SECURITY_HEADERS = {
    "X-Frame-Options": "DENY",
    "Content-Security-Policy": "frame-ancestors 'none'",
    "X-Content-Type-Options": "nosniff",
    "Referrer-Policy": "no-referrer",
}

ViserRequestHandler = Callable[[ServerConnection, Request], Response | None]
log = logging.getLogger(__name__)


class HandshakeGuard:
    """Checks each request on the study's port and counts its open websockets (the one count of them).

    ``max_connections`` bounds the websockets open at once (``prefteach serve --max-connections``);
    :attr:`open_connections` is how many are open now. Until :meth:`open_doors` is called every
    websocket is refused, so none can talk to the server before its message gate is in place.
    """

    def __init__(self, policy: OriginPolicy, *, max_connections: int) -> None:
        self.policy = policy
        self.max_connections = max_connections
        self.open_connections = 0
        self.refused: dict[int, int] = {}  # HTTP status → how many requests got it
        self._ready = False
        self.installed = False  # set once viser's websocket server was started through this guard
        self._told: set[str] = set()
        self._closing: set[asyncio.Task[None]] = set()

    def open_doors(self) -> None:
        """Let websockets in: the server's message gate is installed."""
        self._ready = True

    @staticmethod
    def too_long(request: Request) -> bool:
        return len(request.path) > MAX_URL_CHARS

    def wrap(self, viser_handler: ViserRequestHandler | None) -> ViserRequestHandler:
        """A ``process_request`` that checks the request, then lets viser serve it (its page, or the websocket)."""

        def process_request(connection: ServerConnection, request: Request) -> Response | None:
            refusal = self._refusal(connection, request)
            if refusal is not None:
                status, why = refusal
                self.refused[status] = self.refused.get(status, 0) + 1
                if why not in self._told:  # one line per reason: a refused page retries in a loop
                    self._told.add(why)
                    log.warning("prefteach: refused a request (%d): %s", status, why)
                return connection.respond(status, f"{why}\n")
            if request.headers.get("Upgrade", "").lower() == "websocket":
                self._count(connection)
                return None
            if viser_handler is None:
                return None
            try:
                return viser_handler(connection, request)
            except OSError:  # a path no file system can hold (a name over 255 bytes) is no file of ours
                return connection.respond(http.HTTPStatus.NOT_FOUND, "NOT FOUND\n")

        return process_request

    def process_response(self, connection: Any, request: Any, response: Response) -> None:
        """Add :data:`SECURITY_HEADERS` to an answer (viser's page and files, a refusal, a handshake)."""
        for name, value in SECURITY_HEADERS.items():
            response.headers[name] = value

    def _refusal(self, connection: ServerConnection, request: Request) -> tuple[int, str] | None:
        if self.too_long(request):
            return http.HTTPStatus.REQUEST_URI_TOO_LONG, f"URL longer than {MAX_URL_CHARS} characters"
        local_ip, port = connection.local_address[:2]
        why = self.policy.host_refusal(request.headers.get("Host"), port=port, local_ip=local_ip)
        origin = request.headers.get("Origin")
        if why is None and origin is not None:
            why = self.policy.origin_refusal(origin, port=port, local_ip=local_ip)
        if why is not None:
            return http.HTTPStatus.FORBIDDEN, f"refused: {why}"
        if request.headers.get("Upgrade", "").lower() != "websocket":
            return None
        if not self._ready:
            return http.HTTPStatus.SERVICE_UNAVAILABLE, "the study server is starting; reload in a moment"
        if self.open_connections >= self.max_connections:
            return (
                http.HTTPStatus.SERVICE_UNAVAILABLE,
                f"the study server has {self.max_connections} connections open, its most "
                "(prefteach serve --max-connections); close a tab or try again later",
            )
        return None

    def _count(self, connection: ServerConnection) -> None:
        """Count an accepted websocket until its connection is closed (on the server's event loop)."""
        self.open_connections += 1
        if self.open_connections == self.max_connections:
            log.warning("prefteach: %d connections open, the most --max-connections allows", self.max_connections)

        async def forget() -> None:
            try:
                await connection.wait_closed()
            finally:
                self.open_connections -= 1

        task = asyncio.get_running_loop().create_task(forget())
        self._closing.add(task)
        task.add_done_callback(self._closing.discard)
