"""`prefteach analyze` on bad input: one line on stderr, exit status 2, and the file left as it was.

Covers a missing file, files that are not a study database (text, an empty file, SQLite with
other tables), a database newer and one older than this prefteach (neither migrated: analyze
opens read-only), and studies with nobody to analyse.
"""

from __future__ import annotations

import hashlib
import sqlite3
from pathlib import Path

import pytest

from app.cli.main import main
from app.domain.analysis import source
from app.domain.session import TeachingSession
from app.domain.store import MIGRATIONS, SCHEMA_VERSION, Store


def _fails(capsys, db: Path, out: Path) -> str:
    with pytest.raises(SystemExit) as exc:
        main(["analyze", "--db", str(db), "--out", str(out), "--json"])
    assert exc.value.code == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith("prefteach: error: ")
    assert captured.out == ""  # no half JSON document
    assert not out.exists()  # nothing written before the input was checked
    return lines[0].removeprefix("prefteach: error: ")


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _version(path: Path) -> int:
    conn = sqlite3.connect(path)
    try:
        return int(conn.execute("PRAGMA user_version").fetchone()[0])
    finally:
        conn.close()


def test_a_missing_database(tmp_path, capsys):
    db = tmp_path / "nope.sqlite"
    assert _fails(capsys, db, tmp_path / "out") == f"study database {str(db)!r} does not exist"
    assert not db.exists()  # not created by opening it


@pytest.mark.parametrize(
    ("content", "problem"),
    [
        (b"participant,step\nP01,done\n" * 50, "file is not a database"),
        (b"", "it has no study tables (participants, plans, likert, ...)"),
    ],
    ids=["text", "empty-file"],
)
def test_a_file_that_is_not_a_database(tmp_path, capsys, content, problem):
    db = tmp_path / "study.sqlite"
    db.write_bytes(content)
    assert _fails(capsys, db, tmp_path / "out") == f"{str(db)!r} is not a prefteach study database: {problem}"
    assert db.read_bytes() == content


def test_sqlite_without_the_study_tables(tmp_path, capsys):
    db = tmp_path / "other.sqlite"
    conn = sqlite3.connect(db)
    conn.execute("CREATE TABLE measurements (x REAL)")
    conn.commit()
    conn.close()
    before = _digest(db)
    assert "is not a prefteach study database: it has no study tables" in _fails(capsys, db, tmp_path / "out")
    assert _digest(db) == before


def test_a_database_newer_than_this_prefteach(tmp_path, capsys):
    db = tmp_path / "study.sqlite"
    Store.open(str(db)).close()
    conn = sqlite3.connect(db)
    conn.execute(f"PRAGMA user_version = {SCHEMA_VERSION + 1}")
    conn.close()
    before = _digest(db)
    message = _fails(capsys, db, tmp_path / "out")
    assert message.startswith(f"study database {str(db)!r} has schema version {SCHEMA_VERSION + 1}, newer than")
    assert _digest(db) == before and _version(db) == SCHEMA_VERSION + 1


def test_an_older_database_is_refused_not_migrated(tmp_path, capsys):
    db = tmp_path / "study.sqlite"
    Store.open(str(db), migrations=MIGRATIONS[:1]).close()
    before = _digest(db)
    message = _fails(capsys, db, tmp_path / "out")
    assert f"has schema version 1, older than this prefteach ({SCHEMA_VERSION})" in message
    assert _digest(db) == before and _version(db) == 1
    assert not list(tmp_path.glob("*.bak"))  # the store's migration backup was never made


def test_a_database_another_process_holds_locked(tmp_path, capsys, monkeypatch):
    db = tmp_path / "study.sqlite"
    Store.open(str(db)).close()
    holder = sqlite3.connect(db, isolation_level=None)
    holder.execute("PRAGMA locking_mode = EXCLUSIVE")
    holder.execute("BEGIN EXCLUSIVE")  # e.g. a maintenance tool: no reader gets in
    monkeypatch.setattr(source, "READ_TIMEOUT_S", 0.1)
    try:
        assert _fails(capsys, db, tmp_path / "out") == f"cannot read study database {str(db)!r}: database is locked"
    finally:
        holder.close()


def test_an_empty_study(tmp_path, capsys):
    db = tmp_path / "study.sqlite"
    Store.open(str(db)).close()  # what a server writes on its first start
    before = _digest(db)
    message = _fails(capsys, db, tmp_path / "out")
    assert message == f"study database {str(db)!r} has no study participants to analyse (no participants at all)"
    assert _digest(db) == before


def test_a_study_with_free_play_sessions_only(tmp_path, capsys):
    db = tmp_path / "study.sqlite"
    TeachingSession.open(str(db), "F01", mode="free").close()
    message = _fails(capsys, db, tmp_path / "out")
    assert message.endswith("has no study participants to analyse (only 1 free-play session(s))")
