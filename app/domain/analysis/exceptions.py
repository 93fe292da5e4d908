"""Errors of the study analysis: the database it was given cannot be analysed.

Each says which file and why, in one line (the CLI prints it and exits 2). Nothing is ever
written to the database, whatever the error.

Example:
    >>> from app.exceptions import AppError
    >>> error = NewerDatabaseError("study.sqlite", 9, 2)
    >>> isinstance(error, AppError), str(error).split(";")[0]
    (True, "study database 'study.sqlite' has schema version 9, newer than this prefteach (2)")
"""

from __future__ import annotations

from app.exceptions import AppError


class AnalysisError(AppError):
    """The analysis cannot run on this input; the message names the file and what is wrong."""


class DatabaseMissingError(AnalysisError):
    """The path given as the study database is not an existing file."""

    def __init__(self, path: str) -> None:
        self.path = path
        super().__init__(f"study database {path!r} does not exist")


class DatabaseUnreadableError(AnalysisError):
    """SQLite cannot read the file (no permission, locked, a read-only folder without its WAL index)."""

    def __init__(self, path: str, problem: str) -> None:
        self.path, self.problem = path, problem
        super().__init__(f"cannot read study database {path!r}: {problem}")


class NotAStudyDatabaseError(AnalysisError):
    """The file is not SQLite, or SQLite without prefteach's study tables."""

    def __init__(self, path: str, problem: str) -> None:
        self.path, self.problem = path, problem
        super().__init__(f"{path!r} is not a prefteach study database: {problem}")


class NewerDatabaseError(AnalysisError):
    """The file's ``PRAGMA user_version`` is newer than the schema this prefteach knows."""

    def __init__(self, path: str, version: int, known: int) -> None:
        self.path, self.version, self.known = path, version, known
        super().__init__(
            f"study database {path!r} has schema version {version}, newer than this prefteach ({known}); "
            "upgrade prefteach to analyse it"
        )


class OlderDatabaseError(AnalysisError):
    """The file has an older schema; analysis reads it read-only, so it is not migrated here."""

    def __init__(self, path: str, version: int, known: int) -> None:
        self.path, self.version, self.known = path, version, known
        super().__init__(
            f"study database {path!r} has schema version {version}, older than this prefteach ({known}); "
            "run `prefteach export` on it once to upgrade it (a backup is kept), then analyse it"
        )


class EmptyStudyError(AnalysisError):
    """The database holds no study participant (none at all, or free-play sessions only)."""

    def __init__(self, path: str, free_play: int) -> None:
        self.path, self.free_play = path, free_play
        detail = f"only {free_play} free-play session(s)" if free_play else "no participants at all"
        super().__init__(f"study database {path!r} has no study participants to analyse ({detail})")
