"""Comparison questions in a free-play session: stored, answered, undone, and refused when wrong."""

from __future__ import annotations

import csv
import json
import sqlite3

import numpy as np
import pytest

from app.domain.analysis.report import report_markdown
from app.domain.analysis.study import analyse_study
from app.domain.exceptions import InvalidSessionInputError, ProtocolError
from app.domain.export import export_csv
from app.domain.questions import uncertainty_line
from app.domain.session import TeachingSession
from app.domain.store import MIGRATIONS, SCHEMA_VERSION, Store
from planner import Context
from tests.app.domain.session_driver import FREE, ideal_arm


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    db = str(tmp_path_factory.mktemp("questions") / "q.sqlite")
    s = TeachingSession.open(db, "Q01", mode="free", executor=ideal_arm)
    ctx = Context.from_dict(s.state()["context"])
    s.add_demonstration(FREE.demonstrate(ctx, np.random.default_rng(0)), kind="path")
    yield s
    s.close()


def _rows(session):
    return session._store.rows("SELECT * FROM comparisons WHERE participant = ? ORDER BY id", ("Q01",))


def test_an_answer_is_stored_with_its_question_and_moves_the_plan(session):
    before = session.state()["weights"]
    q = session.ask_question("path")
    assert q is not None and q["part"] == "path" and q["information_gain"] > 0
    stored = _rows(session)[-1]
    assert stored["answer"] is None and json.loads(stored["a_json"]) == q["a"]
    plan = session.answer_question(q["id"], "a")
    stored = _rows(session)[-1]
    assert stored["answer"] == "a" and stored["undone"] == 0 and stored["time_to_answer_s"] >= 0
    state = session.state()
    assert plan is not None and state["plan"]["id"] == plan["id"]
    assert state["weights"] != before  # the session's weights are now the belief's
    assert session.questions_state()["answered"] == 1 and session.questions_state()["can_undo"]


def test_undo_keeps_the_row_and_rebuilds_the_belief_without_it(session):
    q = session.ask_question("path")
    belief_before = session.belief().to_dict()
    session.answer_question(q["id"], "b")
    assert session.belief().to_dict() != belief_before
    n = session.questions_state()["answered"]
    session.undo_answer()
    rows = _rows(session)
    assert rows[-1]["id"] == q["id"] and rows[-1]["answer"] == "b" and rows[-1]["undone"] == 1
    assert session.questions_state()["answered"] == n - 1
    assert session.belief().to_dict() == belief_before  # same evidence, same seed: the same belief


def test_bad_answers_and_stale_ids_are_refused_and_store_nothing(session):
    q = session.ask_question("path")
    count = len(_rows(session))
    with pytest.raises(InvalidSessionInputError, match="answer"):
        session.answer_question(q["id"], "left")
    with pytest.raises(InvalidSessionInputError, match="question_id"):
        session.answer_question(q["id"] - 1, "a")
    with pytest.raises(InvalidSessionInputError, match="part"):
        session.ask_question("speed")
    assert len(_rows(session)) == count and _rows(session)[-1]["answer"] is None


def test_questions_are_for_free_play_only(tmp_path):
    s = TeachingSession.open(str(tmp_path / "s.sqlite"), "S01", mode="study")
    with pytest.raises(ProtocolError, match="free play"):
        s.ask_question()
    s.close()


def test_a_version_4_file_is_backed_up_and_gains_the_comparisons_table(tmp_path):
    path = str(tmp_path / "old.sqlite")
    Store.open(path, migrations=MIGRATIONS[:4]).close()
    store = Store.open(path)
    assert store.version == SCHEMA_VERSION and store.rows("SELECT COUNT(*) AS n FROM comparisons")[0]["n"] == 0
    store.close()
    assert sqlite3.connect(f"{path}.v4.bak").execute("PRAGMA user_version").fetchone()[0] == 4


def test_the_uncertainty_line_names_what_is_known_and_what_is_not():
    sure = dict.fromkeys(("height", "side", "clearance", "speed_near", "speed_far"), 0.9)
    assert uncertainty_line(sure) == (
        "I'm sure which side you like, how high, how far from the obstacle, how fast near it and how fast away "
        "from it. Show me again if I get it wrong."
    )
    assert "I'm unsure how high." in uncertainty_line({**sure, "height": 0.1})
    assert "; I have a rough idea how high." in uncertainty_line({**sure, "height": 0.5})


