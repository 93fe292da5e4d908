"""The refusal wording is a contract: every refusal the server writes, the client recognises."""

from __future__ import annotations

import asyncio
import threading
from pathlib import Path
from types import SimpleNamespace

import pytest

from app import ui_labels
from app.exceptions import AppError
from app.web.actions import Actions
from app.web.gui.study_pages import LikertPage, SignInPage
from app.web.tab import ParticipantTab
from planner import load_scenario

APP = Path(__file__).resolve().parents[3] / "app"


class _Panel:
    def __init__(self) -> None:
        self.status: list[str] = []

    def busy(self, on: bool) -> None:
        pass

    def set_status(self, text: str) -> None:
        self.status.append(text)


def _participant() -> ParticipantTab:
    """A ParticipantTab's action plumbing without a browser: status and notifications are recorded."""
    p = ParticipantTab.__new__(ParticipantTab)
    p.closed, p.panel, p.notes, p.state = threading.Event(), _Panel(), [], {}
    p.session = SimpleNamespace(participant="P01")  # the tab names its participant in every log record
    p.refresh = lambda: None
    p.notify = lambda text, error=False: p.notes.append((text, error))
    return p


def _status_of(action) -> str:
    p = _participant()
    p._run(action)
    return p.panel.status[-1]


def _learn_refused() -> str:
    raise AppError("the protocol step takes a velocity demonstration")


def _plan_bug() -> str:
    raise KeyError("weights")


def _rejecting_demo() -> str:
    """Actions.stop_demo on a demonstration the planner refuses (two samples, no motion)."""
    p = _participant()
    ctx = load_scenario("scenario-1")
    doc = {"t": [0.0, 0.1], "x": [list(ctx.start), list(ctx.start)]}
    p.context = ctx
    p.arm = SimpleNamespace(recording=True, stop_recording=lambda: doc, hold=lambda: None)
    p.traces = SimpleNamespace(show_trace=lambda which, pts: None)
    return Actions(p).stop_demo()


@pytest.mark.parametrize(
    "produce",
    [
        lambda: _status_of(_learn_refused),
        lambda: _status_of(_plan_bug),
        _rejecting_demo,
    ],
    ids=["expected-error", "unexpected-error", "demonstration-rejected"],
)
def test_every_status_refusal_the_server_writes_is_recognised(produce):
    text = produce()
    assert ui_labels.is_refusal(text), text
    assert ui_labels.refusal_reason(text) == text  # a status line has nothing to strip


def test_page_refusals_are_recognised_and_keep_their_reason():
    sign_in = SignInPage.__new__(SignInPage)
    sign_in.message = SimpleNamespace(content="")
    sign_in.refuse("participant_id: may hold letters, digits, '-' and '_' only")
    assert ui_labels.is_refusal(sign_in.message.content)
    assert (
        ui_labels.refusal_reason(sign_in.message.content)
        == "participant_id: may hold letters, digits, '-' and '_' only"
    )

    likert = LikertPage.__new__(LikertPage)
    likert.statements, likert.answers, likert.message = ["A", "B"], {"A": 3}, SimpleNamespace(content="")
    likert.on_next = lambda answers: pytest.fail("an incomplete page must not be handed on")
    asyncio.run(likert._next(None))
    assert ui_labels.is_refusal(likert.message.content)
    assert "answer every statement" in ui_labels.refusal_reason(likert.message.content)


@pytest.mark.parametrize(
    "text",
    [
        "Signed in as P01.",
        "Step 1 of 13 done. Now step 2 of 13: Experiment 1 · scenario 1 of 3 · show the path you like.",
        "Demonstration discarded. Press Start demonstration to record a new one.",
        "Demonstration recorded (4.2 s).",
        "Learned from your path demonstration. The robot's new plan is shown.",
        "Scene switched to scenario-2.",
        "The robot carried out its plan at 2× speed; it touched the obstacle.",
        "The experimenter moved you on.",
        "Ready.",
    ],
)
def test_outcomes_that_are_not_refusals_are_not_taken_for_one(text):
    assert not ui_labels.is_refusal(text)


def test_the_wording_is_written_nowhere_but_in_ui_labels():
    # a second copy of the wording would let the server drift from what the client recognises
    offenders = [
        str(path.relative_to(APP))
        for path in APP.rglob("*.py")
        if path.name != "ui_labels.py"
        for literal in (ui_labels._REFUSED, ui_labels._FAILED, ui_labels._REJECTED.strip())
        if literal in path.read_text()
    ]
    assert offenders == []


def test_an_unexpected_error_is_named_and_promises_the_data_is_safe():
    p = _participant()
    p._run(_plan_bug)
    status = p.panel.status[-1]
    assert status.startswith("Plan bug failed unexpectedly (KeyError") and "data so far is safe" in status
    assert p.notes == [(status, True)]
