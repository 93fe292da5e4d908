"""A comparison question: two motions in one scene, and which of them the person prefers.

A *path* question shows two paths timed with the same speed profile (the robot's own, untrained
speeds: the same speed at the same distance from either end), so only the path differs; a
*velocity* question shows one path (the belief's current plan) with two speed profiles. The
candidates (:func:`candidates`) are the optima of a spread of belief samples (``MEDOIDS`` k-medoids,
planned at the belief's scale), the optimum of the posterior mean, and a few others: for a path,
the ``OTHERS`` paths of the scene's fixed plan set the mean likes best; for speeds, the robot's own
profile. The pair with the largest information gain is asked (:mod:`planner.learning.information`).

Example:
    >>> from planner import load_scenario
    >>> ctx = load_scenario("scenario-1")
    >>> line = Trajectory(t=np.linspace(0, 5, 80), x=np.linspace(ctx.start, ctx.goal, 80))
    >>> q = Question(ctx, "path", line, line, 0.3, "rbf")
    >>> Question.from_dict(q.to_dict()).part
    'path'
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from planner._validate import as_float, check_keys
from planner.arrays import FloatArray
from planner.exceptions import InvalidInputError, InvalidQuestionError
from planner.model.context import Context
from planner.model.path_model import sample_path
from planner.model.trajectory import Trajectory
from planner.optimise.path_optimizer import optimize_path
from planner.optimise.velocity_optimizer import optimize_velocity
from planner.reward.features import FEATURE_SETS, feature_vectors
from planner.reward.weights import Weights

QUESTION_PARTS = ("path", "velocity")
STRATEGIES = ("information_gain", "random")
MEDOIDS = 4  # belief samples planned per question: each costs one path (or speed) optimisation
OTHERS = 3  # plan-set paths added to a path question's candidates
DENSE = 801  # path samples timed (as planner.plan times its paths)


@dataclass(frozen=True)
class Question:
    """Two motions ``a`` and ``b`` in ``context``, about ``part``, worth ``information_gain`` bits.

    ``feature_set`` is the belief's; :meth:`planner.Belief.tell` reads the answer's evidence from
    the two trajectories' own features, so a stored question needs nothing else.
    """

    context: Context
    part: str
    a: Trajectory
    b: Trajectory
    information_gain: float
    feature_set: str

    def __post_init__(self) -> None:
        if self.part not in QUESTION_PARTS:
            raise InvalidQuestionError("part", f"must be one of {', '.join(QUESTION_PARTS)}, got {self.part!r}")
        if self.feature_set not in FEATURE_SETS:
            raise InvalidQuestionError("feature_set", f"must be one of {', '.join(FEATURE_SETS)}")

    def to_dict(self) -> dict[str, Any]:
        """The JSON shape: ``context``, ``part``, ``a``, ``b`` (trajectories), ``information_gain``, ``feature_set``."""
        return {
            "context": self.context.to_dict(),
            "part": self.part,
            "a": self.a.to_dict(),
            "b": self.b.to_dict(),
            "information_gain": self.information_gain,
            "feature_set": self.feature_set,
        }

    @classmethod
    def from_dict(cls, doc: Any) -> Question:
        """Parse the JSON shape; a bad field raises :class:`planner.exceptions.InvalidQuestionError` naming it."""
        keys = ("context", "part", "a", "b", "information_gain", "feature_set")
        check_keys(doc, "", keys, (), InvalidQuestionError)
        try:
            context = Context.from_dict(doc["context"])
            a, b = Trajectory.from_dict(doc["a"]), Trajectory.from_dict(doc["b"])
        except InvalidInputError as exc:
            raise InvalidQuestionError(exc.field, exc.problem) from None
        gain = as_float(doc["information_gain"], "information_gain", InvalidQuestionError)
        return cls(context, doc["part"], a, b, gain, doc["feature_set"])


def part_features(context: Context, trajectory: Trajectory, part: str, feature_set: str) -> FloatArray:
    """The raw counts of one part of a trajectory, flat (path: Φ_P; velocity: ``near`` then ``far``)."""
    path, velocity = feature_vectors(context, trajectory, feature_set)
    return path if part == "path" else velocity.ravel()


def timed(context: Context, dense: FloatArray, theta_v: FloatArray) -> Trajectory:
    """A dense path (K × 3, m) timed by the velocity optimiser for ``theta_v`` (2 × 9)."""
    return optimize_velocity(context, dense, theta_v).trajectory


def path_optimum(context: Context, weights: Weights) -> FloatArray:
    """The dense optimal path (DENSE × 3, m) of ``weights`` in ``context``."""
    return sample_path(context, optimize_path(context, weights).waypoint, DENSE)


def candidates(
    context: Context,
    part: str,
    thetas: list[FloatArray],
    mean: Weights,
    others: list[FloatArray],
) -> list[Trajectory]:
    """The candidate motions (module doc): ``thetas`` are the part's weights to plan for (the spread and the
    mean), ``mean`` the belief's current weights, ``others`` extra middle waypoints (path) or none."""
    zero_speed = np.zeros_like(mean.velocity)
    if part == "path":
        paths = [path_optimum(context, mean.replace(path=theta)) for theta in thetas]
        paths += [sample_path(context, p, DENSE) for p in others]
        return [timed(context, dense, zero_speed) for dense in paths]
    dense = path_optimum(context, mean)
    return [timed(context, dense, theta) for theta in [*thetas, zero_speed]]
