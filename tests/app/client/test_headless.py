"""HeadlessClient against the real teaching app, served in-process on a free port."""

from __future__ import annotations

import json

import numpy as np
import pytest

from app.cli.main import main
from app.client.exceptions import ActionRefusedError
from app.client.headless import HeadlessClient
from planner import load_scenario
from planner.synthetic.demonstrators import PRESETS


@pytest.fixture(scope="module")
def url(server):
    return server.url


@pytest.fixture(scope="module")
def link(server):
    """The experimenter link: only its tab may choose free play."""
    return server.experimenter_url


def _demo(rng_seed: int = 0) -> dict:
    return PRESETS["close-low"].demonstrate(load_scenario("scenario-1"), np.random.default_rng(rng_seed)).to_dict()


def test_a_refused_sign_in_reports_the_pages_reason(url):
    with pytest.raises(ActionRefusedError, match="participant: must be"):
        HeadlessClient(url, "not an id!", timeout=20).connect()


def test_out_of_order_actions_are_refused_naming_the_step_and_the_session_goes_on(url):
    with HeadlessClient(url, "hc-order", timeout=30, speed=4) as client:
        assert client.continue_()["step"] == "e1-scenario-1-path"
        with pytest.raises(ActionRefusedError, match="e1-scenario-1-path") as info:
            client.plan()
        assert "allowed now: demonstrate" in str(info.value)
        with pytest.raises(ActionRefusedError, match="disabled at step 'e1-scenario-1-path'"):
            client.set_scenario("scenario-2")  # the protocol fixes the scene here
        short = {"t": [0.0, 0.5, 1.0], "x": [[0.45, 0.5, 0.1], [0.45, 0.45, 0.12], [0.45, 0.4, 0.14]]}
        with pytest.raises(ActionRefusedError, match="Demonstration rejected"):
            client.demonstrate(short, "path")
        assert client.state()["demonstrations"] == []  # nothing half-written
        client.demonstrate(_demo(), "path")
        state = client.learn("path")
        assert state["step"] == "e1-scenario-1-velocity" and len(state["demonstrations"]) == 1
        assert state["demonstrations"][0]["kind"] == "path"


def test_reconnecting_resumes_the_same_participant(url):
    with HeadlessClient(url, "hc-resume", timeout=30) as client:
        client.continue_()
        before = client.state()
        after = client.reconnect()
        assert (after["participant"], after["step"], after["revision"]) == (
            "hc-resume",
            before["step"],
            before["revision"],
        )


def test_cli_script_prints_each_step_and_names_the_failing_one(url, tmp_path, capsys):
    script = tmp_path / "script.json"
    script.write_text(
        json.dumps(
            [{"continue": True}, {"demonstrate": "path", "trajectory": _demo(1)}, {"learn": "path"}, {"plan": True}]
        )
    )
    with pytest.raises(SystemExit) as info:
        main(["client", "--url", url, "--participant", "hc-cli", "--script", str(script), "--json", "--speed", "4"])
    assert info.value.code == 2
    out, err = capsys.readouterr()
    doc = json.loads(out)
    assert [(s["step"], s["kind"], s["ok"]) for s in doc["steps"]] == [
        (1, "continue", True),
        (2, "demonstrate", True),
        (3, "learn", True),
        (4, "plan", False),
    ]
    assert doc["final_step"] == "e1-scenario-1-velocity"
    assert "step 4 (plan) failed" in err.strip().splitlines()[-1]


@pytest.mark.slow  # several simulated participants through the study on a running server
def test_pilot_runs_concurrent_participants_and_reports_what_was_stored(url, capsys):
    code = main(
        [
            "pilot",
            "--url",
            url,
            "--participants",
            "2",
            "--seed",
            "5",
            "--speed",
            "4",
            "--until",
            "e1-scenario-1-velocity",
            "--json",
        ]
    )
    report = json.loads(capsys.readouterr().out)
    assert code == 0 and report["errors"] == [] and report["completed"] == 2
    assert {p["final_step"] for p in report["participants"]} == {"e1-scenario-1-velocity"}
    assert len({p["preset"] for p in report["participants"]}) == 2  # different preferences
    assert [p["stored"]["demonstrations"] for p in report["participants"]] == [1, 1]
    assert report["timings"]["demonstrate"]["n"] == 2


def test_free_play_sign_in_and_scenario_choice(link):
    with HeadlessClient(link, "hc-free", timeout=30, free_play=True) as client:
        assert client.state()["mode"] == "free"
        state = client.set_scenario("scenario-2")
        assert state["scenario"] == "scenario-2" and state["context"] == load_scenario("scenario-2").to_dict()
        assert client.set_scenario("scenario-2")["revision"] == state["revision"]  # choosing it again changes nothing


def test_execution_speed_choice_shows_in_its_label_and_an_unoffered_one_is_refused(link):
    from app import ui_labels

    with HeadlessClient(link, "hc-speed", timeout=30, free_play=True) as client:
        client.set_execution_speed(4)
        labels = client.conn.read(lambda m: [e.label for e in m.gui.values() if e.kind == "ButtonGroup"])
        assert ui_labels.execution_speed_label("4×") in labels
        with pytest.raises(ActionRefusedError, match="the app offers 1×, 2×, 4×"):
            client.set_execution_speed(3)


def test_the_carried_object_drawn_is_the_planners_box_at_the_tcp(link):
    from app import ui_labels
    from planner import TOOL

    part = next(p for p in TOOL.parts if p.name == "object")
    with HeadlessClient(link, "hc-carried", timeout=30, free_play=True) as client:
        node = client.conn.read(lambda m: m.effective_node(ui_labels.CARRIED_NODE))
        assert tuple(node.props["dimensions"]) == pytest.approx(tuple(2 * h for h in part.half))

        def posed(m):  # the first arm tick places both (a loaded machine may not have run it yet)
            box, hand = m.world_pose(ui_labels.CARRIED_NODE)[1], m.world_pose(ui_labels.HANDLE_NODE)[1]
            return hand[0] > 0.1 and np.linalg.norm(box[:2] - hand[:2]) < 1e-6

        client.conn.wait_for(posed, "the carried object under the hand", 30)
        tcp = client.conn.read(lambda m: m.world_pose(ui_labels.HANDLE_NODE)[1])
        bottom = client.conn.read(lambda m: m.world_pose(ui_labels.CARRIED_NODE)[1])[2] - part.half[2]
        assert bottom == pytest.approx(tcp[2] - TOOL.depth, abs=1e-3)  # the tool's lowest point, as planned


def test_a_scenario_change_aims_that_tabs_camera_at_the_new_task_only(link):
    from app.web.scene.task_scene import camera_pose

    def aimed_at(name):
        position, look_at = camera_pose(load_scenario(name))
        return lambda m: (
            all(k in m.camera for k in ("position", "look_at"))
            and np.allclose(m.camera["position"], position, atol=1e-6)
            and np.allclose(m.camera["look_at"], look_at, atol=1e-6)
        )

    with (
        HeadlessClient(link, "hc-cam", timeout=30, free_play=True) as client,
        HeadlessClient(link, "hc-cam-other", timeout=30, free_play=True) as other,
    ):
        client.set_scenario("scenario-2")
        client.conn.wait_for(aimed_at("scenario-2"), "the camera on scenario-2", 30)
        client.set_scenario("scenario-3")
        client.conn.wait_for(aimed_at("scenario-3"), "the camera on scenario-3", 30)
        assert not other.conn.read(aimed_at("scenario-3"))  # another tab keeps its own view
