"""Errors of the simulated study (``prefteach study``).

Each derives from :class:`app.exceptions.AppError` and says what was wrong and how to fix it.
"""

from __future__ import annotations

from app.exceptions import AppError


class StudyConfigError(AppError, ValueError):
    """A ``prefteach study`` setting is unusable; ``field`` names it (``participants``, ``seed``, ``out``)."""

    def __init__(self, field: str, problem: str) -> None:
        self.field = field
        super().__init__(f"{field}: {problem}")
