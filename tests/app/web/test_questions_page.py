"""Comparison questions in free play, over the app's own protocol: stored, followed by the plan, and said."""

from __future__ import annotations

import sqlite3

import numpy as np
import pytest

from app.client.headless import HeadlessClient
from app.domain.questions import uncertainty_line
from planner import Trajectory, Weights, load_scenario
from planner.learning.questions import part_features
from planner.synthetic.demonstrators import PRESETS


@pytest.fixture(scope="module")
def link(server):
    """The experimenter link: only its tab may choose free play."""
    return server.experimenter_url


def test_three_answers_in_free_play_are_stored_move_the_plan_and_change_what_is_unsure(link, server):
    context = load_scenario("scenario-1")
    demo = PRESETS["close-low"].demonstrate(context, np.random.default_rng(0))
    with HeadlessClient(link, "hc-questions", timeout=60, speed=5, free_play=True) as client:
        client.demonstrate(demo, "path")
        state = client.learn("path")
        unsure = [state["questions"]["uncertainty"]]
        assert state["questions"]["uncertainty_line"] == uncertainty_line(unsure[-1])
        weights, plans = [Weights.from_dict(state["weights"])], [state["plan"]]
        for answer in ("a", "b", "a"):
            question = client.ask()
            state = client.compare(answer)
            with sqlite3.connect(server.db_path) as db:
                stored = db.execute("SELECT answer, undone FROM comparisons WHERE id = ?", (question["id"],)).fetchone()
            assert stored == (answer, 0)  # stored before the page confirmed it
            assert state["plan"] and state["plan"] != plans[-1]  # a new plan after each answer
            weights.append(Weights.from_dict(state["weights"]))
            plans.append(state["plan"])
            unsure.append(state["questions"]["uncertainty"])
            assert state["questions"]["uncertainty_line"] == uncertainty_line(unsure[-1])  # the page says it
            a, b = (part_features(context, Trajectory.from_dict(question[k]), "path", "rbf") for k in ("a", "b"))
            toward = 1 if answer == "a" else -1
            if len(weights) > 2:  # the first answer replaces today's learner's weights by the belief's
                assert toward * (weights[-1].path - weights[-2].path) @ (a - b) > 0  # the answer's way
        assert state["questions"]["answered"] == 3
        # what the robot is unsure of moves with the answers (the words change where a confidence crosses a level)
        assert len({tuple(sorted(u.items())) for u in unsure}) > 1, unsure
        undone = client.undo_answer()
        assert undone["questions"]["answered"] == 2


def test_the_page_says_which_scene_to_show_next_and_one_click_opens_it(link):
    context = load_scenario("scenario-1")
    demo = PRESETS["far-high"].demonstrate(context, np.random.default_rng(1))
    with HeadlessClient(link, "hc-next-scene", timeout=60, speed=5, free_play=True) as client:
        assert client.state()["questions"]["next_scene"] is None  # nothing taught: nothing to say
        client.demonstrate(demo, "path")
        client.learn("path")
        state = client.conn.wait_for(
            lambda m: (m.state or {}).get("questions", {}).get("next_scene") and m.state, "the next scene's ranking"
        )
        suggestion = state["questions"]["next_scene"]
        ranking = suggestion["ranking"]
        assert len(ranking) >= 5 and {"scenario-1", "scenario-2", "scenario-3"} <= set(ranking)
        assert suggestion["scenario"] == max(ranking, key=ranking.get) and suggestion["regret"] > 0
        name = suggestion["scenario"]
        words = name.replace("-", " ") if name.startswith("scenario") else f"generated scene {name[-1]}"
        assert not suggestion["current"]  # at this seed another scene is the least sure
        assert suggestion["line"] == f"Show me {words} next: that is where I'm least sure."
        shown = client.conn.read(lambda m: [str(e.props.get("_markdown", "")) for e in m.gui.values()])
        assert suggestion["line"] in shown
        opened = client.open_next_scene()
        assert opened["scenario"] == name and opened["context"]["name"] == name
        assert opened["plan"], "the new scene's plan is shown at once"
        assert opened["questions"]["next_scene"]["ranking"] == ranking  # the same evidence: the same ranking
