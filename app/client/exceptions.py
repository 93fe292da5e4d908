"""Errors of the headless client: the wire, the connection, the server's refusals, scripts.

Each derives from :class:`app.exceptions.AppError` and says what was wrong and how to fix it.
"""

from __future__ import annotations

from typing import Any

from app.exceptions import AppError


class ClientError(AppError):
    """The headless client could not do what a participant asked (base of the client's errors)."""


class ChromiumNotFoundError(ClientError):
    """No Chromium on ``PATH`` for the browser tests or the screenshots; says how to install one."""

    def __init__(self, names: tuple[str, ...]) -> None:
        super().__init__(
            f"no Chromium on PATH (looked for {', '.join(names)}): install Debian's with "
            "'sudo apt-get install chromium' (or 'bash scripts/setup --browser'), or put yours on PATH"
        )


class WireFormatError(ClientError):
    """A server frame or URL does not follow viser's wire format (wrong version, truncated frame)."""


class ConnectionLostError(ClientError):
    """The websocket to the server could not be opened or closed under us; is the server running?"""


class ClientTimeoutError(ClientError):
    """The server did not answer in time; ``waiting_for`` says what the client was waiting for."""

    def __init__(self, waiting_for: str, seconds: float, last_status: str | None = None) -> None:
        self.waiting_for = waiting_for
        self.seconds = seconds
        self.last_status = last_status
        tail = f" (last status: {last_status!r})" if last_status else ""
        super().__init__(f"no answer after {seconds:g} s while waiting for {waiting_for}{tail}")


class ActionRefusedError(ClientError):
    """The server refused an action; ``status`` is the app's explanation shown to the participant."""

    def __init__(self, action: str, status: str) -> None:
        self.action = action
        self.status = status
        super().__init__(f"{action} refused by the server: {status}")


class ServerFullError(ActionRefusedError):
    """The sign-in was refused because the server serves as many participants as it can (try later)."""


class ElementNotFoundError(ClientError):
    """No GUI element with this label is shown now (wrong protocol step, or a label contract drift)."""

    def __init__(self, label: str, kind: str | None, shown: list[str]) -> None:
        self.label = label
        what = f"{kind} " if kind else ""
        listing = ", ".join(repr(s) for s in shown[:20]) or "nothing"
        super().__init__(f"no {what}element labelled {label!r} is shown (shown now: {listing})")


class ScriptError(ClientError):
    """A client script step is malformed; ``field`` names it, e.g. ``steps[2].rate.value``."""

    def __init__(self, field: str, problem: str) -> None:
        self.field = field
        super().__init__(f"{field}: {problem}")


class ScriptStepFailedError(ClientError):
    """One step of a client script failed; ``index`` (1-based) and ``kind`` name it, the cause says why.

    ``results`` holds the results of the steps before it and the failed step's own entry.
    """

    def __init__(self, index: int, kind: str, cause: Exception) -> None:
        self.index = index
        self.kind = kind
        self.cause = cause
        self.results: list[dict[str, Any]] = []
        super().__init__(f"step {index} ({kind}) failed: {cause}")
