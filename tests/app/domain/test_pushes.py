"""Pushes in the session: learned, re-planned from the arm's state, stored in one go, undone."""

from __future__ import annotations

import json
import sqlite3

import numpy as np
import pytest

import planner
from app.domain.analysis.report import report_markdown
from app.domain.analysis.study import analyse_study
from app.domain.exceptions import InvalidSessionInputError, ProtocolError
from app.domain.export import export_tables
from app.domain.session import TeachingSession
from app.domain.store import MIGRATIONS, SCHEMA_VERSION, Store


def _push_up(session: TeachingSession, newtons: float = 15.0) -> tuple[dict, planner.Trajectory]:
    plan = session.plan()
    tr = planner.Trajectory.from_dict(plan["trajectory"])
    k = int(np.searchsorted(tr.t, 2.0))
    push = {
        "time_s": 2.0,
        "motion_s": 2.0,
        "force_n": [[0.0, 0.0, newtons]] * 30,
        "dt_s": 0.01,
        "position": tr.x[k + 3].tolist(),
        "velocity": tr.v[k + 3].tolist(),
    }
    return session.add_push(push, tr), tr


def test_a_push_up_is_stored_with_its_lesson_and_the_new_plan_starts_at_the_arm(tmp_path) -> None:
    db = str(tmp_path / "study.db")
    s = TeachingSession.open(db, "PUSH01", mode="free")
    before = s.state()["weights"]
    out, executing = _push_up(s)
    # the plan climbs at 2 s, so part of an upward push is along the motion too
    assert out["understood"]["path"] == "higher" and out["noted"].startswith("Noted: higher")
    state = s.state()
    assert state["weights"] != before and state["plan"]["id"] == out["plan"]["id"]
    new = planner.Trajectory.from_dict(out["plan"]["trajectory"])
    k = int(np.searchsorted(executing.t, 2.0))
    assert np.linalg.norm(new.x[0] - executing.x[k + 3]) < 1e-3
    # pushed up: in the same scene the learned weights plan a higher motion than before
    ctx = planner.load_scenario("scenario-1")
    heights = [planner.plan(ctx, w).trajectory.x[:, 2].mean() for w in (before, state["weights"])]
    assert heights[1] > heights[0] + 0.001, heights  # 3 mm higher on average for one 15 N push
    store = Store.open(db)
    (row,) = store.rows("SELECT * FROM pushes")
    assert row["undone"] == 0 and row["time_in_plan_s"] == 2.0 and len(json.loads(row["force_json"])) == 30
    assert json.loads(row["weights_before_json"]) == before
    assert json.loads(row["weights_after_json"]) == state["weights"]
    assert json.loads(row["segment_json"])["first"] == k and row["plan_after_id"] == out["plan"]["id"]
    store.close()
    assert s.pushes_state()["count"] == 1
    s.undo_push()
    assert s.state()["weights"] == before and s.pushes_state() == {"count": 0, "can_undo": False, "last": None}
    (row,) = Store.open(db).rows("SELECT undone FROM pushes")
    assert row["undone"] == 1  # the row stays, marked
    with pytest.raises(InvalidSessionInputError, match="no push to undo"):
        s.undo_push()
    tables = export_tables(db)
    assert [r["undone"] for r in tables["pushes"]] == [1] and tables["pushes"][0]["time_in_motion_s"] == 2.0
    s.close()


def test_a_light_push_is_stored_but_teaches_nothing(tmp_path) -> None:
    s = TeachingSession.open(str(tmp_path / "study.db"), "PUSH02", mode="free")
    before = s.state()["weights"]
    out, _ = _push_up(s, newtons=1.0)
    assert out["understood"] == {} and out["plan"] is None and out["noted"].startswith("Noted nothing")
    assert s.state()["weights"] == before
    s.close()


def test_a_malformed_push_or_one_outside_free_play_stores_nothing(tmp_path) -> None:
    db = str(tmp_path / "study.db")
    s = TeachingSession.open(db, "PUSH03", mode="free")
    tr = planner.Trajectory.from_dict(s.plan()["trajectory"])
    for bad in ({"time_s": 2.0}, {"time_s": 2.0, "force_n": "x", "position": [0] * 3, "velocity": [0] * 3}):
        with pytest.raises(InvalidSessionInputError):
            s.add_push(bad, tr)
    late = {"time_s": 99.0, "force_n": [[0, 0, 9.0]], "position": [0.4, 0.3, 0.3], "velocity": [0, 0, 0]}
    with pytest.raises(InvalidSessionInputError, match="after the motion ended"):
        s.add_push(late, tr)
    s.close()
    study = TeachingSession.open(db, "PUSH04")
    with pytest.raises(ProtocolError, match="free play only"):
        study.add_push(late, tr)
    assert Store.open(db).rows("SELECT COUNT(*) AS n FROM pushes")[0]["n"] == 0
    study.close()


def test_a_file_from_before_pushes_is_backed_up_and_gains_the_pushes_table(tmp_path) -> None:
    # the pushes migration needs no other table: it applies after whatever came before it
    before = next(i for i, m in enumerate(MIGRATIONS) if "CREATE TABLE pushes" in m)
    path = str(tmp_path / "old.sqlite")
    Store.open(path, migrations=MIGRATIONS[:before]).close()
    store = Store.open(path)
    assert store.version == SCHEMA_VERSION and store.rows("SELECT COUNT(*) AS n FROM pushes")[0]["n"] == 0
    store.close()
    backup = sqlite3.connect(f"{path}.v{before}.bak")
    assert backup.execute("PRAGMA user_version").fetchone()[0] == before


def test_analyze_counts_each_participants_pushes_and_time_pushing(tmp_path) -> None:
    db = str(tmp_path / "study.db")
    TeachingSession.open(db, "STUDY01").close()  # the analysis needs a study participant
    s = TeachingSession.open(db, "PUSH05", mode="free")
    for _ in range(2):
        _push_up(s)
    s.undo_push()
    s.close()
    analysis = analyse_study(db)
    (mine,) = analysis.to_dict()["pushes"]["per_participant"]
    assert mine == {"participant": "PUSH05", "pushes": 1, "undone": 1, "pushing_s": 0.3}  # 30 samples of 10 ms
    assert analysis.to_dict()["pushes"]["pushes_per_participant"]["n"] == 1
    assert "## Pushes while the arm moved" in report_markdown(analysis, [])
