"""Errors raised by the app package. Each says what was wrong and how to fix it.

Every class derives from :class:`AppError`, which the CLI turns into one line on stderr and exit
code 2. A session method that raises one of these has written nothing: the session stays usable.
"""

from __future__ import annotations


class AppError(Exception):
    """Base class of every error the app raises on purpose."""


class InvalidSessionInputError(AppError, ValueError):
    """An argument of a session call has the wrong type or value.

    ``field`` names the offending argument or key (e.g. ``"value"``, ``"tlx.effort"``).
    """

    def __init__(self, field: str, problem: str) -> None:
        self.field = field
        self.problem = problem
        super().__init__(f"{field}: {problem}")


class DemonstrationRejectedError(InvalidSessionInputError):
    """A demonstration failed validation (too short, NaN, far from start/goal, ...); nothing was stored."""

    def __init__(self, field: str, problem: str) -> None:
        super().__init__(field, problem)
        self.args = (f"demonstration rejected: {field}: {problem}",)

    def __str__(self) -> str:
        return self.args[0]


class ProtocolError(AppError):
    """The action is not allowed at this protocol step (e.g. rating before executing).

    ``step`` is the current step id and ``allowed`` the actions that are allowed now.
    """

    def __init__(self, step: str, problem: str, allowed: list[str] | None = None) -> None:
        self.step = step
        self.problem = problem
        self.allowed = list(allowed or [])
        hint = f" (allowed now: {', '.join(self.allowed)})" if self.allowed else ""
        super().__init__(f"step {step!r}: {problem}{hint}")


class UnknownTrajectoryError(InvalidSessionInputError):
    """A rating names a trajectory id this participant was never shown."""


class ConcurrentUpdateError(AppError):
    """Another window or process changed this participant's session meanwhile; reload and retry."""


class StoreError(AppError):
    """The study database cannot be opened or used (wrong file, newer schema, locked, ...)."""


class LearningFailedError(AppError):
    """The demonstration was stored but learning from it failed (the weights are unchanged)."""


class PlanningFailedError(AppError):
    """The planner found no acceptable trajectory in this scene; move the obstacle or the goal."""


class ExecutionFailedError(AppError):
    """The simulated arm could not execute the plan (unreachable, unsafe); the plan is kept."""


# --- headless client (app.client) -------------------------------------------------------------


class ClientError(AppError):
    """The headless client could not do what a participant asked (base of the client's errors)."""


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
    """One step of a client script failed; ``index`` (1-based) and ``kind`` name it, the cause says why."""

    def __init__(self, index: int, kind: str, cause: Exception) -> None:
        self.index = index
        self.kind = kind
        self.cause = cause
        super().__init__(f"step {index} ({kind}) failed: {cause}")


class StudyConfigError(AppError, ValueError):
    """A ``prefteach study`` setting is unusable; ``field`` names it (``participants``, ``seed``, ``out``)."""

    def __init__(self, field: str, problem: str) -> None:
        self.field = field
        super().__init__(f"{field}: {problem}")


class StaticAssetsNotFoundError(AppError):
    """The app's web assets (help text, questionnaire wording) are in none of the places it looks."""

    def __init__(self, searched: list[str]) -> None:
        super().__init__(
            f"static assets not found (looked in {', '.join(searched)}): reinstall prefteach "
            "('pip install .' ships the repository's static/ folder as app/static), or run from a checkout that has static/"
        )
