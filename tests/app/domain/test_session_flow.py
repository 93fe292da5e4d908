"""The whole study protocol, end to end, driven by scripted synthetic demonstrators."""

from __future__ import annotations

import json
from itertools import pairwise

import numpy as np
import pytest

from app.domain.protocol import E1_STATEMENTS, E2_STATEMENTS, STUDY_STEPS, presentation_order
from app.domain.session import TeachingSession
from planner import Context, Weights
from tests.app.domain.session_driver import FREE, RATING, TLX, run_until, step_once

pytestmark = pytest.mark.slow  # the module's fixture runs a participant through the whole study


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """One participant through the entire study on the real planner and the real simulated arm,
    with one corrective demonstration in scenario 2."""
    db = str(tmp_path_factory.mktemp("flow") / "study.db")
    session = TeachingSession.open(db, "P01")
    rng = np.random.default_rng(1)
    seen, revisions = [session.state()["step"]], [session.state()["revision"]]
    while step_once(session, rng, corrections={"scenario-2": 1}) is not None:
        st = session.state()
        revisions.append(st["revision"])
        if st["step"] != seen[-1]:
            seen.append(st["step"])
    assert all(b > a for a, b in pairwise(revisions))  # every action is a visible change
    return session, seen


def _rows(session, sql, *params):
    return session._store.rows(sql, (session.participant, *params))


def test_every_protocol_step_is_visited_in_order(finished):
    _, seen = finished
    assert seen == [s.id for s in STUDY_STEPS]


def test_experiment_1_records_feedback_counts_and_interaction_time(finished):
    session, _ = finished
    fb = {r["scenario"]: r for r in _rows(session, "SELECT * FROM feedback WHERE participant = ?")}
    assert [fb[s]["feedback_count"] for s in ("scenario-1", "scenario-2", "scenario-3")] == [1, 1, 0]
    assert fb["scenario-1"]["velocity_demonstrations"] == 1 and fb["scenario-2"]["corrections"] == 1
    assert fb["scenario-2"]["plans"] == 2  # planned again after the correction
    assert all(r["interaction_time_s"] > 0 for r in fb.values())
    assert fb["scenario-1"]["demonstration_time_s"] > 2.0  # two real-time demonstrations of several seconds
    likert = _rows(session, "SELECT statement, value FROM likert WHERE participant = ? AND experiment = 'experiment-1'")
    assert len(likert) == 4 * len(E1_STATEMENTS) and {r["value"] for r in likert} == {RATING}
    tlx = _rows(session, "SELECT * FROM tlx WHERE participant = ?")
    assert len(tlx) == 1 and {k: tlx[0][k] for k in TLX} == TLX


def test_learning_changed_the_weights_and_kept_a_history(finished):
    session, _ = finished
    reasons = [h["reason"] for h in session.state()["history"]]
    assert reasons[0] == "initial" and reasons.count("demonstration") == 3  # path, velocity, one correction
    assert reasons[-1] == "experiment-2-training"
    w = Weights.from_dict(session.state()["weights"])
    assert np.any(w.path != 0) and np.all(w.velocity == 0)  # experiment 2 teaches the path only


def test_experiment_2_shows_counterbalanced_trajectories_and_scores_them(finished):
    session, _ = finished
    number = _rows(session, "SELECT number FROM participants WHERE participant = ?")[0]["number"]
    plans = _rows(session, "SELECT * FROM plans WHERE participant = ? AND experiment = 'experiment-2' ORDER BY id")
    assert len(plans) == 9
    for scenario in ("scenario-1", "scenario-2", "scenario-3"):
        shown = [p for p in plans if p["scenario"] == scenario]
        assert tuple(p["source"] for p in shown) == presentation_order(number, scenario)
        err = {p["source"]: p["distance_error"] for p in shown}
        assert err["optimized"] < min(err["dummy-1"], err["dummy-2"])  # the paper's Table, for one person
        assert err["optimized"] <= 0.12
        fe = {p["source"]: json.loads(p["feature_errors_json"]) for p in shown}
        assert fe["dummy-1"]["height"] > fe["optimized"]["height"]  # dummy 1 is low
        assert fe["dummy-2"]["obstacle_side"] > fe["optimized"]["obstacle_side"]  # dummy 2 is on the far side
    ratings = _rows(session, "SELECT * FROM likert WHERE participant = ? AND experiment = 'experiment-2'")
    assert len(ratings) == 9 and {r["statement"] for r in ratings} == set(E2_STATEMENTS)
    means = _rows(
        session, "SELECT scenario, learned FROM demonstrations WHERE participant = ? AND purpose = 'ground_truth_mean'"
    )
    trained = _rows(session, "SELECT training_scenario FROM participants WHERE participant = ?")[0]["training_scenario"]
    assert {(m["scenario"], m["learned"]) for m in means} == {
        (s, int(s == trained)) for s in ("scenario-1", "scenario-2", "scenario-3")
    }


