"""Errors of the command line: an unusable option value or input file."""

from __future__ import annotations

from app.exceptions import AppError


class CommandError(AppError):
    """A CLI command cannot proceed (missing file, unreadable JSON, ...); the message names the file or option."""
