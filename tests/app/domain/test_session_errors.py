"""Bad input and out-of-order actions: a clear error, nothing half-written, the session still usable."""

from __future__ import annotations

import functools

import numpy as np
import pytest

import planner
from app.domain.exceptions import (
    DemonstrationRejectedError,
    ExecutionFailedError,
    InvalidSessionInputError,
    LearningFailedError,
    PlanningFailedError,
    ProtocolError,
    StoreError,
    UnknownTrajectoryError,
)
from app.domain.protocol import E1_STATEMENTS
from app.domain.session import TeachingSession
from app.domain.store import TABLES
from app.exceptions import AppError
from planner import load_scenario
from robot.exceptions import RobotError
from tests.app.domain.session_driver import FREE, TLX, ideal_arm, run_until


def _snapshot(session):
    counts = {
        t: session._store.rows(
            f"SELECT COUNT(*) AS n FROM {t} WHERE participant = ? AND "
            + (
                "kind NOT IN ('demonstration_rejected', 'execution_failed', 'plan_failed')"  # logged refusals
                if t == "events"
                else "1"
            ),
            (session.participant,),
        )[0]["n"]
        for t in TABLES
    }
    return counts, session.state()


@pytest.fixture()
def review(tmp_path):
    """A participant in experiment 1, scenario 1, shown an executed plan that is not rated yet."""
    s = TeachingSession.open(str(tmp_path / "s.db"), "P07", executor=ideal_arm)
    run_until(s, "e1-scenario-1-review", np.random.default_rng(3))
    plan = s.plan()
    s.execute()
    return s, plan


def _refused(session, call, error, match):
    before = _snapshot(session)
    with pytest.raises(error, match=match) as info:
        call()
    assert isinstance(info.value, AppError)
    assert _snapshot(session) == before  # nothing written, state unchanged (same revision)


def test_bad_ratings_are_refused_then_a_good_one_is_accepted(review):
    s, plan = review
    good = E1_STATEMENTS[0]
    _refused(s, lambda: s.rate(plan["id"], good, 8), InvalidSessionInputError, "^value: must be between 1 and 7, got 8")
    _refused(s, lambda: s.rate(plan["id"], good, 0), InvalidSessionInputError, "^value:")
    _refused(s, lambda: s.rate(plan["id"], good, 4.5), InvalidSessionInputError, "^value: expected an integer")
    _refused(s, lambda: s.rate(plan["id"], good, True), InvalidSessionInputError, "^value:")
    _refused(s, lambda: s.rate(plan["id"], "The robot was cute", 5), InvalidSessionInputError, "^statement: unknown")
    _refused(s, lambda: s.rate(plan["id"] + 100, good, 5), UnknownTrajectoryError, "^trajectory_id: no trajectory")
    _refused(s, lambda: s.rate("latest", good, 5), InvalidSessionInputError, "^trajectory_id: expected an integer")
    s.rate(plan["id"], good, "5")  # a button group's "5" counts as 5
    _refused(s, lambda: s.rate(plan["id"], good, 6), ProtocolError, "already rated")
    assert s.state()["rated"] == [good]


def test_out_of_order_actions_name_the_step_and_what_is_allowed(review):
    s, plan = review
    _refused(
        s, s.advance, ProtocolError, r"step 'e1-scenario-1-review': cannot advance now \(allowed now: execute, rate\)"
    )
    _refused(s, lambda: s.submit_tlx(TLX), ProtocolError, "cannot submit tlx now")
    _refused(s, s.plan, ProtocolError, "cannot plan now")
    _refused(s, lambda: s.set_scenario("scenario-3"), ProtocolError, "cannot set scenario now")
    demo = FREE.demonstrate(load_scenario("scenario-1"), np.random.default_rng(0)).to_dict()
    _refused(s, lambda: s.add_demonstration(demo, "path"), ProtocolError, "cannot demonstrate now")
    assert s.set_scenario("scenario-1")["step"] == "e1-scenario-1-review"  # its own scenario: a no-op
    for statement in E1_STATEMENTS:
        s.rate(plan["id"], statement, 4)
    _refused(
        s, lambda: s.add_demonstration(demo, "velocity"), ProtocolError, "takes path demonstrations, not 'velocity'"
    )
    _refused(s, lambda: s.add_demonstration(demo, "sideways"), InvalidSessionInputError, "^kind: must be one of")
    assert s.advance()["step"] == "e1-scenario-2-review"


