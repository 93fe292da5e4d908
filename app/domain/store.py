"""The study database: one SQLite file in WAL mode, versioned with ``PRAGMA user_version``."""

from __future__ import annotations

import contextlib
import json
import logging
import os
import sqlite3
import threading
import time
import weakref
from collections.abc import Iterator, Mapping
from datetime import UTC, datetime
from typing import Any

from app.domain.exceptions import StoreError, StoreFileLostError, StudyMismatchError
from app.domain.migrations import MIGRATIONS
from app.domain.private_files import create_private_file
from app.domain.stored_study import STUDY_SCHEMA, paper_text, record_study, sha256, stored_study_row, study_from_text
from app.provenance import provenance

BUSY_TIMEOUT_S = 30.0  # how long a connection waits for another process's write lock
# How often a server re-checks its database file between commits (every commit checks it too): a
# page says within seconds that nothing more can be saved, for one stat() per interval.
FILE_CHECK_INTERVAL_S = 2.0
_log = logging.getLogger("prefteach.store")
_OPEN: dict[str, weakref.WeakSet[Store]] = {}  # open stores by absolute path: a lost file is not silently remade
_TOLD: set[tuple[str, str]] = set()  # (path, problem) already logged: once per file, not once per tab

SCHEMA_VERSION = len(MIGRATIONS)
META_SCHEMA = 4  # the schema version that added the meta table

TABLES = (
    "participants",
    "demonstrations",
    "weights",
    "plans",
    "executions",
    "likert",
    "tlx",
    "events",
    "feedback",
    "roster",
    "comparisons",
    "pushes",
)  # the tables with a participant column; the file's own ``meta`` (key, value) is not one


class Store:
    """One connection to the study database, safe to share between threads.

    Every write goes through :meth:`transaction` (``BEGIN IMMEDIATE`` … ``COMMIT``), so a call
    either commits all its rows or none; ``synchronous=FULL`` makes a commit survive a crash of
    the process and of the machine. Other processes may use the same file at the same time.

    Example:
        >>> store = Store.open(":memory:")
        >>> store.version == SCHEMA_VERSION
        True
    """

    def __init__(self, conn: sqlite3.Connection, path: str) -> None:
        self._conn = conn
        self._lock = threading.RLock()
        self._closed = False
        self.path = path
        self.lost: str | None = None  # what happened to the file, once it is gone, replaced or unwritable
        self._identity = _identity(path)

    @classmethod
    def open(
        cls,
        path: str,
        *,
        migrations: tuple[str, ...] = MIGRATIONS,
        create: bool = True,
        study: tuple[str, str] | None = None,
    ) -> Store:
        """Open and migrate the database at ``path``, creating it (0600) if ``create``.

        ``study`` (the study file's path and text) is the study a new file records, and one an
        existing file must hold (else :class:`StudyMismatchError`); None: the paper's for a new file.

        Refused (:class:`StoreFileLostError`) when another store of this process has the file open
        and it was deleted or replaced meanwhile: a fresh file must not silently take its place.
        """
        key = os.path.abspath(path) if path != ":memory:" else ""
        for other in [o for o in _OPEN.get(key, ()) if not o._closed]:
            problem = other.file_problem()
            if problem is not None:
                raise StoreFileLostError(path, problem)
        if key and not create and not os.path.exists(path):
            raise StoreFileLostError(path, "does not exist")
        if key:
            create_private_file(path)
        try:
            # isolation_level=None: no implicit transactions, ours are explicit
            conn = sqlite3.connect(path, timeout=BUSY_TIMEOUT_S, isolation_level=None, check_same_thread=False)
            conn.row_factory = sqlite3.Row
            conn.execute(f"PRAGMA busy_timeout = {int(BUSY_TIMEOUT_S * 1000)}")
            _enable_wal(conn)
            conn.execute("PRAGMA synchronous = FULL")
            conn.execute("PRAGMA foreign_keys = ON")
        except sqlite3.DatabaseError as exc:
            raise StoreError(f"cannot open study database {path!r}: {exc}") from None
        store = cls(conn, path)
        store._migrate(migrations, study[1] if study else None)
        if study is not None:
            store._check_study(*study)
        if key:
            _OPEN.setdefault(key, weakref.WeakSet()).add(store)
        return store

    def file_problem(self) -> str | None:
        """Why the file opened is no longer the one written to (deleted, replaced by another file, or
        unwritable), or None. Logged once per file; once lost, it stays lost for this store."""
        if self.lost is None and self._identity is not None:
            try:
                now = _identity(self.path)
            except OSError:
                now = None
            if now is None:
                self.lost = "was deleted"
            elif now != self._identity:
                self.lost = "was replaced by another file"
            elif not os.access(self.path, os.W_OK):
                self.lost = "is no longer writable"
            if self.lost is not None and (self.path, self.lost) not in _TOLD:
                _TOLD.add((self.path, self.lost))
                _log.error("study database %s %s while in use: nothing more can be saved", self.path, self.lost)
        return self.lost

    def _migrate(self, migrations: tuple[str, ...], study_text: str | None) -> None:
        try:
            self._backup_before_upgrade(len(migrations))
            with self.transaction() as conn:
                version = conn.execute("PRAGMA user_version").fetchone()[0]
                if version > len(migrations):
                    raise StoreError(
                        f"study database {self.path!r} has schema version {version}, newer than this "
                        f"prefteach ({len(migrations)}); upgrade prefteach to read it"
                    )
                for i in range(version, len(migrations)):
                    for statement in _statements(migrations[i]):
                        conn.execute(statement)
                    conn.execute(f"PRAGMA user_version = {i + 1}")
                if version < META_SCHEMA <= len(migrations):
                    _record_meta(conn, version)
                if version < STUDY_SCHEMA <= len(migrations):  # a file older than v6 ran the paper's study
                    record_study(conn, study_text if version == 0 and study_text is not None else paper_text())
        except sqlite3.DatabaseError as exc:
            self.close()
            raise StoreError(f"{self.path!r} is not a usable study database: {exc}") from None

    def _check_study(self, path: str, text: str) -> None:
        """Refuse (and close) a file made with another study than ``text`` (the file at ``path``)."""
        stored = stored_study_row(self)
        if stored["sha256"] != sha256(text):
            self.close()
            given = study_from_text(text).title
            raise StudyMismatchError(self.path, study_from_text(stored["text"]).title, given, path)

    def _backup_before_upgrade(self, target: int) -> None:
        """Copy a file holding study data to ``<path>.v<N>.bak`` before migrating it: a failed or
        unwanted upgrade must never cost a study its data."""
        with self._lock:
            version = self._conn.execute("PRAGMA user_version").fetchone()[0]
            if self.path == ":memory:" or version == 0 or version >= target:
                return
            create_private_file(f"{self.path}.v{version}.bak")  # the backup holds the same data: 0600 too
            backup = sqlite3.connect(f"{self.path}.v{version}.bak")
            try:
                self._conn.backup(backup)
            finally:
                backup.close()

    def meta(self) -> dict[str, str | None]:
        """The ``meta`` table: ``prefteach_version`` and ``git_commit`` of the prefteach that made the file
        (or upgraded it: then ``upgraded_from_schema`` names the version it had), and ``created_at_utc``."""
        return {row["key"]: row["value"] for row in self.rows("SELECT key, value FROM meta ORDER BY key")}

    @property
    def version(self) -> int:
        """The schema version of the open file."""
        with self._lock:
            return int(self._conn.execute("PRAGMA user_version").fetchone()[0])

    @contextlib.contextmanager
    def transaction(self) -> Iterator[sqlite3.Connection]:
        """Hold the write lock; commit on success, roll back on any exception.

        The file is checked before the commit: into a deleted or replaced file nothing is committed
        (:class:`StoreFileLostError`), so nothing is confirmed that a restart would not find.
        """
        with self._lock:
            self._check_open()
            self._conn.execute("BEGIN IMMEDIATE")
            try:
                yield self._conn
                problem = self.file_problem()
                if problem is not None:
                    raise StoreFileLostError(self.path, problem)
            except BaseException:
                self._conn.execute("ROLLBACK")
                raise
            self._conn.execute("COMMIT")

    @contextlib.contextmanager
    def snapshot(self) -> Iterator[None]:
        """Reads inside see one consistent state of the file while others keep writing (WAL)."""
        with self._lock:
            self._check_open()
            self._conn.execute("BEGIN DEFERRED")
            try:
                yield
            finally:
                self._conn.execute("COMMIT")

    def rows(self, sql: str, params: tuple[Any, ...] = ()) -> list[dict[str, Any]]:
        """Run a read query; rows as plain dicts."""
        with self._lock:
            self._check_open()
            return [dict(r) for r in self._conn.execute(sql, params).fetchall()]

    def close(self) -> None:
        """Close the connection (idempotent)."""
        with self._lock:
            self._closed = True
            self._conn.close()

    def _check_open(self) -> None:
        if self._closed:
            raise StoreError(f"the connection to {self.path!r} was closed; open the session again")


