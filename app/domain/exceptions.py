"""Errors of the study domain: bad session input, protocol refusals, the store.

A session method that raises one of these has written nothing: the session stays usable.

Each derives from :class:`app.exceptions.AppError` and says what was wrong and how to fix it.
"""

from __future__ import annotations

from app.exceptions import AppError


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


class StoreFileLostError(StoreError):
    """The study database file was deleted, replaced or made unwritable while in use: nothing more
    can be saved. ``path`` is the file, ``problem`` what happened to it."""

    def __init__(self, path: str, problem: str) -> None:
        self.path, self.problem = path, problem
        super().__init__(
            f"the study database {path} {problem}: data can no longer be saved; please fetch the experimenter "
            "(who restores the file and restarts prefteach serve)"
        )


class LearningFailedError(AppError):
    """The demonstration was stored but learning from it failed (the weights are unchanged)."""


class PlanningFailedError(AppError):
    """The planner found no acceptable trajectory in this scene; move the obstacle or the goal."""


class ExecutionFailedError(AppError):
    """The simulated arm could not execute the plan (unreachable, unsafe); the plan is kept."""


class StudyFileError(AppError, ValueError):
    """A study file is unreadable or wrong: ``key`` is the key path (e.g. ``parts[2].scenes[0]``),
    ``problem`` what is wrong there and how to fix it.

    Example:
        >>> str(StudyFileError("my.toml", "design.conditions", "a within design needs at least 2 conditions, got 1"))
        'study file my.toml: design.conditions: a within design needs at least 2 conditions, got 1'
    """

    def __init__(self, path: str, key: str, problem: str) -> None:
        self.path, self.key, self.problem = path, key, problem
        where = f"{key}: " if key else ""
        super().__init__(f"study file {path}: {where}{problem}")


class StudyMismatchError(StoreError):
    """The study database was made with another study file than the one served: its participants'
    steps and conditions would not match. ``path`` is the database, ``stored`` and ``given`` the
    two studies' titles.

    Example:
        >>> error = StudyMismatchError("a.sqlite", "Paper", "Two learners", "mine.toml")
        >>> str(error).split("; ")[1]
        'serve it with its own study file, or start a new database for this one with --db NEW.sqlite'
    """

    def __init__(self, path: str, stored: str, given: str, given_path: str) -> None:
        self.path, self.stored, self.given = path, stored, given
        super().__init__(
            f"study database {path} was made with the study {stored!r}, not {given_path} ({given!r}); serve it with "
            "its own study file, or start a new database for this one with --db NEW.sqlite"
        )
