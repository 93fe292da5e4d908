"""The information-gain estimate against exact enumeration and against the formula written out independently."""

import math

import numpy as np

from planner.learning.information import information_gain, k_medoids
from planner.learning.likelihoods import BETA_COMPARISON, SAME_MARGIN

WEIGHTS = np.array([[1.0, 0.0], [0.0, 1.0], [-0.6, 0.8]])
PRIOR = np.array([0.5, 0.25, 0.25])
DIFFERENCES = np.array([[0.4, -0.3], [1.0, 1.0], [0.0, 0.2], [-2.0, 0.5]])


def answer_distribution(w, difference, beta=BETA_COMPARISON, delta=SAME_MARGIN):
    # APReL's user model written out: P(A), P(B), P(same) for one weight vector and one question
    x = beta * sum(wi * di for wi, di in zip(w, difference, strict=True))
    a = 1.0 / (1.0 + math.exp(delta - x))
    b = 1.0 / (1.0 + math.exp(delta + x))
    return [a, b, (math.exp(2 * delta) - 1.0) * a * b]


def exact_mutual_information(weights, prior, difference):
    # I(w; a) = Σ_w Σ_a p(w) p(a|w) log2(p(a|w) / p(a)), by enumerating the joint distribution
    conditional = [answer_distribution(w, difference) for w in weights]
    marginal = [sum(p * c[k] for p, c in zip(prior, conditional, strict=True)) for k in range(3)]
    return sum(
        p * c[k] * math.log2(c[k] / marginal[k]) for p, c in zip(prior, conditional, strict=True) for k in range(3)
    )


def test_on_samples_that_are_the_discrete_prior_the_estimate_is_the_exact_information():
    samples = WEIGHTS[[0, 0, 1, 2]]  # each weight as often as its prior probability says
    got = information_gain(samples, DIFFERENCES)
    want = [exact_mutual_information(WEIGHTS, PRIOR, d) for d in DIFFERENCES]
    assert np.allclose(got, want, atol=1e-12)
    assert max(want) > 0.2  # the case is informative: the check compares more than zeros


def test_sampled_from_the_prior_the_estimate_converges_to_the_exact_information():
    rng = np.random.default_rng(3)
    samples = WEIGHTS[rng.choice(3, size=20000, p=PRIOR)]
    got = information_gain(samples, DIFFERENCES)
    want = np.array([exact_mutual_information(WEIGHTS, PRIOR, d) for d in DIFFERENCES])
    assert np.max(np.abs(got - want)) < 0.01


def test_the_estimate_is_the_published_formula_on_fixed_samples():
    rng = np.random.default_rng(11)
    samples = rng.normal(size=(7, 3))
    samples /= np.linalg.norm(samples, axis=1, keepdims=True)
    questions = rng.normal(size=(5, 3))
    m = len(samples)
    for q, gain in zip(questions, information_gain(samples, questions), strict=True):
        p = [answer_distribution(w, q) for w in samples]
        # (1/M) Σ_m Σ_a P(a|q,w_m) log2[M·P(a|q,w_m) / Σ_m' P(a|q,w_m')]
        want = sum(
            p[i][a] * math.log2(m * p[i][a] / sum(p[j][a] for j in range(m))) for i in range(m) for a in range(3)
        )
        assert math.isclose(gain, want / m, abs_tol=1e-12)


def test_a_question_every_sample_answers_alike_is_worth_nothing():
    samples = np.tile([[0.6, 0.8]], (10, 1))
    assert np.allclose(information_gain(samples, DIFFERENCES), 0.0)


def test_k_medoids_spreads_over_the_clusters():
    rng = np.random.default_rng(0)
    centres = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    points = np.repeat(centres, 20, axis=0) + 0.05 * rng.normal(size=(60, 3))
    points /= np.linalg.norm(points, axis=1, keepdims=True)
    chosen = k_medoids(points, 3)
    assert sorted(int(i) // 20 for i in chosen) == [0, 1, 2]
