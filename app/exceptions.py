"""The error base every app sub-package derives its errors from, and what counts as expected.

Each sub-package keeps its own errors in its ``exceptions`` module (``app.domain.exceptions``,
``app.client.exceptions``, ...), each a subclass of :class:`AppError` that says what was wrong and
how to fix it. An expected error is the user's or the protocol's: the CLI prints it as one line
and exits 2, the web page shows it in "Status"; anything else is a bug and keeps its traceback.

Example:
    >>> from app.domain.exceptions import StoreError
    >>> isinstance(StoreError("no such database"), expected_errors())
    True
    >>> isinstance(KeyError("a bug"), expected_errors())
    False
"""

from __future__ import annotations


class AppError(Exception):
    """Base class of every error the app raises on purpose."""


def expected_errors() -> tuple[type[Exception], ...]:
    """The errors that are the user's or the protocol's: the app's, the planner's and the robot's.

    Imported on call: ``robot`` loads MuJoCo, which ``prefteach --help`` should not wait for.
    """
    from planner.exceptions import PlannerError
    from robot.exceptions import RobotError

    return (AppError, PlannerError, RobotError)
