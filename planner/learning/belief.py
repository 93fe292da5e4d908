"""The belief over what a person likes: posterior samples of the path and the velocity weights.

The paper keeps the path reward and the velocity reward apart; so does the belief: each part holds
its own Metropolis–Hastings samples of unit weights (:mod:`planner.learning.sphere_sampler`) under
its own evidence (:mod:`planner.learning.likelihoods`): demonstrations, answered comparison
questions (:mod:`planner.learning.questions`) and corrections. Every update restarts the chains
from the previous posterior mean; the first starts from today's learner's estimate
(:func:`planner.learning.projected_learner.projected_learn` from untrained weights).

The planner's weights (:meth:`Belief.weights`), per part: θ = N·w̄/‖w̄‖, the direction of the
posterior mean w̄ at the size N = ‖θ₀‖ of today's learner's estimate θ₀ from the same demonstration
(so one demonstration plans as boldly as today's learners do, and answers turn the weights without
inflating them); a part taught by answers alone takes N = ``DEFAULT_NORM``, and a part with no
evidence is untrained (zeros).

Example:
    >>> b = Belief.prior("paper", seed=0)
    >>> sorted(b.uncertainty()), b.weights().path.tolist()
    (['clearance', 'height', 'side', 'speed_far', 'speed_near'], [0.0, 0.0, 0.0])
    >>> Belief.from_dict(b.to_dict()).to_dict() == b.to_dict()
    True
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from planner._validate import as_array, as_float, check_keys
from planner.arrays import FloatArray
from planner.exceptions import InvalidBeliefError, InvalidInputError, InvalidQuestionError
from planner.learning.confidence import preference_confidence
from planner.learning.information import information_gain, k_medoids
from planner.learning.likelihoods import ANSWERS, KINDS, Observation, log_posterior
from planner.learning.plan_sets import feature_scale, path_counts_of, path_plan_set, velocity_plan_set
from planner.learning.preprocess import validate_demonstration
from planner.learning.projected_learner import projected_learn
from planner.learning.questions import (
    MEDOIDS,
    OTHERS,
    QUESTION_PARTS,
    STRATEGIES,
    Question,
    candidates,
    part_features,
)
from planner.learning.sphere_sampler import N_SAMPLES, sample_sphere
from planner.learning.update_rules import check_part
from planner.model.context import Context
from planner.model.trajectory import Trajectory
from planner.optimise.plan_memory import remembered_plan
from planner.reward.features import DEFAULT_FEATURE_SET, DEFAULT_PARAMS, FEATURE_SETS, path_size
from planner.reward.weights import Weights

FORMAT = "prefteach-belief/1"
# bits: a question whose best answer tells less than a twentieth of a bit (a 50:50 answer tells 1)
# would spend a person's time for almost nothing; easy-active-learning stops on such a threshold
EPSILON_BITS = 0.05
DEFAULT_NORM = 1.0  # ‖θ‖ of a part taught by answers alone: one α = 1 coactive step over unit-range counts


@dataclass(frozen=True)
class PartBelief:
    """One part's evidence and samples: ``samples`` (M × d unit vectors), ``norm`` (N of the scale rule)."""

    observations: tuple[Observation, ...]
    samples: FloatArray
    norm: float

    def mean_direction(self) -> FloatArray:
        """w̄/‖w̄‖ of the samples (zeros if they cancel)."""
        mean = self.samples.mean(axis=0)
        size = float(np.linalg.norm(mean))
        out: FloatArray = mean / size if size > 1e-12 else np.zeros_like(mean)
        return out

    def theta(self) -> FloatArray:
        """The planner's weights of this part (module doc)."""
        if not self.observations:
            return np.zeros(self.samples.shape[1])
        out: FloatArray = (self.norm if self.norm > 0 else DEFAULT_NORM) * self.mean_direction()
        return out


