"""End to end: the real ``prefteach serve`` as a subprocess, driven by headless participants.

Two participants take experiment 1 and experiment 2 at once, then the exported CSVs must hold,
row by row, what the clients had confirmed; and a server killed with SIGKILL mid-study (once
between actions, once mid-demonstration) comes back on the same database with the participant at
the same protocol step, and the driver reconnects by itself and goes on. Demonstrations play
5× faster than their timestamps (path shape is what these tests check, not speed).
"""

from __future__ import annotations

import csv
import socket
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

from app import ui_labels
from app.client.exceptions import ConnectionLostError
from app.client.headless import HeadlessClient
from app.client.pilot import ParticipantRun, StudyDriver, simulate_participant
from app.client.server_process import ServerProcess
from planner.synthetic.demonstrators import PRESETS

pytestmark = pytest.mark.e2e
SPEED = 5.0


def _export(db: Path, out: Path) -> dict[str, list[dict[str, str]]]:
    done = subprocess.run(
        [sys.executable, "-m", "app.cli.main", "export", "--db", str(db), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    tables = {}
    for path in out.glob("*.csv"):
        with path.open(newline="") as fh:
            tables[path.stem] = list(csv.DictReader(fh))
    return tables


def _of(rows: list[dict[str, str]], participant: str) -> list[dict[str, str]]:
    return [r for r in rows if r["participant"] == participant]


def test_two_participants_take_both_experiments_and_the_export_matches(tmp_path):
    db = tmp_path / "study.sqlite"
    runs: dict[str, ParticipantRun] = {}
    with ServerProcess(str(db)) as server:

        def take(pid: str, preset: str, seed: int, corrections: int) -> None:
            runs[pid] = simulate_participant(
                server.url, pid, preset, seed, speed=SPEED, max_corrections=corrections, execution_speed=4
            )

        threads = [
            threading.Thread(target=take, args=("e2e-A", "close-low", 1, 1)),
            threading.Thread(target=take, args=("e2e-B", "far-high", 2, 0)),
        ]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
    for pid, run in runs.items():
        assert run.error is None and run.final_step == "done", f"{pid}: {run.to_dict()}"

    tables = _export(db, tmp_path / "export")
    assert {(r["participant"], r["step"], r["finished"]) for r in tables["participants"]} == {
        ("e2e-A", "done", "1"),
        ("e2e-B", "done", "1"),
    }
    for pid, run in runs.items():
        demos = [r for r in _of(tables["demonstrations"], pid) if r.get("purpose") != "ground_truth_mean"]
        assert [r["kind"] for r in demos] == run.demos  # every confirmed demonstration, in order
        likert = _of(tables["likert"], pid)
        assert [(r["step"], int(r["plan_id"]), r["statement"], int(r["value"])) for r in likert] == [
            (x["step"], x["plan_id"], x["statement"], x["value"]) for x in run.ratings
        ]
        plans = {int(r["id"]): r for r in _of(tables["plans"], pid)}
        for row in likert:  # every rating is of a plan this participant was shown and had executed
            assert int(plans[int(row["plan_id"])]["executions"]) >= 1
        for scenario in ("scenario-1", "scenario-2", "scenario-3"):  # experiment 2: each trajectory once
            shown = sorted(r["plan_source"] for r in likert if r["step"] == f"e2-{scenario}-rate")
            assert shown == ["dummy-1", "dummy-2", "optimized"], (pid, scenario, shown)
        (tlx,) = _of(tables["tlx"], pid)
        assert {k: int(float(tlx[k])) for k in run.tlx} == run.tlx
        assert float(tlx["raw_tlx"]) == pytest.approx(sum(run.tlx.values()) / 6)
    # experiment 1 asks three statements per reviewed trajectory, experiment 2 one per shown trajectory
    assert sum(1 for x in runs["e2e-A"].ratings if x["step"].startswith("e2-")) == 9


def _recording(m) -> bool:
    stop = m.candidates(ui_labels.STOP_DEMO, "Button")
    return bool(stop) and not stop[0].disabled


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_server_killed_mid_study_resumes_at_the_same_step(tmp_path):
    db = str(tmp_path / "study.sqlite")
    port = _free_port()
    server = ServerProcess(db, port).start()
    try:
        client = HeadlessClient(server.url, "fault-1", speed=SPEED, timeout=60)
        client.connect()
        run = ParticipantRun("fault-1", "slow-near")
        driver = StudyDriver(client, PRESETS["slow-near"], np.random.default_rng(3), run, max_corrections=0)
        driver.run_to("e1-scenario-1-velocity")  # the path demonstration is confirmed and learned
        before = client.state()
        server.kill()
        with pytest.raises(ConnectionLostError):
            client.conn.wait_for(lambda m: False, "the dead server", 10)
        server = ServerProcess(db, port).start()
        assert server.port == port
        after = client.reconnect(within=60)
        for key in ("step", "revision", "weights", "demonstrations", "scenario"):
            assert after[key] == before[key], key

        # killed again while the driver is half-way through a demonstration: it reconnects by itself
        driving = threading.Thread(target=driver.run_to, args=("e1-scenario-1-review",))
        driving.start()
        client.conn.wait_for(lambda m: _recording(m), "the velocity demonstration to be recording", 30)
        server.kill()
        server = ServerProcess(db, port).start()
        driving.join(120)
        assert not driving.is_alive()
        assert run.resumes == [
            {
                "before": {"step": "e1-scenario-1-velocity", "revision": before["revision"], "demonstrations": 1},
                "after": {"step": "e1-scenario-1-velocity", "revision": before["revision"], "demonstrations": 1},
            }
        ]
        final = client.state()
        assert final["step"] == "e1-scenario-1-review"
        assert [d["kind"] for d in final["demonstrations"]] == [
            "path",
            "velocity",
        ]  # the interrupted one was redone once
        client.close()
    finally:
        server.stop()
