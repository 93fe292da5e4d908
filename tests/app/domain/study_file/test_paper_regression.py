"""The paper's study file yields today's protocol: the fixture was written from the protocol before
its constants became studies/paper.toml, so any drift in ids, titles, kinds, order, instructions,
statements or counterbalancing fails here."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from app.domain import protocol as P
from app.web import wording

EXPECTED = json.loads((Path(__file__).parent / "paper_protocol.json").read_text(encoding="utf-8"))


def _step_doc(step: P.Step) -> dict[str, Any]:
    state = {"mode": "study", "step": step.id, "step_kind": step.kind, "experiment": step.experiment}
    state["scenario"] = step.scenario
    return {
        "id": step.id,
        "title": wording.step_title(state),
        "kind": step.kind,
        "experiment": step.experiment,
        "scenario": step.scenario,
        "instructions": step.instructions,
        "wording": wording.instructions(state),
        "statements": list(P.statements(step)),
        "demo_kinds": list(P.demo_kinds(step)),
        "purpose": P.demo_purpose(step),
    }


def test_the_step_list_is_todays() -> None:
    assert [_step_doc(s) for s in P.STUDY_STEPS] == EXPECTED["steps"]


def test_counterbalancing_of_the_first_six_participants_is_todays() -> None:
    for who in EXPECTED["participants"]:
        n = who["number"]
        assert P.training_scenario(n) == who["training_scenario"], who["id"]
        assert {s: list(P.presentation_order(n, s)) for s in P.SCENARIOS} == who["presentation"], who["id"]


def test_the_protocols_numbers_are_todays() -> None:
    assert P.GROUND_TRUTH_PER_SCENARIO == EXPECTED["ground_truth_per_scenario"]
    assert P.REVIEW_TIME_LIMIT_S == EXPECTED["review_time_limit_s"]
    assert P.DUMMY_SOURCES == EXPECTED["dummy_sources"]
    assert list(P.TLX_SCALES) == EXPECTED["tlx_scales"]
