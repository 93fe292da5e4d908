"""The server's log: standard :mod:`logging`, each record with its time, participant and step.

Modules log through ``logging.getLogger(__name__)``; :func:`participant_context` sets who and
which step a thread is working for (context variables, so each tab's worker thread keeps its
own), and :class:`ContextFilter` writes them into every record as ``participant`` and ``step``
("-" where unknown). :class:`ScrubbingFormatter` replaces the experimenter secret, and whatever
follows ``/experimenter/`` in a websocket path, with ``***`` in the whole formatted text,
tracebacks included: a log file can be shared without opening the dashboard to its reader.
:func:`configure_logging` is what ``prefteach serve --log-file FILE --log-level LEVEL`` calls.

Example:
    >>> import io, logging
    >>> stream = io.StringIO()
    >>> handler = logging.StreamHandler(stream)
    >>> handler.addFilter(ContextFilter())
    >>> handler.setFormatter(ScrubbingFormatter("%(participant)s %(step)s %(message)s", secrets=("s3cret",)))
    >>> log = logging.getLogger("example"); log.addHandler(handler); log.propagate = False
    >>> with participant_context("P01", "e1-scenario-1-path"):
    ...     log.warning("opened /experimenter/%s", "s3cret")
    >>> stream.getvalue()
    'P01 e1-scenario-1-path opened /experimenter/***\\n'
"""

from __future__ import annotations

import contextlib
import contextvars
import logging
import os
import re
import sys
from collections.abc import Iterable, Iterator
from typing import Any

from app.domain.private_files import FILE_MODE

LEVELS = ("DEBUG", "INFO", "WARNING", "ERROR", "CRITICAL")
DEFAULT_LEVEL = "INFO"
FORMAT = "%(asctime)s %(levelname)s %(name)s [participant=%(participant)s step=%(step)s] %(message)s"
UNKNOWN = "-"
_participant: contextvars.ContextVar[str] = contextvars.ContextVar("participant", default=UNKNOWN)
_step: contextvars.ContextVar[str] = contextvars.ContextVar("step", default=UNKNOWN)
_EXPERIMENTER_PATH = re.compile(r"(/experimenter/)[^\s?#'\"&/]+")
# the loggers whose records the server's handler takes: the app's, the robot's, and the web stack's
LOGGERS = ("app", "prefteach", "robot", "planner", "viser", "websockets")


@contextlib.contextmanager
def participant_context(participant: str | None, step: str | None = None) -> Iterator[None]:
    """Within the block, this thread's records name ``participant`` and ``step`` (``None``: unknown)."""
    tokens = (_participant.set(participant or UNKNOWN), _step.set(step or UNKNOWN))
    try:
        yield
    finally:
        _step.reset(tokens[1])
        _participant.reset(tokens[0])


class ContextFilter(logging.Filter):
    """Adds ``participant`` and ``step`` of :func:`participant_context` to every record it passes."""

    def filter(self, record: logging.LogRecord) -> bool:
        record.participant = getattr(record, "participant", None) or _participant.get()
        record.step = getattr(record, "step", None) or _step.get()
        return True


class ScrubbingFormatter(logging.Formatter):
    """A formatter whose output never holds one of ``secrets`` nor what follows ``/experimenter/``."""

    def __init__(self, fmt: str = FORMAT, *, secrets: Iterable[str] = ()) -> None:
        super().__init__(fmt)
        self.secrets = tuple(s for s in secrets if s)

    def format(self, record: logging.LogRecord) -> str:
        text = super().format(record)
        for secret in self.secrets:
            text = text.replace(secret, "***")
        return _EXPERIMENTER_PATH.sub(r"\1***", text)


def open_log_file(path: str) -> logging.StreamHandler:
    """A handler appending to ``path``, created (or narrowed to) owner read/write only (0600)."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_APPEND, FILE_MODE)
    os.fchmod(fd, FILE_MODE)  # an existing file too: it names participants
    return logging.StreamHandler(os.fdopen(fd, "a", encoding="utf-8", buffering=1))


def configure_logging(
    *, level: str = DEFAULT_LEVEL, log_file: str | None = None, secrets: Iterable[str] = ()
) -> logging.Handler:
    """Send the server's records (:data:`LOGGERS`) at ``level`` and above to ``log_file``, else stderr.

    ``level`` is one of :data:`LEVELS` (any case); raises ``ValueError`` otherwise, ``OSError`` if
    the file cannot be opened. Returns the handler (the caller may remove it again).
    """
    name = level.upper()
    if name not in LEVELS:
        raise ValueError(f"log level {level!r} is not one of {', '.join(LEVELS)}")
    handler: logging.Handler = open_log_file(log_file) if log_file else _StderrNow()
    handler.addFilter(ContextFilter())
    handler.setFormatter(ScrubbingFormatter(secrets=secrets))
    handler._prefteach = True  # type: ignore[attr-defined]  # a later configuration replaces it
    for logger_name in LOGGERS:
        logger = logging.getLogger(logger_name)
        logger.setLevel(name)
        for old in [h for h in logger.handlers if getattr(h, "_prefteach", False)]:
            logger.removeHandler(old)
        logger.addHandler(handler)
    return handler


class _StderrNow(logging.StreamHandler):
    """Writes to ``sys.stderr`` as it is when a record is written: a redirect made after the server
    was configured (a test's capture, a closed console) must not turn every record into an error."""

    @property
    def stream(self) -> Any:
        return sys.stderr

    @stream.setter
    def stream(self, _value: Any) -> None:
        pass
