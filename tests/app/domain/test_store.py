"""The study database: schema versions, migrations, WAL, atomic transactions."""

from __future__ import annotations

import sqlite3
import threading

import pytest

from app.domain.exceptions import StoreError
from app.domain.store import MIGRATIONS, SCHEMA_VERSION, Store, insert


def _participant(conn: sqlite3.Connection, name: str) -> None:
    insert(
        conn,
        "participants",
        {
            "participant": name,
            "number": 0,
            "created_at": 0.0,
            "mode": "study",
            "step": "familiarisation",
            "weights_json": {"path": {}},
            "step_started_at": 0.0,
            "revision": 0,
            "updated_at": 0.0,
        },
    )


def test_new_file_gets_latest_schema_in_wal_mode(tmp_path):
    store = Store.open(str(tmp_path / "s.db"))
    assert not list(tmp_path.glob("*.bak"))  # nothing to back up in a new file
    assert store.version == SCHEMA_VERSION == len(MIGRATIONS)
    assert store.rows("PRAGMA journal_mode")[0]["journal_mode"] == "wal"
    names = {r["name"] for r in store.rows("SELECT name FROM sqlite_master WHERE type = 'table'")}
    assert {"participants", "demonstrations", "weights", "plans", "likert", "tlx", "events", "feedback"} <= names


def test_old_file_is_migrated_and_keeps_its_rows(tmp_path):
    path = str(tmp_path / "old.db")
    old = Store.open(path, migrations=MIGRATIONS[:1])
    with old.transaction() as conn:
        _participant(conn, "p1")
    assert old.version == 1
    old.close()
    new = Store.open(path)
    assert new.version == SCHEMA_VERSION
    assert [r["participant"] for r in new.rows("SELECT participant FROM participants")] == ["p1"]
    assert new.rows("SELECT COUNT(*) AS n FROM feedback")[0]["n"] == 0
    backup = sqlite3.connect(f"{path}.v1.bak")  # the pre-upgrade file is kept as it was
    assert backup.execute("PRAGMA user_version").fetchone()[0] == 1
    assert backup.execute("SELECT participant FROM participants").fetchall() == [("p1",)]
    backup.close()


def test_the_file_records_the_prefteach_that_made_or_upgraded_it(tmp_path):
    from app.provenance import provenance

    new = Store.open(str(tmp_path / "new.db"))
    meta = new.meta()
    assert {k: meta[k] for k in ("prefteach_version", "git_commit")} == provenance()
    assert "upgraded_from_schema" not in meta and meta["created_at_utc"].endswith("+00:00")
    new.close()
    assert Store.open(str(tmp_path / "new.db")).meta() == meta  # reopening records nothing new
    path = str(tmp_path / "v3.db")
    old = Store.open(path, migrations=MIGRATIONS[:3])
    with old.transaction() as conn:
        _participant(conn, "p1")
    old.close()
    upgraded = Store.open(path)
    assert upgraded.meta()["upgraded_from_schema"] == "3" and upgraded.meta()["prefteach_version"]
    # a session begun before its prefteach recorded itself has no version, rather than a wrong one
    assert upgraded.rows("SELECT prefteach_version, git_commit FROM participants") == [
        {"prefteach_version": None, "git_commit": None}
    ]
    assert sqlite3.connect(f"{path}.v3.bak").execute("PRAGMA user_version").fetchone()[0] == 3


def test_newer_schema_is_refused_with_advice(tmp_path):
    path = str(tmp_path / "future.db")
    conn = sqlite3.connect(path)
    conn.execute(f"PRAGMA user_version = {SCHEMA_VERSION + 5}")
    conn.close()
    with pytest.raises(StoreError, match="newer than this prefteach"):
        Store.open(path)


def test_a_file_that_is_not_a_database_is_refused(tmp_path):
    path = tmp_path / "notes.db"
    path.write_text("these are my notes, not a database " * 100)
    with pytest.raises(StoreError, match="not a usable study database|cannot open"):
        Store.open(str(path))


def test_failed_transaction_writes_nothing(tmp_path):
    store = Store.open(str(tmp_path / "s.db"))
    with pytest.raises(RuntimeError):
        with store.transaction() as conn:
            _participant(conn, "p1")
            raise RuntimeError("boom")
    assert store.rows("SELECT * FROM participants") == []
    with store.transaction() as conn:  # still usable afterwards
        _participant(conn, "p2")
    assert [r["participant"] for r in store.rows("SELECT participant FROM participants")] == ["p2"]


def test_a_closed_store_says_so(tmp_path):
    store = Store.open(str(tmp_path / "s.db"))
    store.close()
    store.close()  # idempotent
    with pytest.raises(StoreError, match="was closed; open the session again"):
        store.rows("SELECT 1")
    with pytest.raises(StoreError, match="was closed"):
        with store.transaction():
            pass


def test_open_waits_for_another_process_holding_the_new_file(tmp_path):
    # SQLite refuses the WAL switch at once (no busy handler) while another connection holds a
    # lock: two processes opening a fresh study database together must not fail "database is locked"
    path = str(tmp_path / "study.db")
    other = sqlite3.connect(path, isolation_level=None, check_same_thread=False)
    other.execute("CREATE TABLE scratch (i INTEGER)")
    other.execute("BEGIN IMMEDIATE")
    other.execute("INSERT INTO scratch VALUES (1)")
    release = threading.Timer(0.3, lambda: other.execute("COMMIT"))
    release.start()
    store = Store.open(path)
    release.join()
    assert store.rows("PRAGMA journal_mode")[0]["journal_mode"] == "wal" and store.version == SCHEMA_VERSION
    store.close()
    other.close()