def _identity(path: str) -> tuple[int, int] | None:
    """(device, inode) of the file at ``path``; None for an in-memory database. Raises OSError if gone."""
    if path == ":memory:" or path.startswith("file:"):
        return None
    st = os.stat(path)
    return st.st_dev, st.st_ino


def _enable_wal(conn: sqlite3.Connection) -> None:
    """Switch the file to WAL, waiting out another process's lock as busy_timeout would.

    SQLite answers this pragma SQLITE_BUSY at once, without the busy handler, while another
    connection holds a lock on the file (e.g. a second process switching the same new file), so
    two processes opening a fresh database together raced; the wait here is explicit.
    """
    deadline = time.monotonic() + BUSY_TIMEOUT_S
    while True:
        try:
            conn.execute("PRAGMA journal_mode = WAL")
            return
        except sqlite3.OperationalError as exc:
            if getattr(exc, "sqlite_errorcode", None) != sqlite3.SQLITE_BUSY or time.monotonic() > deadline:
                raise
            time.sleep(0.01)


def _record_meta(conn: sqlite3.Connection, old_version: int) -> None:
    """Record which prefteach made (``old_version`` 0) or upgraded the file, once."""
    rows: dict[str, str | None] = {**provenance(), "created_at_utc": datetime.now(UTC).isoformat(timespec="seconds")}
    if old_version:
        rows["upgraded_from_schema"] = str(old_version)
    conn.executemany("INSERT OR IGNORE INTO meta (key, value) VALUES (?, ?)", rows.items())


def insert(conn: sqlite3.Connection, table: str, row: Mapping[str, Any]) -> int:
    """Insert one row (values that are dicts or lists are stored as JSON); returns its id."""
    if table not in TABLES:
        raise ValueError(f"unknown table {table!r}")
    cols = list(row)
    values = [_cell(row[c]) for c in cols]
    sql = f"INSERT INTO {table} ({', '.join(cols)}) VALUES ({', '.join('?' for _ in cols)})"
    row_id = conn.execute(sql, values).lastrowid
    if row_id is None:  # sqlite3 sets it for every INSERT; None would mean the row was not written
        raise StoreError(f"the insert into {table!r} wrote no row")
    return row_id


def _cell(value: Any) -> Any:
    return json.dumps(value) if isinstance(value, (dict, list)) else value


def _statements(script: str) -> list[str]:
    return [s.strip() for s in script.split(";") if s.strip()]
