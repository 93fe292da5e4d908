"""Study pages and scene editing over viser's protocol: NASA-TLX after a resume, live re-plan while
dragging the obstacle (in the experimenter's free play), the velocity drag."""

from __future__ import annotations

import sqlite3
import time

import numpy as np
from viser import _messages

from app import ui_labels
from app.client.headless import HeadlessClient
from app.domain.session import TeachingSession
from planner import load_scenario
from tests.app.domain.session_driver import TLX, ideal_arm, run_until


def test_a_reload_resumes_at_the_stored_step_and_the_tlx_page_submits(server):
    session = TeachingSession.open(server.db_path, "T-tlx", executor=ideal_arm)
    run_until(session, "e1-tlx", np.random.default_rng(3))  # a participant who closed the tab before the TLX
    session.close()
    with HeadlessClient(server.url, "T-tlx", timeout=60) as client:
        assert client.state()["step"] == "e1-tlx"
        state = client.submit_tlx({k: int(v) for k, v in TLX.items()})
        assert state["step"] != "e1-tlx"
    scales = list(TLX)
    with sqlite3.connect(server.db_path) as conn:
        rows = conn.execute(f"SELECT {', '.join(scales)} FROM tlx WHERE participant = 'T-tlx'").fetchall()
    assert rows == [tuple(float(int(TLX[k])) for k in scales)]


def test_a_velocity_demonstration_drags_along_the_line_only(server):
    ctx = load_scenario("scenario-1")
    with HeadlessClient(server.url, "T-vel", timeout=60, speed=2.0) as client:
        client.continue_()
        client.demonstrate({"t": [0.0, 3.0], "x": [ctx.start.tolist(), ctx.goal.tolist()]}, "path")  # sloppy but valid
        client.learn("path")
        t = np.linspace(0.0, 6.0, 61)
        s = 0.5 - 0.5 * np.cos(np.pi * t / 6.0)
        off_line = np.array([0.0, 0.0, 0.15]) * np.sin(np.pi * s)[:, None]  # the hand wanders upwards
        client.demonstrate(
            {"t": t.tolist(), "x": (ctx.start + s[:, None] * (ctx.goal - ctx.start) + off_line).tolist()}, "velocity"
        )
        state = client.learn("velocity")
        assert state["step"] == "e1-scenario-1-review"
    with sqlite3.connect(server.db_path) as conn:
        (doc,) = conn.execute(
            "SELECT trajectory_json FROM demonstrations WHERE participant = 'T-vel' AND kind = 'velocity'"
        ).fetchone()
    import json

    x = np.asarray(json.loads(doc)["x"])
    u = (ctx.goal - ctx.start) / ctx.start_goal_distance
    rel = x - ctx.start
    across = np.linalg.norm(rel - (rel @ u)[:, None] * u, axis=1)
    assert across.max() < 0.02  # stiff across the line: the recorded path stayed on it


def _sign_in_free(server, pid: str) -> HeadlessClient:
    client = HeadlessClient(server.experimenter_url, pid, timeout=60, free_play=True)  # the experimenter's tab
    client.connect()
    return client


def test_dragging_the_obstacle_replans_live_and_stores_the_scene(server):
    client = _sign_in_free(server, "T-edit")
    try:
        conn = client.conn
        plans: list[float] = []
        conn.add_listener(
            lambda msg, t: (
                plans.append(t)
                if getattr(msg, "name", "") == "/traces/plan" and isinstance(msg, _messages.LineSegmentsMessage)
                else None
            )
        )
        first = client.plan()
        conn.set_value(conn.read(lambda m: m.find(ui_labels.EDIT_SCENE)), True)
        gizmo = conn.wait_for(lambda m: m.effective_node("/edit/obstacle"), "the obstacle gizmo")
        ctx = load_scenario("scenario-1")
        before = len(plans)
        conn.send(_messages.TransformControlsDragStartMessage("/edit/obstacle", owner=gizmo.owner))
        for k in range(1, 31):  # 1.5 s at the browser's 20 Hz, 12 cm toward the robot
            time.sleep(0.05)
            position = ctx.obstacle_center + np.array([-0.004 * k, 0.0, 0.0])
            conn.send(
                _messages.TransformControlsUpdateMessage(
                    "/edit/obstacle", (1.0, 0.0, 0.0, 0.0), tuple(position), owner=gizmo.owner
                )
            )
        conn.send(_messages.TransformControlsDragEndMessage("/edit/obstacle", owner=gizmo.owner))
        conn.wait_for(
            lambda m: (
                abs((m.state or {}).get("context", {}).get("obstacle", {}).get("center", [0])[0] - position[0]) < 1e-6
            ),
            "the edited scene in the session",
            30,
        )
        previews = len(plans) - before
        assert previews >= 3  # re-planned live while the obstacle moved (how often: the bench's preview rate)
        plan = client.conn.wait_for(
            lambda m: (
                ((m.state or {}).get("plan") or {}).get("id") not in (None, first["id"]) and (m.state or {})["plan"]
            ),
            "a stored plan of the new scene",
            30,
        )
        x = np.asarray(plan["trajectory"]["x"])
        assert np.linalg.norm(x - position, axis=1).min() > ctx.obstacle_radius  # clears the moved obstacle
    finally:
        client.close()
