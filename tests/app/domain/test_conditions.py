"""Each participant's condition and order: balanced by sign-in order from the database's study,
stored at sign-in, listed for the experimenter, and the condition's learner is the one learned with."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import planner
from app.domain.roster import create_ids, list_participants
from app.domain.session import TeachingSession
from app.domain.store import Store
from planner import Context, Weights
from tests.app.domain.session_driver import FREE, run_until

ROOT = Path(__file__).resolve().parents[3]
PAPER = (ROOT / "studies" / "paper.toml").read_text(encoding="utf-8")
WITHIN = """
title = "Three ways"
[scenes]
home = { builtin = "scenario-1" }
[conditions.a]
[conditions.b]
[conditions.c]
[design]
kind = "within"
[[parts]]
kind = "teaching"
id = "{condition}-{scene}-{mode}"
scenes = ["home"]
"""


def _db(tmp_path: Path, text: str, name: str = "s.sqlite") -> str:
    path = str(tmp_path / name)
    Store.open(path, study=(f"{name}.toml", text)).close()
    return path


def _stored(db: str) -> dict[str, tuple[str | None, str | None]]:
    store = Store.open(db)
    try:
        rows = store.rows("SELECT participant, condition, condition_order FROM participants ORDER BY number")
        return {r["participant"]: (r["condition"], r["condition_order"]) for r in rows}
    finally:
        store.close()


def test_between_subjects_conditions_follow_sign_in_order_and_free_play_does_not_count(tmp_path: Path) -> None:
    db = _db(tmp_path, (ROOT / "studies" / "between-example.toml").read_text(encoding="utf-8"))
    store = Store.open(db)
    create_ids(store, 1, prefix="D")  # created in the dashboard: balanced by its sign-in, as any other
    for pid, mode in (("X", "study"), ("free", "free"), ("Y", "study"), ("D01", "study"), ("Z", "study")):
        TeachingSession.open(db, pid, mode=mode).close()
    assert _stored(db) == {
        "X": ("path-only", "path-only"),
        "free": (None, None),
        "Y": ("path-and-speed", "path-and-speed"),
        "D01": ("path-only", "path-only"),
        "Z": ("path-and-speed", "path-and-speed"),
    }
    listed = {s.participant: s for s in list_participants(store)}
    assert (listed["Y"].condition, listed["Y"].order) == ("path-and-speed", "path-and-speed")
    assert listed["free"].condition is None
    store.close()


def test_within_subjects_orders_are_the_latin_square_rows_in_sign_in_order(tmp_path: Path) -> None:
    db = _db(tmp_path, WITHIN)
    for n in range(7):
        TeachingSession.open(db, f"W{n}").close()
    orders = [order for condition, order in _stored(db).values() if condition is None]
    assert orders == ["a,b,c", "b,c,a", "c,a,b", "c,b,a", "a,c,b", "b,a,c", "a,b,c"]  # every order once, then again


def test_the_papers_participants_meet_its_one_condition(tmp_path: Path) -> None:
    db = str(tmp_path / "paper.sqlite")
    TeachingSession.open(db, "P01").close()
    assert _stored(db) == {"P01": ("paper", "paper")}


def test_a_step_learns_with_its_conditions_learner(tmp_path: Path) -> None:
    # the paper's steps, with its condition naming the paper's learner instead of the default
    text = PAPER.replace("[conditions.paper]\n", '[conditions.paper]\nlearner = "paper"\n')
    assert text != PAPER and planner.learning.DEFAULT_LEARNER != "paper"
    learned = {}
    for name, study, learner in (
        ("default", PAPER, planner.learning.DEFAULT_LEARNER),
        ("paper-learner", text, "paper"),
    ):
        db = _db(tmp_path, study, f"{name}.sqlite")
        session = TeachingSession.open(db, "L")
        run_until(session, "e1-scenario-1-path", np.random.default_rng(0))
        context = Context.from_dict(session.state()["context"])
        demo = FREE.demonstrate(context, np.random.default_rng(1))
        session.add_demonstration(demo.to_dict(), "path")
        learned[name] = session.state()["weights"]
        expected = planner.learn(context, demo, Weights.default(), part="path", learner=learner)
        assert learned[name] == expected.to_dict()
        session.close()
    assert learned["default"] != learned["paper-learner"]
