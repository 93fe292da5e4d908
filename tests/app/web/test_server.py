"""The teaching server over viser's own protocol (the headless client), in-process on a free port.

What a browser does — sign in, drag the gizmo, press buttons, answer pages — and what must hold:
the session store has what the page confirmed, and bad input never breaks the server.
"""

from __future__ import annotations

import sqlite3
import time

import numpy as np
import pytest

from app import ui_labels
from app.client.exceptions import ActionRefusedError
from app.client.gizmo import drag_gizmo, release_gizmo
from app.client.headless import HeadlessClient
from app.web.server import TeachingServer
from planner import Trajectory, demonstrators, load_scenario


def _rows(server: TeachingServer, sql: str, *args) -> list[tuple]:
    with sqlite3.connect(server.db_path) as conn:
        return conn.execute(sql, args).fetchall()


def _demo() -> Trajectory:
    return demonstrators.PRESETS["far-high"].demonstrate(load_scenario("scenario-1"), np.random.default_rng(1))


@pytest.mark.slow  # a whole scenario through the page: demonstrations, learning, execution, ratings
def test_a_participant_teaches_executes_and_rates_through_the_page(server):
    with HeadlessClient(server.url, "T-flow", timeout=60, speed=2.0) as client:
        assert client.state()["step"] == "familiarisation"
        client.continue_()
        sent = client.demonstrate(_demo(), "path")
        assert sent["status"].startswith("Demonstration recorded")
        started = time.perf_counter()
        state = client.learn("path")
        assert time.perf_counter() - started < 10
        assert state["step"] == "e1-scenario-1-velocity" and len(state["history"]) == 2
        client.set_speeds(0.06, 0.3)
        state = client.learn("velocity")
        plan_id = state["plan"]["id"]  # learning planned at once: the plan is on the page
        client.execute()
        assert client.status().startswith("The robot carried out its plan")  # its tracking error: the experimenter's
        statements = client.pending_statements()
        assert len(statements) == 3
        conn = client.conn
        conn.set_value(
            conn.read(lambda m: m.find(ui_labels.LIKERT_NEXT, "Button")), True
        )  # "Next" with nothing answered
        conn.wait_for(lambda m: any("answer every statement" in text for _, text in m.notes), "the page's refusal", 30)
        assert conn.read(lambda m: len(m.modals)) == 1  # the page stays open
        assert _rows(server, "SELECT COUNT(*) FROM likert WHERE participant = ?", "T-flow") == [(0,)]
        client.rate_all({s: 6 for s in statements})
        assert "advance" in client.state()["allowed"]
    demos = _rows(server, "SELECT kind FROM demonstrations WHERE participant = ? ORDER BY id", "T-flow")
    assert demos == [("path",), ("velocity",)]
    ratings = _rows(server, "SELECT plan_id, value FROM likert WHERE participant = ?", "T-flow")
    assert sorted(ratings) == [(plan_id, 6)] * 3


def test_bad_input_is_refused_plainly_and_the_session_stays_usable(server):
    ctx = load_scenario("scenario-1")
    with HeadlessClient(server.url, "T-bad", timeout=60, speed=2.0) as client:
        client.continue_()
        # a two-point demonstration
        two = {"t": [0.0, 0.1], "x": [ctx.start.tolist(), (ctx.start + [0.0, 0.0, 0.01]).tolist()]}
        # too short or not moving, depending on how many samples the arm took: rejected either way
        with pytest.raises(ActionRefusedError, match="Demonstration rejected: "):
            client.demonstrate(two, "path")
        # a drag far outside the workspace and under the table
        wild = {"t": [0.0, 0.3, 0.6], "x": [ctx.start.tolist(), [3.0, 3.0, -1.0], [-2.0, -3.0, 2.0]]}
        with pytest.raises(ActionRefusedError, match="Demonstration rejected"):
            client.demonstrate(wild, "path")
        pose = client.conn.read(lambda m: m.world_pose(ui_labels.HANDLE_NODE)[1])
        assert np.all(np.isfinite(pose)) and pose[2] > ctx.table_height - 0.01
        # a double click on Learn learns once; the second click is refused in Status
        client.demonstrate(_demo(), "path")
        learn = client.conn.read(lambda m: m.find(ui_labels.LEARN, "Button"))
        client.conn.set_value(learn, True)
        client.conn.set_value(learn, True)
        client.conn.wait_for(lambda m: "refused" in (m.status.latest or ""), "the second click's refusal", 30)
        assert "no recorded demonstration" in client.status()
        assert client.state()["step"] == "e1-scenario-1-velocity"
    assert _rows(server, "SELECT COUNT(*) FROM demonstrations WHERE participant = ?", "T-bad") == [(1,)]


