"""Durability and isolation with real processes: SIGKILL mid-study, concurrent participants."""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from app.domain.exceptions import ConcurrentUpdateError, InvalidSessionInputError, UnknownTrajectoryError
from app.domain.session import TeachingSession
from tests.app.domain.session_driver import confirmed, ideal_arm, run_until

ROOT = Path(__file__).resolve().parents[3]


class Child:
    """A driver process acting for one participant; its confirmed states arrive as JSON lines."""

    def __init__(self, db: str, participant: str, seed: int, *args: str) -> None:
        cmd = [sys.executable, "-m", "tests.app.domain.session_driver", db, participant, str(seed), *args]
        self.proc = subprocess.Popen(cmd, cwd=ROOT, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        self.lines: list[dict] = []
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            self.lines.append(json.loads(line))

    def wait_lines(self, n: int, timeout: float = 60.0) -> None:
        end = time.monotonic() + timeout
        while len(self.lines) < n and self.proc.poll() is None and time.monotonic() < end:
            time.sleep(0.01)

    def go(self) -> None:
        self.proc.stdin.write("\n")
        self.proc.stdin.flush()

    def kill(self) -> None:
        if self.proc.poll() is None:
            os.kill(self.proc.pid, signal.SIGKILL)
        self.proc.wait()
        self._reader.join(5)

    def finish(self, timeout: float = 120.0) -> int:
        rc = self.proc.wait(timeout)
        self._reader.join(5)
        return rc


def _check_nothing_lost(db: str, participant: str, last: dict, strict: bool) -> dict:
    session = TeachingSession.open(db, participant, executor=ideal_arm)
    now = confirmed(session)
    session.close()
    assert set(last["demonstrations"]) <= set(now["demonstrations"])
    assert set(last["history"]) <= set(now["history"])
    assert now["revision"] >= last["revision"]
    if strict or now["revision"] == last["revision"]:
        assert now == {k: last[k] for k in now}  # same step, same weights, same everything
    return now


@pytest.mark.slow  # kills and restarts driver processes
def test_sigkill_at_any_point_loses_nothing_confirmed_and_resumes(tmp_path):
    db, rng, target = str(tmp_path / "study.db"), random.Random(7), "done"
    confirmations = 0
    for kill in range(6):
        idle = kill % 2 == 0  # alternate: killed while idle after a confirmation, or mid-action
        child = Child(db, "P1", kill, *(["--pause"] if idle else []), "--until", target)
        child.wait_lines(1)
        if idle:
            for _ in range(rng.randint(2, 6)):
                n = len(child.lines)
                child.go()
                child.wait_lines(n + 1)
        else:  # a few actions, then a kill that lands anywhere in the next one (mid-commit too)
            child.wait_lines(1 + rng.randint(2, 6))
            time.sleep(rng.uniform(0.0, 0.03))
        child.kill()
        if child.lines:  # a child killed during start-up confirmed nothing
            confirmations += len(child.lines) - 1
            _check_nothing_lost(db, "P1", child.lines[-1], strict=idle)
    assert confirmations >= 10 and child.lines[-1]["step"] != target
    final = Child(db, "P1", 99, "--until", target)  # resumes where the last one died and finishes
    assert final.finish() == 0 and final.lines[-1]["step"] == target
    _check_nothing_lost(db, "P1", final.lines[-1], strict=True)


@pytest.mark.slow  # two driver processes through the study
def test_two_participants_in_two_processes_never_see_each_other(tmp_path):
    db = str(tmp_path / "study.db")
    children = {p: Child(db, p, seed, "--until", "e2-scenario-1-ground-truth") for seed, p in enumerate(("A", "B"))}
    assert all(c.finish() == 0 for c in children.values())
    _assert_isolated(db, ("A", "B"))


def test_two_participants_in_two_threads_never_see_each_other(tmp_path):
    db = str(tmp_path / "study.db")
    sessions = {p: TeachingSession.open(db, p, executor=ideal_arm) for p in ("C", "D")}
    errors: list[BaseException] = []

    def drive(p: str, seed: int) -> None:
        try:
            run_until(sessions[p], "e1-tlx", np.random.default_rng(seed))
        except BaseException as exc:  # surfaced below: a thread's failure must fail the test
            errors.append(exc)

    threads = [threading.Thread(target=drive, args=(p, i)) for i, p in enumerate(sessions)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(120)
    assert not errors
    _assert_isolated(db, ("C", "D"))
    c, d = sessions["C"], sessions["D"]
    d_plan = d._store.rows("SELECT id FROM plans WHERE participant = 'D'")[-1]["id"]
    free = TeachingSession.open(db, "F", mode="free", executor=ideal_arm)  # free play may rate any own plan
    free.plan()
    with pytest.raises(UnknownTrajectoryError, match="no trajectory"):
        free.rate(d_plan, "The robot accomplished the task well", 5)
    d_demo = d.state()["demonstrations"][0]["id"]
    with pytest.raises(InvalidSessionInputError, match="no demonstration"):
        c.demonstration(d_demo)


def test_two_windows_on_one_participant_detect_each_other(tmp_path):
    db = str(tmp_path / "study.db")
    slow_started, other_done = threading.Event(), threading.Event()

    def slow_arm(context, trajectory):  # the first window's arm is still moving when the second one acts
        slow_started.set()
        other_done.wait(10)
        return ideal_arm(context, trajectory)

    first = TeachingSession.open(db, "E", executor=slow_arm)
    run_until(first, "e1-scenario-1-review", np.random.default_rng(5))
    first.plan()
    second = TeachingSession.open(db, "E", executor=ideal_arm)
    outcome: list[BaseException] = []
    t = threading.Thread(target=lambda: _capture(first.execute, outcome))
    t.start()
    assert slow_started.wait(10)
    second.execute()
    other_done.set()
    t.join(10)
    assert len(outcome) == 1 and isinstance(outcome[0], ConcurrentUpdateError)
    assert len(first._store.rows("SELECT id FROM executions WHERE participant = 'E'")) == 1
    assert first.state()["executed"]  # still usable: the state shows the other window's execution


def _capture(call, out: list) -> None:
    try:
        call()
    except BaseException as exc:
        out.append(exc)


def _assert_isolated(db: str, participants: tuple[str, ...]) -> None:
    """Each participant's state lists exactly their own rows, and every row's links stay inside."""
    for p in participants:
        s = TeachingSession.open(db, p, executor=ideal_arm)
        st = s.state()
        own = {
            t: {r["id"] for r in s._store.rows(f"SELECT id FROM {t} WHERE participant = ?", (p,))}
            for t in ("demonstrations", "weights", "plans")
        }
        assert {d["id"] for d in st["demonstrations"]} == own["demonstrations"] and own["demonstrations"]
        assert {h["id"] for h in st["history"]} == own["weights"]
        linked = s._store.rows(
            "SELECT plan_id FROM likert WHERE participant = ? UNION "
            "SELECT plan_id FROM executions WHERE participant = ?",
            (p, p),
        )
        assert {r["plan_id"] for r in linked} <= own["plans"]
        wlinks = s._store.rows("SELECT weights_id FROM plans WHERE participant = ?", (p,))
        assert {r["weights_id"] for r in wlinks} <= own["weights"]
        s.close()


def test_state_answers_while_the_arm_is_running(tmp_path):
    running, release = threading.Event(), threading.Event()

    def real_time_arm(context, trajectory):  # as the browser's arm: seconds of real-time playback
        running.set()
        release.wait(10)
        return ideal_arm(context, trajectory)

    s = TeachingSession.open(str(tmp_path / "study.db"), "G", executor=real_time_arm)
    run_until(s, "e1-scenario-1-review", np.random.default_rng(8))
    s.plan()
    t = threading.Thread(target=s.execute)
    t.start()
    assert running.wait(10)
    t0 = time.perf_counter()
    assert s.state()["executed"] is False  # answered at once, not after the run
    assert time.perf_counter() - t0 < 2.0
    release.set()
    t.join(10)
    assert s.state()["executed"] is True
