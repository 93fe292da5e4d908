"""The study analysis on hand-made study data: which rows count, and statistics that cannot be computed.

Each case builds the rows a store would hold (no server, no planner), so a rule is checked by
itself: first vs last trajectory of a scenario, who is left out of which part, n when a value is
missing, notes instead of NaN for too few participants or tied ratings, the test arithmetic.
"""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest
from scipy import stats

from app.domain.analysis.cohort import select_cohort
from app.domain.analysis.describe import describe
from app.domain.analysis.inference import holm, rank_biserial, wilcoxon
from app.domain.analysis.source import Demonstration, Feedback, Participant, Plan, Rating, StudyData, TlxAnswer
from app.domain.analysis.study import analyse
from app.domain.protocol import E1_STATEMENTS, E2_STATEMENTS, PRESENTED, TLX_SCALES

E2 = E2_STATEMENTS[0]


def _finished(name: str, number: int) -> Participant:
    return Participant(name, number, "study", "done", "scenario-1" if number % 2 == 0 else "scenario-3")


def _e2_rows(participant: str, ratings: dict[str, dict[str, int]], first_id: int) -> tuple[list[Plan], list[Rating]]:
    """Experiment 2's plans and ratings: ``ratings[scenario][source]``, distance error 0.1 × position."""
    plans, rated, pid = [], [], first_id
    for s, by_source in ratings.items():
        for position, (src, value) in enumerate(by_source.items()):
            step = f"e2-{s}-rate"
            plans.append(Plan(pid, participant, "experiment-2", step, s, src, position, 0.1 * (position + 1), {}))
            rated.append(Rating(participant, "experiment-2", step, s, pid, E2, value))
            pid += 1
    return plans, rated


def _study(people: list[Participant], ratings: dict[str, dict[str, dict[str, int]]]) -> StudyData:
    plans, rated = [], []
    for i, (p, by_scenario) in enumerate(ratings.items()):
        pl, ra = _e2_rows(p, by_scenario, 1000 * (i + 1))
        plans += pl
        rated += ra
    return StudyData("mem", 2, tuple(people), (), tuple(plans), tuple(rated), (), (), ())


def test_first_and_last_trajectory_of_a_scenario_and_a_refused_first_plan():
    review = "e1-scenario-1-review"
    people = (Participant("A", 0, "study", "done", "scenario-1"), Participant("B", 1, "study", "done", "scenario-3"))
    plans = (
        Plan(1, "A", "experiment-1", review, "scenario-1", "optimized", None, None, {}),
        Plan(2, "A", "experiment-1", review, "scenario-1", "optimized", None, None, {}),
        Plan(3, "B", "experiment-1", review, "scenario-1", "optimized", None, None, {}),  # the arm refused it
        Plan(4, "B", "experiment-1", review, "scenario-1", "optimized", None, None, {}),
    )
    ratings = tuple(
        Rating(p, "experiment-1", review, "scenario-1", plan, st, value)
        for p, plan, value in (("A", 1, 3), ("A", 2, 6), ("B", 4, 7))
        for st in E1_STATEMENTS
    )
    demos = (
        Demonstration("A", "experiment-1", "e1-scenario-1-path", "scenario-1", "path", "training", 10.0),
        Demonstration("A", "experiment-1", "e1-scenario-1-velocity", "scenario-1", "velocity", "training", 4.0),
        Demonstration("A", "experiment-1", review, "scenario-1", "path", "correction", 6.5),
        Demonstration("A", "familiarisation", "familiarisation", "scenario-1", "path", "practice", 30.0),
    )
    feedback = (Feedback("A", "scenario-1", 2, 80.0),)
    data = StudyData("mem", 2, people, demos, plans, ratings, (), feedback, ())
    e1 = analyse(data).to_dict()["experiment1"]
    statement = E1_STATEMENTS[1]
    assert e1["likert_first"]["scenario-1"][statement] == {**describe([3]).to_dict()}  # B's first plan was never rated
    assert e1["likert_last"]["scenario-1"][statement]["n"] == 2
    assert e1["likert_last"]["scenario-1"][statement]["mean"] == 6.5
    a1 = next(r for r in e1["per_participant"] if r["participant"] == "A" and r["scenario"] == "scenario-1")
    # feedback: training + correction (not the velocity demonstration, not practice); hands-on = their durations
    assert (a1["feedback"], a1["corrections"], a1["interaction_time_s"]) == (2, 1, 16.5)
    assert (a1["wall_time_s"], a1["velocity_time_s"]) == (80.0, 4.0)
    assert e1["wall_time_s"]["scenario-1"]["n"] == 1  # B has no stored effort row: n says so
    assert e1["feedback"]["scenario-1"]["n"] == 2