def test_demonstrations_failing_validation_store_nothing_but_are_logged(review):
    s, plan = review
    for statement in E1_STATEMENTS:
        s.rate(plan["id"], statement, 4)
    ctx = load_scenario("scenario-1")
    good = FREE.demonstrate(ctx, np.random.default_rng(0)).to_dict()
    two_points = {"t": [0.0, 1.0], "x": [ctx.start.tolist(), ctx.goal.tolist()]}
    far_start = {"t": good["t"], "x": (np.asarray(good["x"]) + [0, 0, 0.2]).tolist()}
    backwards = {"t": good["t"][::-1], "x": good["x"]}
    nan = {"t": good["t"], "x": [[float("nan")] * 3] + good["x"][1:]}
    for bad, match in (
        (two_points, "^demonstration rejected: t: needs at least"),
        (far_start, "^demonstration rejected: x: its first sample is"),
        (backwards, "^demonstration rejected: t: must be strictly increasing"),
        (nan, "^demonstration rejected: x: contains NaN"),
        ({"t": [0, 1, 2, 3, 4, 5]}, "^demonstration rejected: x: missing"),
        ("not a trajectory", "^demonstration rejected: demonstration:"),
    ):
        _refused(s, functools.partial(s.add_demonstration, bad, "path"), DemonstrationRejectedError, match)
    rejected = s._store.rows(
        "SELECT COUNT(*) AS n FROM events WHERE participant = ? AND kind = 'demonstration_rejected'", (s.participant,)
    )[0]["n"]
    assert rejected == 6  # the experimenter sees every rejection in events.csv
    demo_id = s.add_demonstration(good, "path")  # still usable: the correction is accepted and learned
    st = s.state()
    assert st["demonstrations"][-1]["id"] == demo_id and st["history"][-1]["demonstration_id"] == demo_id
    assert st["progress"] == {"plans": 1, "corrections": 1} and st["allowed"] == ["plan"]


def test_incomplete_or_invalid_tlx_is_refused(tmp_path):
    s = TeachingSession.open(str(tmp_path / "s.db"), "P08", executor=ideal_arm)
    run_until(s, "e1-tlx", np.random.default_rng(4))
    missing = {k: v for k, v in TLX.items() if k != "effort"}
    _refused(s, lambda: s.submit_tlx(missing), InvalidSessionInputError, r"^tlx.effort: missing")
    _refused(s, lambda: s.submit_tlx({**TLX, "fun": 3}), InvalidSessionInputError, "^tlx.fun: unknown scale")
    _refused(
        s,
        lambda: s.submit_tlx({**TLX, "mental": 101}),
        InvalidSessionInputError,
        "^tlx.mental: must be between 0 and 100",
    )
    _refused(
        s,
        lambda: s.submit_tlx({**TLX, "physical": "low"}),
        InvalidSessionInputError,
        "^tlx.physical: expected a number",
    )
    _refused(s, lambda: s.submit_tlx([1, 2, 3]), InvalidSessionInputError, "^tlx: expected an object")
    s.submit_tlx(TLX)
    assert s.state()["step"] == "e2-scenario-1-ground-truth"


def test_bad_participant_ids_modes_and_scenarios_are_named(tmp_path):
    db = str(tmp_path / "s.db")
    for bad in ("", "  ", "Jane Doe", "../etc", 42, "x" * 65):
        with pytest.raises(InvalidSessionInputError, match="^participant:"):
            TeachingSession.open(db, bad)
    with pytest.raises(InvalidSessionInputError, match="^mode:"):
        TeachingSession.open(db, "P1", mode="party")
    with pytest.raises(InvalidSessionInputError, match="^db_path: expected a file path"):
        TeachingSession.open(42, "P1")
    with pytest.raises(InvalidSessionInputError, match="^executor:"):
        TeachingSession.open(db, "P1", executor="the arm")
    with pytest.raises(InvalidSessionInputError, match="^feature_set: must be one of"):
        TeachingSession.open(db, "P1", feature_set="fancy")
    TeachingSession.open(db, "P1").close()
    with pytest.raises(InvalidSessionInputError, match="already runs the study protocol"):
        TeachingSession.open(db, "P1", mode="free")
    free = TeachingSession.open(db, "dev", mode="free")
    with pytest.raises(InvalidSessionInputError, match="^scenario: unknown scenario 'scenario-9'"):
        free.set_scenario("scenario-9")
    with pytest.raises(InvalidSessionInputError, match="^obstacle.radius: must be positive"):
        free.set_scenario(
            {**load_scenario("scenario-1").to_dict(), "obstacle": {"center": [0.5, 0, 0.1], "radius": -1}}
        )
    assert free.state()["scenario"] == "scenario-1"


