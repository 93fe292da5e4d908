"""How much a question's answer would tell about the weights, and a spread of samples to ask about.

Mutual information between the answer a ∈ {a, b, same} and the weights w, over M posterior
samples w_m (Bıyık et al. 2019, "Asking easy questions"; APReL's acquisition functions):

    I(w; a | q) ≈ (1/M) Σ_m Σ_a P(a | q, w_m) log₂[M·P(a | q, w_m) / Σ_m′ P(a | q, w_m′)]   (bits)

with P(a | q, w) the comparison likelihood (:func:`planner.learning.likelihoods.answer_probabilities`).
It is H(a) − H(a | w) under the samples: 0 when every sample predicts the same answer
distribution, at most log₂ 3 bits.

Example:
    >>> samples = np.array([[1.0, 0.0], [0.0, 1.0]])
    >>> gains = information_gain(samples, np.array([[1.0, -1.0], [1.0, 1.0]]))
    >>> bool(gains[0] > 0.5), round(float(gains[1]), 6)   # splits the samples / both agree
    (True, 0.0)
"""

from __future__ import annotations

import numpy as np

from planner.arrays import FloatArray, IntArray
from planner.learning.likelihoods import BETA_COMPARISON, SAME_MARGIN, answer_probabilities


def information_gain(
    samples: FloatArray, differences: FloatArray, beta: float = BETA_COMPARISON, delta: float = SAME_MARGIN
) -> FloatArray:
    """I(w; a | q) in bits (module doc) for each row of ``differences`` (Q × d, Φ̃_A − Φ̃_B); ``samples`` M × d."""
    p = answer_probabilities(beta * (samples @ differences.T), delta)  # M × Q × 3
    mean = p.mean(axis=0, keepdims=True)
    ratio = np.where(p > 0, p / np.maximum(mean, 1e-300), 1.0)
    gains: FloatArray = np.sum(p * np.log2(ratio), axis=2).mean(axis=0)
    return np.maximum(gains, 0.0)


def k_medoids(samples: FloatArray, k: int, iterations: int = 10) -> IntArray:
    """Indices of ``k`` medoids of the rows of ``samples`` (angular distance 1 − cos), a spread of the belief.

    Farthest-point start (the first is the sample nearest the mean), then alternating assignment
    and medoid update until nothing changes; deterministic.

    Example:
        >>> pts = np.array([[1.0, 0.0], [0.99, 0.14], [0.0, 1.0], [0.14, 0.99]])
        >>> sorted(k_medoids(pts, 2).tolist()) in ([0, 2], [0, 3], [1, 2], [1, 3])
        True
    """
    k = min(k, len(samples))
    distance = 1.0 - samples @ samples.T
    chosen = [int(np.argmin(distance.mean(axis=1)))]
    while len(chosen) < k:
        chosen.append(int(np.argmax(distance[:, chosen].min(axis=1))))
    medoids = np.array(chosen)
    for _ in range(iterations):
        members = np.argmin(distance[:, medoids], axis=1)
        update = medoids.copy()
        for j in range(k):
            group = np.flatnonzero(members == j)
            if group.size:
                update[j] = group[np.argmin(distance[np.ix_(group, group)].sum(axis=1))]
        if np.array_equal(update, medoids):
            break
        medoids = update
    out: IntArray = medoids
    return out