def test_each_participant_is_left_out_of_the_part_they_did_not_finish_only():
    people = (
        Participant("A", 0, "study", "done", "scenario-1"),
        Participant("B", 1, "study", "e2-scenario-3-rate", "scenario-3"),
        Participant("C", 2, "study", "familiarisation", "scenario-1"),
        Participant("D", 3, "free", "free-play", None),
    )
    cohort = select_cohort(people)
    assert cohort.experiment1 == ("A", "B") and cohort.experiment2 == ("A",)
    assert [e.to_dict() for e in cohort.excluded] == [
        {
            "participant": "B",
            "part": "experiment2",
            "reason": "did not finish experiment 2 (stopped at e2-scenario-3-rate)",
        },
        {
            "participant": "C",
            "part": "experiment1",
            "reason": "did not finish experiment 1 (stopped at familiarisation)",
        },
        {
            "participant": "C",
            "part": "experiment2",
            "reason": "did not reach experiment 2 (stopped at familiarisation)",
        },
        {"participant": "D", "part": "experiment1", "reason": "free play"},
        {"participant": "D", "part": "experiment2", "reason": "free play"},
    ]


def test_too_few_participants_give_notes_with_n_not_nan():
    ratings = {p: {"scenario-1": {"optimized": 7, "dummy-1": 3, "dummy-2": 2}} for p in ("A", "B")}
    doc = analyse(_study([_finished("A", 0), _finished("B", 1)], ratings)).to_dict()
    json.dumps(doc, allow_nan=False)
    tests = doc["experiment2"]["tests"]["scenario-1"]
    assert tests["friedman"] == {"statistic": None, "p": None, "n": 2, "note": "needs at least 3 participants"}
    pair = tests["wilcoxon"]["optimized vs dummy-1"]
    assert (pair["statistic"], pair["p"], pair["p_holm"], pair["n"]) == (None, None, None, 2)
    assert pair["note"] == "needs at least 3 participants"
    assert doc["experiment2"]["tests"]["scenario-2"]["friedman"]["n"] == 0  # nobody rated scenario 2
    assert doc["experiment2"]["likert"]["scenario-2"]["optimized"]["note"] == "no values"
    assert doc["experiment1"]["tlx"]["raw_tlx"] == describe([]).to_dict()


def test_all_ratings_tied_is_reported_as_such():
    people = [_finished(p, i) for i, p in enumerate("ABCD")]
    ratings = {p.participant: {"scenario-1": {src: 5 for src in PRESENTED}} for p in people}
    tests = analyse(_study(people, ratings)).to_dict()["experiment2"]["tests"]["scenario-1"]
    assert tests["friedman"] == {"statistic": None, "p": None, "n": 4, "note": "all ratings tied"}
    for pair in tests["wilcoxon"].values():
        assert (pair["statistic"], pair["p"], pair["n"], pair["n_nonzero"]) == (None, None, 4, 0)
        assert pair["note"] == "all ratings tied"
    assert tests["holm_family"] == []


