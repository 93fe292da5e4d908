"""The experimenter's dashboard shows, per participant with a belief, what the robot is unsure of."""

from __future__ import annotations

import numpy as np

from app.client.experimenter import ExperimenterClient
from app.client.headless import HeadlessClient
from app.web.gui.dashboard import PREFERENCES, bar
from planner import load_scenario
from planner.synthetic import PRESETS


def test_a_participant_asked_questions_gets_five_confidences_and_a_row_of_bars(server):
    demo = PRESETS["far-high"].demonstrate(load_scenario("scenario-1"), np.random.default_rng(0))
    with (
        ExperimenterClient(server.experimenter_url, timeout=60) as desk,
        HeadlessClient(server.experimenter_url, "dc-free", timeout=60, speed=5, free_play=True) as client,
        HeadlessClient(server.url, "dc-study", timeout=60) as bystander,
    ):
        bystander.continue_()
        client.demonstrate(demo, "path")
        client.learn("path")
        assert "dc-free" not in desk.confidence()  # no question yet: no belief to show
        client.ask()
        state = client.compare("a")
        shown = state["questions"]["uncertainty"]
        desk.conn.wait_for(lambda m: (m.dashboard or {}).get("confidence", {}).get("dc-free") == shown, "confidences")
        confidence = desk.confidence()
        assert set(confidence) == {"dc-free"}  # the study participant has no belief
        assert set(confidence["dc-free"]) == set(PREFERENCES)
        assert all(0.0 <= v <= 1.0 for v in confidence["dc-free"].values())
        row = "| dc-free | " + " | ".join(bar(shown[k]) for k in PREFERENCES) + " |"
        markdown = desk.conn.read(
            lambda m: [str(e.props.get("_markdown", "")) for e in m.gui.values() if e.kind == "Markdown"]
        )
        assert any(row in text for text in markdown), markdown
