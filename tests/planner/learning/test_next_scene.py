"""Which scene next: the expected regret of the current plan under the belief."""

from __future__ import annotations

import numpy as np

from planner import Context, load_scenario, scenario_names
from planner.learning import Belief, expected_regret, rank_scenes
from planner.learning.next_scene import _regret
from planner.synthetic import PRESETS, answer_comparison, mean_demonstration

CTX = load_scenario("scenario-1")


def _demo_belief() -> Belief:
    return Belief.from_demonstration(CTX, PRESETS["far-high"].demonstrate(CTX, np.random.default_rng(0)), "path")


def test_the_regret_is_the_mean_over_samples_of_the_best_option_minus_the_current_one():
    samples = np.array([[1.0, 0.0], [0.0, 1.0], [0.6, 0.8]])
    options = np.array([[2.0, 0.0], [0.0, 3.0], [1.0, 1.0]])
    mine = np.array([1.0, 1.0])
    by_hand = []
    for w in samples:  # written out: each sample's best option, less what the current plan gives it
        best = max(float(w[0] * o[0] + w[1] * o[1]) for o in options)
        by_hand.append(best - float(w[0] * mine[0] + w[1] * mine[1]))
    assert np.allclose(by_hand, [2.0 - 1.0, 3.0 - 1.0, 2.4 - 1.4])
    assert np.isclose(_regret(samples, options, mine), np.mean(by_hand))


def test_an_untaught_part_counts_nothing_and_scenes_come_most_doubtful_first():
    belief = _demo_belief()
    scenes = [load_scenario(n) for n in scenario_names()]
    ranked = rank_scenes(belief, [*scenes, Context(CTX.start, CTX.goal, CTX.obstacle_center, 0.05)])
    assert sorted(s.name for s in ranked) == ["scenario-1", "scenario-2", "scenario-3", "scene-4"]
    totals = [s.total for s in ranked]
    assert totals == sorted(totals, reverse=True) and min(totals) > 0.0
    assert all(s.regret["velocity"] == 0.0 and s.regret["total"] == s.regret["path"] for s in ranked)
    assert expected_regret(Belief.prior(), CTX)["total"] == 0.0  # nothing taught: no part counts


def test_answers_in_a_scene_lower_its_regret():
    belief = _demo_belief()
    before = expected_regret(belief, CTX)["path"]
    truth = mean_demonstration(PRESETS["far-high"].ground_truth(CTX, 4, np.random.default_rng(1)))
    for q in range(1, 9):
        question = belief.ask(CTX, "path")
        assert question is not None
        belief = belief.tell(question, answer_comparison(CTX, question.a, question.b, truth, np.random.default_rng(q)))
    assert expected_regret(belief, CTX)["path"] < 0.6 * before
