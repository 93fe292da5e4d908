"""What a participant reads: plain step titles, "Step N of M", one line of instructions, and Status
lines that say what happened and what to do next; no developer words on the page."""

from __future__ import annotations

import re

import numpy as np

from app import ui_labels
from app.client.connection import camera_message
from app.client.headless import HeadlessClient
from app.domain.protocol import STUDY_STEPS
from app.domain.roster import position
from app.web import wording
from app.web.scene.task_scene import camera_pose
from planner import load_scenario

STEP_IDS = re.compile("|".join(re.escape(s.id) for s in STUDY_STEPS if s.id != "done"))


def _state(step) -> dict:
    return {
        "mode": "study",
        "step": step.id,
        "step_kind": step.kind,
        "experiment": step.experiment,
        "scenario": step.scenario or "scenario-3",
        "allowed": [],
    }


def test_every_study_step_has_a_plain_title_instructions_and_its_place():
    titles = [wording.step_title(_state(s)) for s in STUDY_STEPS]
    assert titles[1] == "Experiment 1 · scenario 1 of 3 · show the path you like"
    assert len(set(titles)) == len(titles)  # no two steps read alike
    for step, title in zip(STUDY_STEPS, titles, strict=True):
        assert not STEP_IDS.search(title) and wording.instructions(_state(step))
    assert [wording.progress(_state(s)) for s in STUDY_STEPS[:2]] == ["Step 1 of 13", "Step 2 of 13"]
    assert wording.progress(_state(STUDY_STEPS[-1])) == "All 13 steps done"
    assert position("study", STUDY_STEPS[-2].id) == (13, 13)


def _visible_text(client: HeadlessClient) -> str:
    return client.connection.read(
        lambda m: "\n".join(
            str(e.props.get("_markdown") or e.value or "") + str(e.label or "")
            for e in m.gui.values()
            if m.shown(e) and e.kind in ("Markdown", "Text", "Folder", "Button")
        )
    )


def test_continue_says_what_the_new_step_asks_and_aims_the_camera_at_it(server):
    with HeadlessClient(server.url, "W-words", timeout=60) as client:
        assert client.status() == "Signed in as W-words. " + wording.instructions(client.state())
        page = _visible_text(client)
        assert "Getting started · get to know the robot" in page and "Step 1 of 13" in page
        assert not STEP_IDS.search(page) and "Session state" not in page and "headless" not in page
        orbited = camera_message(position=(0.2, 2.0, 0.4), look_at=(0.0, 0.0, 0.0), fov=1.3, size=(1024, 700))
        client.connection.send(orbited)  # the participant turned the view while familiarising
        client.connection.read(lambda m: m.camera.clear())
        client.continue_()
        assert client.status() == (
            "Step 1 of 13 done. Now step 2 of 13: Experiment 1 · scenario 1 of 3 · show the path you like. "
            + wording.instructions(client.state())
        )
        page = _visible_text(client)
        assert "**Experiment 1 · scenario 1 of 3 · show the path you like**\n\nStep 2 of 13" in page
        assert not STEP_IDS.search(page)
        expected, _ = camera_pose(load_scenario("scenario-1"))
        client.connection.wait_for(lambda m: "position" in m.camera, "the camera aimed at the step", 30)
        aimed = client.connection.read(lambda m: m.camera["position"])
        assert np.allclose(aimed, expected)
        assert client.state()["step"] == "e1-scenario-1-path"  # the hidden state still tells the client everything
        assert ui_labels.SESSION_STATE not in client.connection.read(
            lambda m: {e.label for e in m.gui.values() if m.shown(e)}
        )