@dataclass(frozen=True)
class Belief:
    """Posterior samples over the path and the velocity weights (module doc); immutable, updates return a copy.

    ``feature_set``: ``"rbf"`` or ``"paper"``; ``seed``: the chains' seed (each update draws from
    (seed, number of observations), so a belief rebuilt from the same evidence is the same).
    """

    feature_set: str
    seed: int
    path: PartBelief
    velocity: PartBelief

    @classmethod
    def prior(cls, feature_set: str = DEFAULT_FEATURE_SET, seed: int = 0) -> Belief:
        """No evidence yet: samples uniform on each part's sphere, untrained weights."""
        _check(feature_set, seed)
        rng = np.random.default_rng([seed, 0])
        parts = [rng.normal(size=(N_SAMPLES, size)) for size in _sizes(feature_set)]
        path, velocity = (PartBelief((), s / np.linalg.norm(s, axis=1, keepdims=True), 0.0) for s in parts)
        return cls(feature_set, seed, path, velocity)

    @classmethod
    def from_demonstration(
        cls,
        context: Context,
        demonstration: Trajectory | Mapping[str, Any],
        part: str = "both",
        feature_set: str = DEFAULT_FEATURE_SET,
        seed: int = 0,
    ) -> Belief:
        """The belief after one demonstration in ``context`` (``part`` as in :func:`planner.learn`)."""
        check_part(part)
        prior = cls.prior(feature_set, seed)
        human = validate_demonstration(context, demonstration)
        start = projected_learn(context, human, Weights(feature_set), part)
        out = prior
        if part in ("path", "both"):
            scale = feature_scale("path", feature_set)
            alternatives = path_plan_set(context, feature_set).features / scale
            chosen = path_counts_of(context, human.x, feature_set) / scale
            out = out._updated("path", Observation("demonstration", chosen, alternatives), start.path)
        if part in ("velocity", "both"):
            scale = feature_scale("velocity", feature_set)
            chosen = part_features(context, human, "velocity", feature_set) / scale
            alternatives = velocity_plan_set(context, human.x) / scale
            out = out._updated("velocity", Observation("demonstration", chosen, alternatives), start.velocity.ravel())
        return out

    def ask(
        self, context: Context, part: str = "path", strategy: str = "information_gain", seed: int | None = None
    ) -> Question | None:
        """The question to ask in ``context`` about ``part``, or None once the best gains < ``EPSILON_BITS``.

        ``strategy``: ``"information_gain"`` asks the pair of candidates with the largest gain,
        ``"random"`` a random pair of them (``seed``; the stop rule is the same).
        """
        if part not in QUESTION_PARTS:
            raise InvalidQuestionError("part", f"must be one of {', '.join(QUESTION_PARTS)}, got {part!r}")
        if strategy not in STRATEGIES:
            raise InvalidInputError("strategy", f"must be one of {', '.join(STRATEGIES)}, got {strategy!r}")
        belief = self._part(part)
        mean = self.weights()
        medoids = k_medoids(belief.samples, MEDOIDS)
        size = belief.norm if belief.norm > 0 else DEFAULT_NORM
        thetas = [size * belief.samples[i] for i in medoids] + [size * belief.mean_direction()]
        if part == "velocity":
            thetas = [theta.reshape(2, -1) for theta in thetas]
            others: list[FloatArray] = []
        else:
            plans = path_plan_set(context, self.feature_set)
            liked = np.argsort(-(plans.features @ belief.mean_direction()))[:OTHERS]
            others = list(plans.waypoints[liked])
        motions = candidates(context, part, thetas, mean, others)
        scale = feature_scale(part, self.feature_set)
        features = np.stack([part_features(context, m, part, self.feature_set) for m in motions]) / scale
        pairs = [(i, j) for i in range(len(motions)) for j in range(i + 1, len(motions))]
        gains = information_gain(belief.samples, np.stack([features[i] - features[j] for i, j in pairs]))
        if float(gains.max()) < EPSILON_BITS:
            return None
        if strategy == "information_gain":
            pick = int(np.argmax(gains))
        else:
            useful = np.flatnonzero(gains >= EPSILON_BITS)
            pick = int(np.random.default_rng(seed).choice(useful))
        i, j = pairs[pick]
        return Question(context, part, motions[i], motions[j], float(gains[pick]), self.feature_set)

    def tell(self, question: Question, answer: str) -> Belief:
        """The belief after the person answered ``question`` with ``"a"``, ``"b"`` or ``"same"``."""
        if not isinstance(question, Question):
            raise InvalidQuestionError("question", f"expected a Question, got {type(question).__name__}")
        if answer not in ANSWERS:
            raise InvalidQuestionError("answer", f"must be one of {', '.join(ANSWERS)}, got {answer!r}")
        if question.feature_set != self.feature_set:
            raise InvalidQuestionError(
                "feature_set", f"the question uses {question.feature_set!r} features, the belief {self.feature_set!r}"
            )
        part, context = question.part, question.context
        scale = feature_scale(part, self.feature_set)
        a, b = (part_features(context, m, part, self.feature_set) for m in (question.a, question.b))
        return self._updated(part, Observation("comparison", (a - b) / scale, answer=answer))

    def correct(self, context: Context, demonstration: Trajectory | Mapping[str, Any], part: str = "both") -> Belief:
        """The belief after a corrective demonstration: the person's motion preferred to the robot's current plan."""
        check_part(part)
        human = validate_demonstration(context, demonstration)
        robot = remembered_plan(context, self.weights()).trajectory
        out = self
        for name in QUESTION_PARTS:
            if part in (name, "both"):
                scale = feature_scale(name, self.feature_set)
                h, r = (part_features(context, m, name, self.feature_set) for m in (human, robot))
                out = out._updated(name, Observation("correction", (h - r) / scale))
        return out

    def weights(self) -> Weights:
        """The planner's weights: the posterior mean at today's learners' scale (module doc)."""
        return Weights(self.feature_set, self.path.theta(), self.velocity.theta().reshape(2, -1))

    def uncertainty(self) -> dict[str, float]:
        """Confidence in [0, 1] per preference: ``height``, ``side``, ``clearance``, ``speed_near``, ``speed_far``."""
        return preference_confidence(self.path.samples, self.velocity.samples, self.feature_set)

    def _part(self, part: str) -> PartBelief:
        return self.path if part == "path" else self.velocity

    def _updated(self, part: str, observation: Observation, start: FloatArray | None = None) -> Belief:
        old = self._part(part)
        observations = (*old.observations, observation)
        count = len(self.path.observations) + len(self.velocity.observations) + 1
        rng = np.random.default_rng([self.seed, count])
        first = old.mean_direction() if start is None else start
        samples = sample_sphere(lambda w: log_posterior(list(observations), w), first, rng)
        norm = float(np.linalg.norm(start)) if start is not None else old.norm
        updated = PartBelief(observations, samples, norm)
        return replace(self, path=updated) if part == "path" else replace(self, velocity=updated)

    def to_dict(self) -> dict[str, Any]:
        """The JSON shape: ``format``, ``feature_set``, ``seed``; per part ``norm``, ``samples``, ``observations``."""
        return {
            "format": FORMAT,
            "feature_set": self.feature_set,
            "seed": self.seed,
            **{name: _part_to_dict(self._part(name)) for name in QUESTION_PARTS},
        }

    @classmethod
    def from_dict(cls, doc: Any) -> Belief:
        """Parse the JSON shape; a bad field raises :class:`planner.exceptions.InvalidBeliefError` naming it."""
        check_keys(doc, "", ("format", "feature_set", "seed", "path", "velocity"), (), InvalidBeliefError)
        if doc["format"] != FORMAT:
            raise InvalidBeliefError("format", f"expected {FORMAT!r}, got {doc['format']!r}")
        feature_set, seed = doc["feature_set"], doc["seed"]
        _check(feature_set, seed)
        sizes = dict(zip(QUESTION_PARTS, _sizes(feature_set), strict=True))
        path, velocity = (_part_from_dict(doc[name], name, sizes[name]) for name in QUESTION_PARTS)
        return cls(feature_set, seed, path, velocity)


