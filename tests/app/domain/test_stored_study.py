"""The study a database belongs to: recorded when the file is made, the paper's for an older file,
and serving a database with another study is refused before the port opens."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest

from app.cli.main import main
from app.domain.exceptions import StudyMismatchError
from app.domain.store import MIGRATIONS, Store
from app.domain.stored_study import paper_text, sha256, stored_study, stored_study_row

ROOT = Path(__file__).resolve().parents[3]
PAPER = ROOT / "studies" / "paper.toml"


def _renamed_paper(tmp_path: Path) -> Path:
    """The paper's steps under another title: a study serve accepts, but not the paper's file."""
    text = PAPER.read_text(encoding="utf-8")
    first = text.splitlines()[next(i for i, line in enumerate(text.splitlines()) if line.startswith("title"))]
    path = tmp_path / "renamed.toml"
    path.write_text(text.replace(first, 'title = "Our replication"', 1), encoding="utf-8")
    return path


def test_a_new_file_records_the_study_it_was_made_with(tmp_path: Path) -> None:
    mine = _renamed_paper(tmp_path)
    text = mine.read_text(encoding="utf-8")
    store = Store.open(str(tmp_path / "s.sqlite"), study=(str(mine), text))
    row = stored_study_row(store)
    assert row["text"] == text and row["sha256"] == sha256(text) != sha256(paper_text())
    assert stored_study(store).title == "Our replication"
    store.close()
    plain = Store.open(str(tmp_path / "plain.sqlite"))  # no study given: the paper's
    assert stored_study_row(plain)["text"] == paper_text()
    plain.close()


def test_an_older_file_is_the_papers_study(tmp_path: Path) -> None:
    path = str(tmp_path / "v5.sqlite")
    Store.open(path, migrations=MIGRATIONS[:5]).close()
    mine = _renamed_paper(tmp_path)
    with pytest.raises(StudyMismatchError, match="--db NEW.sqlite"):  # upgraded as the paper's, whatever is served
        Store.open(path, study=(str(mine), mine.read_text(encoding="utf-8")))
    assert sqlite3.connect(f"{path}.v5.bak").execute("PRAGMA user_version").fetchone()[0] == 5
    store = Store.open(path, study=(str(PAPER), PAPER.read_text(encoding="utf-8")))
    assert stored_study_row(store)["text"] == paper_text() and store.version == len(MIGRATIONS)
    store.close()


def test_serve_refuses_a_database_of_another_study_before_the_port_opens(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    db = tmp_path / "paper.sqlite"
    Store.open(str(db)).close()
    before = db.read_bytes()
    with pytest.raises(SystemExit) as exit_:
        main(["serve", "--study", str(_renamed_paper(tmp_path)), "--db", str(db), "--port", "0"])
    err = capsys.readouterr().err
    assert exit_.value.code == 2 and len(err.strip().splitlines()) == 1, err
    assert "'Our replication'" in err and "--db NEW.sqlite" in err and "serving http" not in err
    assert db.read_bytes() == before  # nothing written to the refused database
