"""A push on the moving arm in free play, over the app's own protocol: stored, followed by the plan, and said."""

from __future__ import annotations

import json
import sqlite3

import numpy as np
import pytest

from app.client.headless import HeadlessClient
from app.client.script import parse_script, run_step
from planner import Trajectory, Weights, load_scenario, plan


@pytest.fixture(scope="module")
def link(server):
    """The experimenter link: only its tab may choose free play."""
    return server.experimenter_url


def test_a_push_up_during_execute_is_stored_raises_the_plan_and_is_said(link, server):
    (step,) = parse_script([{"push": {"at_s": 2.0, "duration_s": 0.6, "force_n": [0.0, 0.0, 15.0]}}])
    with HeadlessClient(link, "hc-pushes", timeout=60, free_play=True) as client:
        before = client.plan()
        weights0 = client.state()["weights"]
        result = run_step(client, step)
        state = client.state()
        with sqlite3.connect(server.db_path) as db:
            rows = db.execute(
                "SELECT understood_json, undone, plan_after_id, time_in_motion_s FROM pushes WHERE participant = ?",
                ("hc-pushes",),
            ).fetchall()
        assert len(rows) == 1, rows  # one push, stored
        understood, undone, plan_after, motion_s = json.loads(rows[0][0]), rows[0][1], rows[0][2], rows[0][3]
        assert understood.get("path") == "higher" and undone == 0 and 1.8 < motion_s < 3.0
        assert state["plan"]["id"] == plan_after != before["id"]  # the page shows the plan the push made
        assert result["noted"].startswith("Noted: higher") and result["pushes"] == 1
        assert "Noted: higher" in client.status()  # what the page said when the run ended
        # the way the push implies: the weights it taught plan a higher motion in the same scene
        context = load_scenario("scenario-1")
        heights = [plan(context, Weights.from_dict(w)).trajectory.x[:, 2].mean() for w in (weights0, state["weights"])]
        assert heights[1] > heights[0], heights
        # the re-plan started where the arm was: at the push's end, on the old plan's way, not at the start
        start = Trajectory.from_dict(state["plan"]["trajectory"]).x[0]
        assert np.linalg.norm(start - context.start) > 0.05
        undone = client.undo_push()
        assert undone["pushes"]["count"] == 0 and undone["weights"] == weights0  # the weights return
        with sqlite3.connect(server.db_path) as db:
            assert db.execute("SELECT undone FROM pushes WHERE participant = 'hc-pushes'").fetchall() == [(1,)]
