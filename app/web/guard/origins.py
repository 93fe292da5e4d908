"""Which pages may open the study's websocket, and under which ``Host`` the server answers.

A browser sends the page's origin (``scheme://host[:port]``) with every websocket it opens, so a
page of another web site (the experimenter's browser visits many) is told apart from the study's
own page by that header. The study's own page is plain HTTP on the server's own port at one of the
server's own names: the bound address, ``127.0.0.1``, ``localhost``, ``::1``, the address the
connection arrived on (a wildcard ``--host 0.0.0.0`` is reached at the machine's LAN address) and
the machine's host name. The port must be the server's own: a page on another port of this machine
is another program's page. Behind a reverse proxy the page's origin is the proxy's
(``https://study.lab.example``): the experimenter allows it with ``--allow-origin``.

The ``Host`` header is checked against the same names, so a foreign name that DNS rebinding points
at this machine is refused too.

Example:
    >>> policy = OriginPolicy("127.0.0.1", (parse_origin("https://study.lab.example"),))
    >>> policy.origin_refusal("http://localhost:8080", port=8080, local_ip="127.0.0.1") is None
    True
    >>> policy.origin_refusal("https://study.lab.example", port=8080, local_ip="127.0.0.1") is None
    True
    >>> print(policy.origin_refusal("http://localhost:3000", port=8080, local_ip="127.0.0.1"))
    the page's origin http://localhost:3000 is not this server's (add --allow-origin http://localhost:3000 ...)
    >>> print(policy.host_refusal("evil.example:8080", port=8080, local_ip="127.0.0.1"))
    the Host evil.example:8080 is not one of this server's names (add --allow-origin SCHEME://evil.example ...)
"""

from __future__ import annotations

import dataclasses
import socket
from urllib.parse import urlsplit

from app.web.exceptions import ServerConfigError

WILDCARD_HOSTS = ("0.0.0.0", "::", "")
LOOPBACK_NAMES = ("127.0.0.1", "localhost", "::1")
DEFAULT_PORTS = {"http": 80, "https": 443}


class OriginError(ServerConfigError):
    """An ``--allow-origin`` value is not a full origin such as ``https://study.lab.example``."""


@dataclasses.dataclass(frozen=True)
class Origin:
    """A web origin: scheme (``http``/``https``), lower-case host name, port (the scheme's default if not written).

    Example:
        >>> parse_origin("https://Study.Lab.example").text, parse_origin("http://[::1]:8080").port
        ('https://study.lab.example', 8080)
    """

    scheme: str
    host: str
    port: int

    @property
    def text(self) -> str:
        """The origin as a browser writes it in its ``Origin`` header."""
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"{self.scheme}://{host}" + ("" if DEFAULT_PORTS[self.scheme] == self.port else f":{self.port}")


def parse_origin(text: str) -> Origin:
    """``scheme://host[:port]`` (no path, query or user) → :class:`Origin`, else :class:`OriginError`."""
    try:
        parts = urlsplit(text.strip())
        port = parts.port
    except ValueError:
        port, parts = None, None
    if (
        parts is None
        or parts.scheme not in DEFAULT_PORTS
        or not parts.hostname
        or parts.username is not None
        or parts.path not in ("", "/")
        or parts.query
        or parts.fragment
    ):
        raise OriginError(
            f"{text!r} is not an origin: write the scheme, host and (if not the default) port only, "
            "e.g. https://study.lab.example or http://10.0.0.5:8080"
        )
    return Origin(parts.scheme, parts.hostname.lower(), DEFAULT_PORTS[parts.scheme] if port is None else port)


def _host_and_port(text: str) -> tuple[str, int | None] | None:
    """A ``Host`` header (``name[:port]``, ``[v6]:port``) → (lower-case name, port or None); None if malformed."""
    try:
        parts = urlsplit(f"//{text.strip()}")
        return (parts.hostname or "").lower(), parts.port
    except ValueError:
        return None


@dataclasses.dataclass(frozen=True)
class OriginPolicy:
    """The names the server answers to: its own (at its own port) and the origins the experimenter allowed.

    ``bound_host`` is ``--host``; ``allowed`` are the ``--allow-origin`` values.
    """

    bound_host: str
    allowed: tuple[Origin, ...] = ()
    machine_name: str = dataclasses.field(default_factory=lambda: socket.gethostname().lower())

    def own_names(self, local_ip: str) -> frozenset[str]:
        """This server's own host names for a connection that arrived on ``local_ip``."""
        names = {*LOOPBACK_NAMES, self.machine_name, local_ip.lower().removeprefix("::ffff:")}
        if self.bound_host not in WILDCARD_HOSTS:
            names.add(self.bound_host.lower())
        return frozenset(names)

    def origin_refusal(self, origin: str, *, port: int, local_ip: str) -> str | None:
        """Why a websocket or request from a page of ``origin`` is refused; None if it is the study's own."""
        try:
            seen = parse_origin(origin)
        except OriginError:
            return f"the page's origin {origin!r} is not an origin this server serves"
        if seen in self.allowed:
            return None
        if seen.scheme == "http" and seen.port == port and seen.host in self.own_names(local_ip):
            return None
        return f"the page's origin {seen.text} is not this server's (add --allow-origin {seen.text} to allow it)"

    def host_refusal(self, host: str | None, *, port: int, local_ip: str) -> str | None:
        """Why a request naming ``host`` in its ``Host`` header is refused; None if it is one of this server's names."""
        parsed = _host_and_port(host or "")
        if not host or parsed is None or not parsed[0]:
            return f"the Host header {host!r} names no host"
        name, seen_port = parsed
        if name in self.own_names(local_ip) and (seen_port or DEFAULT_PORTS["http"]) == port:
            return None
        if any(name == o.host and seen_port in (None, o.port) for o in self.allowed):
            return None
        return f"the Host {host} is not one of this server's names (add --allow-origin SCHEME://{name} to allow it)"
