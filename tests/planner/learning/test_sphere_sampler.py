"""The Metropolis–Hastings sampler's posterior against the analytic one on the circle (a 2-D case)."""

import numpy as np
import pytest

from planner.exceptions import InvalidInputError
from planner.learning.likelihoods import Observation, log_posterior
from planner.learning.sphere_sampler import sample_sphere

OBSERVATIONS = [
    Observation("comparison", np.array([0.8, -0.3]), answer="a"),
    Observation("comparison", np.array([0.2, 0.9]), answer="a"),
    Observation("comparison", np.array([0.5, 0.5]), answer="same"),
    Observation("correction", np.array([0.3, 0.1])),
]


def analytic_posterior(angles):
    # uniform prior on the circle times the likelihoods, normalised over a fine grid of angles
    w = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    density = np.exp(log_posterior(OBSERVATIONS, w))
    return density / density.sum()


def test_the_samples_follow_the_analytic_posterior_on_the_circle():
    # in 2-D a 0.05 step moves 0.05 rad, so a start opposite the mode needs a longer burn-in and
    # thinning than the belief's 40-D default (which starts at the previous mean); the chain rule is the same
    rng = np.random.default_rng(5)
    samples = sample_sphere(
        lambda w: log_posterior(OBSERVATIONS, w),
        np.array([-1.0, 0.0]),
        rng,
        n_samples=4000,
        chains=200,
        burn_in=2000,
        thin=50,
    )
    angles = np.linspace(-np.pi, np.pi, 3601)[:-1]
    p = analytic_posterior(angles)
    want_mean = (p[:, None] * np.stack([np.cos(angles), np.sin(angles)], axis=1)).sum(axis=0)
    assert np.allclose(samples.mean(axis=0), want_mean, atol=0.04)
    edges = np.linspace(-np.pi, np.pi, 19)  # 20° bins
    got = np.histogram(np.arctan2(samples[:, 1], samples[:, 0]), edges)[0] / len(samples)
    want = np.histogram(angles, edges, weights=p)[0]
    assert 0.5 * np.abs(got - want).sum() < 0.08  # total variation distance
    assert want.max() < 0.5  # a broad posterior: the check compares shapes, not one spike


def test_bad_arguments_are_refused():
    rng = np.random.default_rng(0)
    with pytest.raises(InvalidInputError, match="n_samples"):
        sample_sphere(lambda w: np.zeros(len(w)), np.array([1.0, 0.0]), rng, n_samples=15, chains=10)
    with pytest.raises(InvalidInputError, match="start"):
        sample_sphere(lambda w: np.zeros(len(w)), np.array([np.nan, 0.0]), rng)