def test_a_tab_closed_mid_demonstration_loses_nothing_confirmed(server):
    url = server.url
    with HeadlessClient(url, "T-close", timeout=60) as client:
        client.continue_()
        conn = client.conn
        conn.set_value(conn.read(lambda m: m.find(ui_labels.START_DEMO, "Button")), True)
        conn.wait_for(lambda m: not m.find(ui_labels.STOP_DEMO, "Button").disabled, "recording to start", 30)
        drag_gizmo(
            conn,
            np.array([load_scenario("scenario-1").start + [0.02 * k, 0, 0.01 * k] for k in range(5)]),
            0.3,
            conn.read(lambda m: m.effective_node(ui_labels.HANDLE_NODE).owner),
            client.drag_rate_hz,
        )
    # the tab is gone mid-recording; the server drops its arm and nothing was stored
    _wait(lambda: not server.participants, 10)
    assert not server.participants
    with HeadlessClient(url, "T-close", timeout=60) as again:  # a reload resumes at the same step
        assert again.state()["step"] == "e1-scenario-1-path"
        assert again.state()["demonstrations"] == []
        with pytest.raises(ActionRefusedError):
            again.learn("path")  # the half-made demonstration did not survive as a pending one


def test_each_tab_has_its_own_arm_and_scene(server):
    url = server.url
    with HeadlessClient(url, "T-one", timeout=60) as a, HeadlessClient(url, "T-two", timeout=60) as b:
        owner_a = a.conn.read(lambda m: m.effective_node(ui_labels.HANDLE_NODE).owner)
        owner_b = b.conn.read(lambda m: m.effective_node(ui_labels.HANDLE_NODE).owner)
        assert owner_a != owner_b and "" not in (owner_a, owner_b)  # per-client nodes, not shared
        a.continue_()
        assert a.state()["step"] == "e1-scenario-1-path" and b.state()["step"] == "familiarisation"
        arms = {p.session.participant: p.arm for p in server.participants.values() if p.session is not None}
        start = load_scenario("scenario-1").start
        feel = np.array([start + [0.0, -0.01 * k, 0.01 * k] for k in range(10)])
        # feel the arm, keeping the hand on the gizmo until the arm has followed (a busy server may
        # handle the whole drag late, in one burst)
        drag_gizmo(a.connection, feel, 0.5, owner_a, a.drag_rate_hz, release=False)
        _wait(lambda: np.linalg.norm(arms["T-one"].advance(0.0).tcp - start) >= 0.03, 20)
        assert arms["T-one"].mode == "kinesthetic"  # compliant while held
        release_gizmo(a.connection, owner_a)
        _wait(lambda: arms["T-one"].mode == "hold", 10)
        moved = np.linalg.norm(arms["T-one"].advance(0.0).tcp - start)
        assert arms["T-one"].mode == "hold" and moved > 0.03  # followed the hand, stiff again on release
        assert np.linalg.norm(arms["T-two"].advance(0.0).tcp - start) < 0.005  # the other tab's arm did not move


def test_a_refused_learn_keeps_the_demonstration_for_another_try(server):
    with HeadlessClient(server.url, "T-kind", timeout=60, speed=2.0) as client:
        client.continue_()
        client.demonstrate(_demo(), "path")
        conn = client.conn
        conn.set_value(
            conn.read(lambda m: m.find(ui_labels.DEMO_KIND)), "both"
        )  # this step takes path demonstrations only
        conn.set_value(conn.read(lambda m: m.find(ui_labels.LEARN, "Button")), True)
        conn.wait_for(lambda m: "Learn refused" in (m.status.latest or ""), "the refusal", 30)
        assert "path" in client.status() and client.state()["demonstrations"] == []
        state = client.learn("path")  # the same recording, learned once the part is right
        assert state["step"] == "e1-scenario-1-velocity" and len(state["demonstrations"]) == 1


def _wait(condition, seconds: float) -> None:
    """Poll ``condition`` until it holds or ``seconds`` pass (the caller asserts what it needs)."""
    deadline = time.monotonic() + seconds
    while not condition() and time.monotonic() < deadline:
        time.sleep(0.05)