def test_the_real_arm_executed_every_rated_trajectory(finished):
    session, _ = finished
    rows = _rows(session, "SELECT plan_id, metrics_json FROM executions WHERE participant = ?")
    rated = {r["plan_id"] for r in _rows(session, "SELECT plan_id FROM likert WHERE participant = ?")}
    assert rated <= {r["plan_id"] for r in rows}
    metrics = [json.loads(r["metrics_json"]) for r in rows]
    # dummies are not optimised for the arm, yet every shown trajectory is tracked within 15 mm
    assert all(m["max_error_m"] < 0.015 and "executed" in m for m in metrics)


def test_the_finished_study_allows_nothing_more(finished):
    session, _ = finished
    st = session.state()
    assert st["step"] == "done" and st["allowed"] == []
    assert len(json.dumps(st, allow_nan=False)) < 50_000  # strict JSON, small enough for the GUI's state text


def test_experiment_2_trains_on_scenario_3_for_the_next_participant(tmp_path):
    db = str(tmp_path / "s.db")
    TeachingSession.open(db, "first").close()
    TeachingSession.open(db, "experimenter", mode="free").close()  # free play does not count
    second = TeachingSession.open(db, "second", executor=lambda c, t: {"rms_error_m": 0.0})
    run_until(second, "e2-scenario-1-rate", np.random.default_rng(2))
    means = _rows(
        second,
        "SELECT scenario FROM demonstrations WHERE participant = ? AND purpose = 'ground_truth_mean' AND learned = 1",
    )
    assert [m["scenario"] for m in means] == ["scenario-3"]


def test_free_play_allows_any_order_and_learns_every_kind(tmp_path):
    s = TeachingSession.open(str(tmp_path / "s.db"), "dev", mode="free", executor=lambda c, t: {"rms_error_m": 0.0})
    st = s.set_scenario("scenario-2")
    assert st["scenario"] == "scenario-2" and st["plan"] is None
    custom = {**st["context"], "obstacle": {"center": [0.55, 0.1, 0.12], "radius": 0.1}}
    assert s.set_scenario(custom)["context"]["obstacle"]["radius"] == 0.1
    plan = s.plan()
    s.rate(plan["id"], E2_STATEMENTS[0], 3)  # free play may rate without executing
    s.execute()
    s.submit_tlx(TLX)
    demo = FREE.demonstrate(Context.from_dict(custom), np.random.default_rng(0))
    s.add_demonstration(demo.to_dict(), "both")
    st = s.state()
    assert st["step"] == "free-play" and st["history"][-1]["part"] == "both" and st["plan"] is None


def test_experiment_2_documents_do_not_give_the_dummies_away(finished):
    session, _ = finished
    rows = _rows(
        session, "SELECT source, duration_s, plan_json FROM plans WHERE participant = ? AND experiment = 'experiment-2'"
    )
    for scenario_rows in (rows[0:3], rows[3:6], rows[6:9]):
        assert {tuple(sorted(json.loads(r["plan_json"]))) for r in scenario_rows} == {
            ("id", "label", "scenario", "trajectory")
        }
        assert max(r["duration_s"] for r in scenario_rows) - min(r["duration_s"] for r in scenario_rows) < 1e-6
