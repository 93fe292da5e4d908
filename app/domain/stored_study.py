"""The study a database belongs to: the study file's raw text and its sha256, stored once, when
the file is made (schema v6's ``study`` table). A database made before v6 is the paper's study,
so its upgrade records ``studies/paper.toml``'s text.

Serving a database with another study file is refused (:class:`StudyMismatchError`): its
participants' steps, conditions and orders were built from the stored study.

Example:
    >>> from app.domain.store import Store
    >>> store = Store.open(":memory:")
    >>> stored_study(store).title == paper_text_study().title
    True
    >>> len(stored_study_row(store)["sha256"])
    64
"""

from __future__ import annotations

import hashlib
import sqlite3
import time
from functools import cache
from typing import TYPE_CHECKING, Any

from app.domain.exceptions import StoreError

if TYPE_CHECKING:  # the study file's checks load the planner: only when a study is read (the store opens without it)
    from app.domain.study_file import StudyFile

STUDY_SCHEMA = 6  # the schema version that added the study table


def sha256(text: str) -> str:
    """The hex sha256 of a study file's UTF-8 text (what identifies the study in a database)."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


@cache
def paper_text() -> str:
    """The paper's study file, as text."""
    from app.domain.study_file import paper_study_path

    return paper_study_path().read_text(encoding="utf-8")


def paper_text_study() -> StudyFile:
    """The paper's study, parsed from :func:`paper_text`."""
    return study_from_text(paper_text())


def record_study(conn: sqlite3.Connection, text: str, now: float | None = None) -> None:
    """Store ``text`` as the database's study (once: an existing row is kept)."""
    conn.execute(
        "INSERT OR IGNORE INTO study (id, text, sha256, recorded_at) VALUES (1, ?, ?, ?)",
        (text, sha256(text), time.time() if now is None else now),
    )


def stored_study_row(store: Any) -> dict[str, Any]:
    """The ``study`` row (``text``, ``sha256``, ``recorded_at``) of an open :class:`Store`."""
    rows = store.rows("SELECT text, sha256, recorded_at FROM study WHERE id = 1")
    if not rows:  # only a file some other program wrote to could lack it: the migration records one
        raise StoreError(f"study database {store.path!r} records no study; start a new database with --db NEW.sqlite")
    return dict(rows[0])


def stored_study(store: Any) -> StudyFile:
    """The study an open :class:`Store` belongs to."""
    return study_from_text(stored_study_row(store)["text"])


def conn_study(conn: sqlite3.Connection) -> StudyFile:
    """The study of the database behind ``conn`` (inside a transaction); the paper's if none is recorded."""
    row = conn.execute("SELECT text FROM study WHERE id = 1").fetchone()
    return study_from_text(row[0] if row else paper_text())


@cache
def study_from_text(text: str) -> StudyFile:
    """``text`` parsed and checked (once per text: every sign-in reads it)."""
    from app.domain.study_file import parse_study

    return parse_study(text, "the study stored in the database")