def _sizes(feature_set: str) -> tuple[int, int]:
    return path_size(feature_set), 2 * DEFAULT_PARAMS.n_velocity


def _check(feature_set: Any, seed: Any) -> None:
    if feature_set not in FEATURE_SETS:
        raise InvalidBeliefError("feature_set", f"must be one of {', '.join(FEATURE_SETS)}, got {feature_set!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InvalidBeliefError("seed", f"must be a non-negative integer, got {seed!r}")


def _part_to_dict(part: PartBelief) -> dict[str, Any]:
    observations = []
    for obs in part.observations:
        row: dict[str, Any] = {"kind": obs.kind, "chosen": obs.chosen.tolist()}
        if obs.alternatives is not None:
            row["alternatives"] = obs.alternatives.tolist()
        if obs.answer is not None:
            row["answer"] = obs.answer
        observations.append(row)
    return {"norm": part.norm, "samples": part.samples.tolist(), "observations": observations}


def _part_from_dict(doc: Any, name: str, size: int) -> PartBelief:
    check_keys(doc, name, ("norm", "samples", "observations"), (), InvalidBeliefError)
    norm = as_float(doc["norm"], f"{name}.norm", InvalidBeliefError)
    if norm < 0:
        raise InvalidBeliefError(f"{name}.norm", f"must be non-negative, got {norm}")
    samples = as_array(doc["samples"], f"{name}.samples", (None, size), InvalidBeliefError)
    if len(samples) == 0 or not np.allclose(np.linalg.norm(samples, axis=1), 1.0, atol=1e-6):
        raise InvalidBeliefError(f"{name}.samples", "must be a non-empty list of unit vectors")
    if not isinstance(doc["observations"], list):
        raise InvalidBeliefError(f"{name}.observations", "expected a JSON list")
    observations = []
    for i, row in enumerate(doc["observations"]):
        where = f"{name}.observations[{i}]"
        check_keys(row, where, ("kind", "chosen"), ("alternatives", "answer"), InvalidBeliefError)
        chosen = as_array(row["chosen"], f"{where}.chosen", (size,), InvalidBeliefError)
        alternatives = row.get("alternatives")
        if alternatives is not None:
            alternatives = as_array(alternatives, f"{where}.alternatives", (None, size), InvalidBeliefError)
        try:
            observations.append(Observation(row["kind"], chosen, alternatives, row.get("answer")))
        except InvalidInputError as exc:
            raise InvalidBeliefError(f"{where}.{exc.field}", exc.problem) from None
    return PartBelief(tuple(observations), samples, norm)


__all__ = ["ANSWERS", "Belief", "DEFAULT_NORM", "EPSILON_BITS", "FORMAT", "KINDS", "PartBelief", "Question"]