def test_wilcoxon_holm_and_rank_biserial_against_scipy_and_hand_values():
    optimized, dummy = [7, 6, 7, 5, 6, 7, 4], [3, 6, 4, 5, 2, 5, 5]
    result = wilcoxon(optimized, dummy)
    reference = stats.wilcoxon(optimized, dummy)
    assert (result.statistic, result.p) == (float(reference.statistic), float(reference.pvalue))
    assert result.n == 7 and dict(result.extra)["n_nonzero"] == 5
    # differences 4, 3, 4, 2, -1 → ranks of |d| 4.5, 3, 4.5, 2, 1: r = (14 − 1) / 15
    assert result.effect_size == pytest.approx(13 / 15)
    assert rank_biserial(np.array([-1.0, -2.0])) == -1.0
    adjusted = holm({"a": result, "b": wilcoxon(dummy, optimized), "c": wilcoxon([1, 2], [2, 1])})
    p = result.p
    assert adjusted["a"].p_holm == pytest.approx(min(1.0, 2 * p))  # two computable tests in the family
    assert adjusted["c"].p_holm is None


def test_forced_steps_and_missing_ratings_lower_n():
    people = [_finished(p, i) for i, p in enumerate("ABC")]
    ratings = {
        "A": {"scenario-1": {"optimized": 7, "dummy-1": 3, "dummy-2": 2}},
        "B": {"scenario-1": {"optimized": 6, "dummy-1": 4, "dummy-2": 3}},
        "C": {"scenario-1": {"optimized": 6, "dummy-1": 5}},  # the experimenter skipped dummy-2
    }
    data = replace(_study(people, ratings), forced=(("C", "e2-scenario-1-rate"),))
    doc = analyse(data).to_dict()
    assert doc["participants"]["forced_steps"] == [{"participant": "C", "step": "e2-scenario-1-rate"}]
    e2 = doc["experiment2"]
    assert e2["likert"]["scenario-1"]["dummy-2"]["n"] == 2 and e2["likert"]["scenario-1"]["dummy-1"]["n"] == 3
    assert e2["tests"]["scenario-1"]["friedman"]["n"] == 2  # only who rated all three
    assert e2["tests"]["scenario-1"]["wilcoxon"]["optimized vs dummy-1"]["n"] == 3
    assert e2["distance_error"]["scenario-1"]["optimized"]["mean"] == pytest.approx(0.1)


def test_tlx_and_raw_tlx_are_experiment_1s_questionnaire_only():
    people = (_finished("A", 0), _finished("B", 1))
    tlx = (
        TlxAnswer("A", "e1-tlx", {k: 10.0 * (i + 1) for i, k in enumerate(TLX_SCALES)}),
        TlxAnswer("B", "e1-tlx", dict.fromkeys(TLX_SCALES, 20.0)),
        TlxAnswer("B", "free-play", dict.fromkeys(TLX_SCALES, 90.0)),  # not the study's questionnaire
    )
    data = StudyData("mem", 2, people, (), (), (), tlx, (), ())
    summary = analyse(data).to_dict()["experiment1"]["tlx"]
    assert summary["raw_tlx"]["n"] == 2 and summary["raw_tlx"]["mean"] == pytest.approx((35 + 20) / 2)
    assert summary["mental"] == describe([10.0, 20.0]).to_dict()
    assert set(summary) == {*TLX_SCALES, "raw_tlx"}


def test_the_analysis_names_the_prefteach_that_made_it_and_the_database(tmp_path):
    from app.domain.analysis.output import write_analysis
    from app.provenance import describe, provenance

    meta = {"prefteach_version": "0.0.9", "git_commit": None, "created_at_utc": "2024-01-01T00:00:00+00:00"}
    data = replace(StudyData.empty(participants=(_finished("A", 0),)), meta=meta)
    written = write_analysis(analyse(data), str(tmp_path))
    doc = json.loads(open(written.json, encoding="utf-8").read())
    assert {k: doc[k] for k in ("prefteach_version", "git_commit")} == provenance()
    assert doc["database"]["meta"] == meta
    report = open(written.report, encoding="utf-8").read()
    assert f"Analysed by {describe(provenance())}; the database was made by prefteach 0.0.9 (no git commit" in report