def test_weights_from_an_incompatible_planner_are_a_clear_store_error(tmp_path):
    db = str(tmp_path / "s.db")
    s = TeachingSession.open(db, "P09")
    with s._store.transaction() as conn:  # as if written by a planner with other path features
        conn.execute(
            "UPDATE participants SET weights_json = ? WHERE participant = 'P09'",
            ('{"feature_set": "rbf", "path": {"height": 1.0}, "velocity": {"near": [], "far": []}}',),
        )
    s.close()
    with pytest.raises(StoreError, match="^participant 'P09': the stored weights do not fit this planner"):
        TeachingSession.open(db, "P09")


def test_the_experimenter_can_skip_an_unfinished_review_but_not_a_demonstration(review):
    s, plan = review
    st = s.state()
    assert (
        st["time_limit_s"] == 600
        and st["step_started_at"] <= s._store.rows("SELECT MAX(created_at) AS t FROM events")[0]["t"]
    )
    assert s.advance(force=True)["step"] == "e1-scenario-2-review"  # unrated: the participant ran out of time
    forced = s._store.rows(
        "SELECT detail_json FROM events WHERE participant = ? AND kind = 'advance'", (s.participant,)
    )
    assert '"forced": true' in forced[-1]["detail_json"]
    assert (
        s._store.rows("SELECT scenario FROM feedback WHERE participant = ?", (s.participant,))[-1]["scenario"]
        == "scenario-1"
    )
    other = TeachingSession.open(s._store.path, "P10", executor=ideal_arm)
    other.advance()
    _refused(other, lambda: other.advance(force=True), ProtocolError, "step 'e1-scenario-1-path': cannot advance now")


def test_a_task_the_arm_cannot_reach_is_refused_at_planning_with_a_clear_error(tmp_path):
    s = TeachingSession.open(str(tmp_path / "s.db"), "dev", mode="free")  # the real simulated arm
    far = {**load_scenario("scenario-1").to_dict(), "goal": [0.95, -0.5, 0.32], "name": "far goal"}
    s.set_scenario(far)
    # the planner refuses it before anything is planned or executed, naming the goal and the reach
    _refused(s, s.plan, PlanningFailedError, r"^no plan in this scene: goal: \(0\.950, -0\.500, 0\.320\).*reach")
    assert s.state()["plan"] is None
    failures = s._store.rows("SELECT kind FROM events WHERE participant = 'dev' AND kind = 'plan_failed'")
    assert len(failures) == 1


def test_a_learning_failure_keeps_the_demonstration_and_the_weights(tmp_path, monkeypatch):
    s = TeachingSession.open(str(tmp_path / "s.db"), "P11", executor=ideal_arm)
    s.advance()
    before = s.state()

    def no_feasible_plan(*args, **kwargs):
        raise planner.OptimizationError("no collision-free path in this scene")

    monkeypatch.setattr(planner, "learn", no_feasible_plan)
    demo = FREE.demonstrate(load_scenario("scenario-1"), np.random.default_rng(0)).to_dict()
    with pytest.raises(LearningFailedError, match="was stored but learning from it failed: no collision-free"):
        s.add_demonstration(demo, "path")
    after = s.state()
    assert after["step"] == before["step"] and after["weights"] == before["weights"]
    assert [d["learned"] for d in after["demonstrations"]] == [0]  # accepted data is never lost
    monkeypatch.undo()
    s.add_demonstration(demo, "path")  # the participant simply demonstrates again
    assert s.state()["step"] == "e1-scenario-1-velocity"


def test_a_plan_the_arm_refuses_can_be_corrected_in_the_study(tmp_path):
    def refusing_arm(context, trajectory):
        raise RobotError("the plan's point is out of the Panda's gripper-down reach")

    s = TeachingSession.open(str(tmp_path / "s.db"), "P12", executor=refusing_arm)
    run_until(s, "e1-scenario-1-review", np.random.default_rng(6))
    s.plan()
    assert s.state()["allowed"] == ["execute"]
    with pytest.raises(ExecutionFailedError):
        s.execute()
    assert s.state()["allowed"] == ["demonstrate", "execute"]  # not stuck: a correction plans anew
    s.add_demonstration(FREE.demonstrate(load_scenario("scenario-1"), np.random.default_rng(1)).to_dict(), "path")
    assert s.state()["allowed"] == ["plan"] and s.state()["progress"]["corrections"] == 1
