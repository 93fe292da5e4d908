"""Which scene to teach next: the expected regret of the current plan under the belief, per scene.

For one part with unit weight samples w_m (:class:`planner.learning.belief.Belief`) and features
Φ̃ = Φ / s (the likelihoods' normalisation, :func:`planner.learning.plan_sets.feature_scale`), the
current plan ξ̂ (the optimum of :meth:`Belief.weights` in the scene) and the scene's fixed plans
{ξ_k} (:mod:`planner.learning.plan_sets`; along ξ̂'s path for the speeds):

    regret(scene) = (1/M) Σ_m [ max_{ξ ∈ {ξ_k} ∪ {ξ̂}} w_m·Φ̃(ξ) − w_m·Φ̃(ξ̂) ]  ≥ 0,

how much reward, in units of how much the robot's own plans differ, the person would lose on
average to the plan they would get now if each sample were what they like. The scene where it is
largest is where the robot is least sure of what to do. Only parts with evidence count: a part
nobody taught is as unknown in every scene, so it would rank scenes by their size, not by doubt.

Example:
    >>> from planner import load_scenario
    >>> from planner.synthetic import PRESETS
    >>> ctx = load_scenario("scenario-1")
    >>> b = Belief.from_demonstration(ctx, PRESETS["far-high"].demonstrate(ctx, np.random.default_rng(0)), "path")
    >>> r = expected_regret(b, ctx)
    >>> sorted(r), r["velocity"], r["total"] == r["path"] >= 0.0
    (['path', 'total', 'velocity'], 0.0, True)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from planner.arrays import FloatArray
from planner.learning.belief import Belief
from planner.learning.plan_sets import feature_scale, path_counts_of, path_plan_set, velocity_plan_set
from planner.learning.questions import QUESTION_PARTS, part_features
from planner.model.context import Context
from planner.model.path_model import sample_path
from planner.optimise.plan_memory import remembered_plan


@dataclass(frozen=True)
class SceneRegret:
    """One candidate scene and the expected regret of its current plan (module doc; per part and ``total``).

    Example:
        >>> SceneRegret("scenario-2", {"path": 0.3, "velocity": 0.0, "total": 0.3}).total
        0.3
    """

    name: str
    regret: dict[str, float]

    @property
    def total(self) -> float:
        return self.regret["total"]


def expected_regret(belief: Belief, context: Context) -> dict[str, float]:
    """The expected regret of the current plan in ``context`` (module doc): ``path``, ``velocity``, ``total``."""
    current = remembered_plan(context, belief.weights())
    fs = belief.feature_set
    out = {}
    for part in QUESTION_PARTS:
        samples = (belief.path if part == "path" else belief.velocity).samples
        if not (belief.path if part == "path" else belief.velocity).observations:
            out[part] = 0.0
            continue
        if part == "path":
            mine = path_counts_of(context, sample_path(context, current.waypoints[1]), fs)
            others = path_plan_set(context, fs).features
        else:
            mine = part_features(context, current.trajectory, "velocity", fs)
            others = velocity_plan_set(context, current.trajectory.x)
        out[part] = _regret(
            samples, np.vstack([others, mine]) / feature_scale(part, fs), mine / feature_scale(part, fs)
        )
    out["total"] = out["path"] + out["velocity"]
    return out


def rank_scenes(belief: Belief, contexts: Sequence[Context]) -> list[SceneRegret]:
    """The candidate scenes, the one to teach next first (largest expected regret; ties keep their order).

    A scene without a name is named by its place in ``contexts`` (``scene-1``, ...).
    """
    ranked = [SceneRegret(c.name or f"scene-{i + 1}", expected_regret(belief, c)) for i, c in enumerate(contexts)]
    return sorted(ranked, key=lambda s: -s.total)


def _regret(samples: FloatArray, options: FloatArray, mine: FloatArray) -> float:
    """(1/M) Σ_m max_k w_m·options_k − w_m·mine."""
    return float(np.mean((samples @ options.T).max(axis=1) - samples @ mine))
