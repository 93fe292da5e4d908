"""A within-subject study file other than the paper's, run through a real ``prefteach serve --study``
by two pilot participants: each meets both conditions in their Latin-square order, and the exported
rows carry the condition of their step."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import pytest

from app.client.server_process import ServerProcess

pytestmark = [pytest.mark.e2e, pytest.mark.slow]

# the paper's learner against the projected one: teach in scenario 1, review in scenario 2, TLX, per condition
STUDY = """
title = "Two learners, served"
scenes = { scenario-1 = { builtin = "scenario-1" }, scenario-2 = { builtin = "scenario-2" } }
conditions = { paper = { learner = "paper" }, projected = { learner = "projected" } }
design = { kind = "within" }
items = { liked = { statement = "I liked how the robot moved" } }
parts = [
    { kind = "familiarisation", id = "familiarisation" },
    { kind = "teaching", id = "{condition}-{scene}-{mode}", group = "e1", scenes = ["scenario-1"], modes = ["path"] },
    { kind = "generalisation", id = "{condition}-review", group = "e1", scenes = ["scenario-2"], items = ["liked"] },
    { kind = "tlx", id = "{condition}-tlx", group = "e1" },
]
"""


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "app.cli.main", *args], capture_output=True, text=True, timeout=900)


def _csv(path: Path) -> list[dict[str, str]]:
    with path.open(newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def test_two_pilots_meet_both_conditions_in_their_order(tmp_path: Path) -> None:
    study, db, out = tmp_path / "two.toml", tmp_path / "two.sqlite", tmp_path / "csv"
    study.write_text(STUDY, encoding="utf-8")
    with ServerProcess(str(db), extra=("--study", str(study))) as server:
        pilot = _cli("pilot", "--url", server.url, "--participants", "2", "--speed", "10", "--execution-speed", "4")
        assert pilot.returncode == 0, pilot.stderr[-3000:]
    exported = _cli("export", "--db", str(db), "--out", str(out))
    assert exported.returncode == 0, exported.stderr
    people = {r["participant"]: r for r in _csv(out / "participants.csv")}
    assert sorted(r["order"] for r in people.values()) == ["paper,projected", "projected,paper"]
    assert all(r["condition"] == "" and r["step"] == "done" for r in people.values())
    for pid, person in people.items():
        order = person["order"].split(",")
        started = [
            e["step"] for e in _csv(out / "events.csv") if e["participant"] == pid and e["kind"] == "step_started"
        ]
        met = [s.split("-")[0] for s in started if s.split("-")[0] in order]
        assert met == [order[0]] * 3 + [order[1]] * 3, started  # teaching, review, TLX in one, then the other
        for table in ("likert", "tlx"):
            rows = [r for r in _csv(out / f"{table}.csv") if r["participant"] == pid]
            assert {r["condition"] for r in rows} == set(order), table
            assert all(r["step"].startswith(r["condition"] + "-") for r in rows), table
