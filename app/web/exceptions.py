"""Errors of the web layer.

Each derives from :class:`app.exceptions.AppError` and says what was wrong and how to fix it.
"""

from __future__ import annotations

from app import ui_labels
from app.exceptions import AppError


class StaticAssetsNotFoundError(AppError):
    """The app's web assets (help text, questionnaire wording) are in none of the places it looks."""

    def __init__(self, searched: list[str]) -> None:
        super().__init__(
            f"static assets not found (looked in {', '.join(searched)}): reinstall prefteach "
            "('pip install .' ships the repository's static/ folder as app/static), "
            "or run from a checkout that has static/"
        )


class ActionNotPossibleError(AppError):
    """A button was pressed when its action cannot run (e.g. Stop with nothing recording).

    The message says what to do instead.
    """


class ServerConfigError(AppError, ValueError):
    """A ``TeachingServer`` setting is unusable (a port outside 0-65535, ...); the message names it."""


class IdInUseError(AppError):
    """A participant ID is open in another tab; the message (``ui_labels.already_open``) says what to do."""


class NotCreatedError(AppError):
    """The server requires IDs the experimenter created and this one is not among them."""


class ArmProcessStoppedError(AppError):
    """The process stepping this participant's arm died; they sign in again (a reload) and resume."""

    def __init__(self) -> None:
        super().__init__(ui_labels.ARM_STOPPED)


class ServerFullError(AppError):
    """A sign-in beyond ``prefteach serve --max-participants``: the people signed in keep their speed."""


class ArmsBusyError(AppError):
    """Every simulated arm a seat allows is still alive: tabs that just closed are stopping theirs."""

    def __init__(self, in_use: int) -> None:
        super().__init__(
            f"all {in_use} simulated arms are in use while tabs that just closed stop theirs: "
            "press Sign in again in a few seconds"
        )


class ArmInUseError(AppError):
    """The one real arm is held by another tab (:class:`app.web.arms.SharedRealArm`); free once that tab closed."""

    def __init__(self, why: str = "") -> None:
        super().__init__(
            why
            or "the robot arm is held by another tab: you see it move here, but only that tab moves it. "
            "Wait until that tab is closed (the Robot arm line above says when the arm is free)"
        )


class ArmOfflineError(AppError):
    """The real arm is not connected now (its connection was lost); prefteach reconnects by itself."""

    def __init__(self, why: str) -> None:
        super().__init__(
            f"the robot arm is not connected ({why}); prefteach reconnects every few seconds: "
            "check the arm and its network, then try again"
        )
