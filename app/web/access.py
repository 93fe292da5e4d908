"""Who a browser tab is: a participant, the experimenter (who holds the secret), or a wrong secret.

viser 1.1.1 does not tell the server the page's address: its browser client drops the page's
query when it connects. It does connect to the URL in the page's ``websocket`` parameter, path
included, so the experimenter link (:func:`app.ui_labels.experimenter_link`) puts the secret in
that path, and the server reads it from the websocket's opening request. viser keeps that request
only on a private attribute (its pinned version is checked by the access tests).

Example:
    >>> token = new_token()
    >>> role_of("/", token), role_of(f"/experimenter/{token}", token), role_of("/experimenter/guess", token)
    ('participant', 'experimenter', 'refused')
"""

from __future__ import annotations

import re
import secrets
from typing import Literal

import viser

from app import ui_labels
from app.web.exceptions import ServerConfigError

Role = Literal["participant", "experimenter", "refused"]
TOKEN_BYTES = 24  # secrets.token_urlsafe: 32 characters, 192 bits
_TOKEN = re.compile(r"^[A-Za-z0-9_-]{16,128}$")


def new_token() -> str:
    """A fresh experimenter secret (URL-safe)."""
    return secrets.token_urlsafe(TOKEN_BYTES)


def check_token(token: object) -> str:
    """An experimenter secret given by hand (``--experimenter-token``): 16–128 URL-safe characters."""
    if not isinstance(token, str) or not _TOKEN.match(token):
        raise ServerConfigError(
            "experimenter token: must be 16-128 characters of letters, digits, '-' and '_' "
            "(leave it out and prefteach serve makes one)"
        )
    return token


def opening_path(server: viser.ViserServer, client: viser.ClientHandle) -> str:
    """The path (and query) of the websocket request that opened ``client``'s connection; "/" if unknown."""
    connection = getattr(server._websock_server, "_live_connections", {}).get(client.client_id)
    request = getattr(connection, "request", None)
    return str(getattr(request, "path", "/") or "/")


def role_of(path: str, token: str) -> Role:
    """What a tab that connected at ``path`` may do; a wrong secret is told so and gets nothing."""
    route = path.partition("?")[0]
    if not route.startswith(ui_labels.EXPERIMENTER_PATH):
        return "participant"
    presented = route[len(ui_labels.EXPERIMENTER_PATH) :].strip("/")
    return "experimenter" if secrets.compare_digest(presented.encode(), token.encode()) else "refused"
