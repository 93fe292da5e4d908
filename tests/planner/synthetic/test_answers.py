"""The synthetic person's answers to comparison questions: by closeness to their own motion, with noise."""

import numpy as np

from planner import Trajectory, load_scenario
from planner.synthetic import BETA_PERSON, PRESETS, answer_comparison, mean_demonstration, motion_cost

CTX = load_scenario("scenario-1")


def _truth(name: str) -> Trajectory:
    return mean_demonstration(PRESETS[name].ground_truth(CTX, 4, np.random.default_rng(0)))


def test_the_person_answers_by_closeness_to_their_own_motion_not_by_a_reward():
    truth, other = _truth("far-high"), _truth("close-low")
    rng = np.random.default_rng(1)
    assert [answer_comparison(CTX, truth, other, truth, rng) for _ in range(20)] == ["a"] * 20
    assert [answer_comparison(CTX, other, truth, truth, rng) for _ in range(20)] == ["b"] * 20
    assert answer_comparison(CTX, other, other, truth, rng) == "same"


def test_close_motions_are_told_apart_with_boltzmann_noise():
    truth = _truth("far-high")
    slower = Trajectory(t=truth.t * 1.3, x=truth.x)  # the same path, 30 % slower: cost 0.1 × 0.23
    gap = motion_cost(CTX, slower, truth) - motion_cost(CTX, truth, truth)
    assert 0.005 < gap < 0.05
    rng = np.random.default_rng(3)
    share = np.mean([answer_comparison(CTX, truth, slower, truth, rng) == "a" for _ in range(400)])
    expected = 1.0 / (1.0 + np.exp(-BETA_PERSON * gap))
    assert abs(share - expected) < 0.08 and share < 0.995  # mostly their own, not always