def test_export_writes_every_question_to_comparisons_csv(session, tmp_path):
    export_csv(session._store.path, str(tmp_path))
    with open(tmp_path / "comparisons.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    stored = _rows(session)
    assert [int(r["id"]) for r in rows] == [r["id"] for r in stored]
    assert [r["answer"] for r in rows] == [r["answer"] or "" for r in stored]
    assert json.loads(rows[0]["a"]) == json.loads(stored[0]["a_json"]) and rows[0]["part"] == "path"


def test_an_empty_export_still_has_the_comparisons_header(tmp_path):
    Store.open(str(tmp_path / "e.sqlite")).close()
    export_csv(str(tmp_path / "e.sqlite"), str(tmp_path / "out"))
    assert (tmp_path / "out" / "comparisons.csv").read_text().startswith("participant,id,created_at")


def test_analyze_counts_questions_and_times_answers_with_their_n(session):
    TeachingSession.open(session._store.path, "S01", mode="study").close()  # analyze needs a study participant
    doc = analyse_study(session._store.path).to_dict()["questions"]
    stored = _rows(session)
    counting = [r for r in stored if r["answer"] is not None and not r["undone"]]
    (mine,) = [p for p in doc["per_participant"] if p["participant"] == "Q01"]
    assert (mine["asked"], mine["answered"], mine["undone"]) == (
        len(stored),
        len(counting),
        sum(r["undone"] for r in stored),
    )
    assert doc["time_per_answer_s"]["n"] == len(counting)
    assert doc["time_per_answer_s"]["mean"] == pytest.approx(np.mean([r["time_to_answer_s"] for r in counting]))
    assert doc["answered_per_participant"] == {**doc["answered_per_participant"], "n": 1, "mean": len(counting)}


def test_the_report_has_a_row_per_participant_asked(session):
    TeachingSession.open(session._store.path, "S01", mode="study").close()
    text = report_markdown(analyse_study(session._store.path), [])
    assert "## Comparison questions" in text and "| Q01 |" in text


def test_the_next_scene_is_offered_only_once_taught_only_in_free_play_and_never_a_refused_scene(tmp_path):
    from app.domain.next_scene import candidate_scenes, scene_named
    from app.domain.validation import check_scene

    fresh = TeachingSession.open(str(tmp_path / "n.sqlite"), "N01", mode="free", executor=ideal_arm)
    with pytest.raises(InvalidSessionInputError, match="teach me first"):
        fresh.open_next_scene()
    fresh.close()
    study = TeachingSession.open(str(tmp_path / "n.sqlite"), "N02", executor=ideal_arm)
    with pytest.raises(ProtocolError, match="free play only"):
        study.open_next_scene()
    study.close()
    scenes = candidate_scenes()
    assert [s.name for s in scenes[:3]] == ["scenario-1", "scenario-2", "scenario-3"] and len(scenes) > 3
    assert all(check_scene(s).to_dict() == s.to_dict() for s in scenes)
    with pytest.raises(InvalidSessionInputError, match="must be one of scenario-1"):
        scene_named("scenario-9")


def test_the_next_scene_is_ranked_apart_from_the_answer_and_then_remembered(tmp_path):
    s = TeachingSession.open(str(tmp_path / "r.sqlite"), "R01", mode="free", executor=ideal_arm)
    ctx = Context.from_dict(s.state()["context"])
    s.add_demonstration(FREE.demonstrate(ctx, np.random.default_rng(0)), kind="path")
    before = s.questions_state()
    assert before["next_scene"] is None and before["next_scene_due"]  # taught, not ranked yet
    ranked = s.rank_next_scene()
    after = s.questions_state()
    assert after["next_scene"] == ranked and not after["next_scene_due"]
    question = s.ask_question("path")
    s.answer_question(question["id"], "a")
    assert s.questions_state()["next_scene_due"]  # new evidence: ranked again when the page asks
    assert s.rank_next_scene()["ranking"] != ranked["ranking"]
    s.close()
