"""The belief's likelihoods: a demonstration, a comparison (with "about the same"), a correction.

For unit weights w (one part: path or velocity) and features Φ̃ = Φ / s (below):

- demonstration ξ_D in a scene with the fixed plan set {ξ_k} (:mod:`planner.learning.plan_sets`):
  P(ξ_D | w) = exp(β_D w·Φ̃_D) / Σ_{k ∪ D} exp(β_D w·Φ̃_k), a proper probability in every scene,
  so a scene with more (or more spread) plans does not outweigh another;
- comparison of A and B (APReL's user model with margin δ), x = β_Q w·(Φ̃_A − Φ̃_B):
  P(a) = 1 / (1 + e^{δ − x}), P(b) = 1 / (1 + e^{δ + x}), P(same) = (e^{2δ} − 1)·P(a)·P(b),
  which sum to one;
- corrective demonstration: the person's motion ξ_H preferred to the robot's ξ_R,
  P = σ(β_C w·(Φ̃_H − Φ̃_R)), with its own β_C.

Normalisation, here and nowhere else: s is one number per part, the RMS spread ‖Φ − Φ̄‖ of the
robot's plan sets in the three study scenes (:func:`planner.learning.plan_sets.feature_scale`). Why
inside the likelihoods only: the planner, the learners and every stored weight keep the raw
counts, so every existing plan stays as it is; the belief's β then multiply reward differences
measured in units of how much the robot's own plans differ, so β_D, β_Q and β_C mean the same in
every scene. Why one number per part rather than one per feature: θ ∝ w keeps its direction, so
today's learner's estimate and the posterior mean move between the belief and the planner without
their ratios being distorted (a per-feature scale blew a feature that hardly varies over the plans,
a height RBF no plan reaches, into a large planner weight).

Example:
    >>> p = answer_probabilities(np.array([0.0, 3.0]))
    >>> p.shape, bool(np.allclose(p.sum(axis=-1), 1.0)), bool(p[1, 0] > 0.9)
    ((2, 3), True, True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import logsumexp

from planner.arrays import FloatArray
from planner.exceptions import InvalidInputError

ANSWERS = ("a", "b", "same")
KINDS = ("demonstration", "comparison", "correction")
# β_D: a demonstration beats a plan that differs by one typical spread with odds e^8: it sets the
# prior sharply, as the paper's learner trusts it fully, yet a plan set holds many near-equal rivals
BETA_DEMONSTRATION = 8.0
# β_Q: an aligned w (cos ≈ 0.5 with a typical difference, w·Δ ≈ 0.6) answers right with p ≈ 0.9
BETA_COMPARISON = 5.0
# δ: "about the same" is answered a quarter of the time when the two motions are worth the same
# (P(same | x = 0) = 0.25); APReL's default 0.1 gives 5 %, too rarely for a button people press
SAME_MARGIN = 0.5
# β_C: a correction is a comparison the person made themselves, trusted like an answer
BETA_CORRECTION = 5.0


@dataclass(frozen=True)
class Observation:
    """One piece of evidence about a part's weights, in normalised features (module doc).

    ``kind`` is one of :data:`KINDS`. ``chosen`` (d,) is Φ̃_D of a demonstration, or the difference
    Φ̃_A − Φ̃_B of a comparison, Φ̃_H − Φ̃_R of a correction; ``alternatives`` (K × d) the
    demonstration's plan set (empty otherwise); ``answer`` one of :data:`ANSWERS` for a comparison.

    Example:
        >>> obs = Observation("comparison", np.array([1.0, 0.0]), answer="a")
        >>> round(float(obs.log_likelihood(np.array([[1.0, 0.0]]))[0]), 3)
        -0.011
    """

    kind: str
    chosen: FloatArray
    alternatives: FloatArray | None = None
    answer: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise InvalidInputError("kind", f"must be one of {', '.join(KINDS)}, got {self.kind!r}")
        if self.kind == "comparison" and self.answer not in ANSWERS:
            raise InvalidInputError("answer", f"must be one of {', '.join(ANSWERS)}, got {self.answer!r}")
        if self.kind == "demonstration" and (self.alternatives is None or self.alternatives.ndim != 2):
            raise InvalidInputError("alternatives", "a demonstration needs its scene's plan set (K × d)")
        if self.alternatives is not None and self.alternatives.shape[1:] != self.chosen.shape:
            raise InvalidInputError(
                "alternatives", f"rows must have {self.chosen.size} features, got shape {self.alternatives.shape}"
            )

    def log_likelihood(self, w: FloatArray) -> FloatArray:
        """log P(this observation | w) for each row of ``w`` (C × d unit vectors)."""
        reward = w @ self.chosen
        if self.kind == "demonstration":
            assert self.alternatives is not None  # checked at construction
            every = BETA_DEMONSTRATION * np.concatenate([w @ self.alternatives.T, reward[:, None]], axis=1)
            out: FloatArray = BETA_DEMONSTRATION * reward - logsumexp(every, axis=1)
            return out
        if self.kind == "correction":
            return -np.logaddexp(0.0, -BETA_CORRECTION * reward)
        probabilities = answer_probabilities(BETA_COMPARISON * reward)
        return np.log(np.maximum(probabilities[..., ANSWERS.index(str(self.answer))], 1e-300))


def answer_probabilities(x: FloatArray, delta: float = SAME_MARGIN) -> FloatArray:
    """(P(a), P(b), P(same)) along a new last axis for x = β·w·(Φ̃_A − Φ̃_B) (module doc)."""
    x = np.asarray(x, dtype=float)
    a = 1.0 / (1.0 + np.exp(delta - x))
    b = 1.0 / (1.0 + np.exp(delta + x))
    same = (np.exp(2.0 * delta) - 1.0) * a * b
    out: FloatArray = np.stack([a, b, same], axis=-1)
    return out


def log_posterior(observations: list[Observation], w: FloatArray) -> FloatArray:
    """Σ log-likelihoods of ``observations`` for each row of ``w`` (uniform prior on the sphere)."""
    total = np.zeros(len(w))
    for obs in observations:
        total = total + obs.log_likelihood(w)
    return total
