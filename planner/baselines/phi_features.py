"""Feature sets PHI can learn over: Bajcsy et al.'s original ones and ours (the planner's).

A feature set maps sampled positions to per-sample feature values; PHI sums them along a
trajectory and treats the weighted sum as a COST to minimise (Bajcsy's convention).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from planner.arrays import FloatArray
from planner.model.context import Context
from planner.reward.features import path_features, path_layout

# per-sample features: (context, x of shape (N, 3)) -> values of shape (N, F)
SampleFeatures = Callable[[Context, FloatArray], FloatArray]
# their gradients: (context, x) -> d values / d x of shape (N, F, 3)
SampleGradients = Callable[[Context, FloatArray], FloatArray]


@dataclass(frozen=True)
class FeatureSet:
    """Named per-sample cost features with the scale and weight range PHI learns them in.

    ``Φ_f(ξ) = mean_k φ_f(x_k) / scale_f`` (dimensionless, so one learning rate fits the set), and
    the learned cost weights are clipped to ``[lower_f, upper_f]`` — the paper's "feature weight
    ranges and update rates were hand-tuned", per feature set.

    Example:
        >>> fs = original_features()
        >>> fs.names
        ('table', 'obstacle', 'human')
    """

    names: tuple[str, ...]
    values: SampleFeatures
    scale: tuple[float, ...]
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    learning_rate: float
    gradients: SampleGradients | None = None  # None: central differences

    def jacobian(self, context: Context, x: FloatArray) -> FloatArray:
        """dφ/dx per sample, shape (N, F, 3): analytic when given, else central differences."""
        if self.gradients is not None:
            return self.gradients(context, x)
        eps = 1e-5
        cols = []
        for axis in range(3):
            step = np.zeros(3)
            step[axis] = eps
            cols.append((self.values(context, x + step) - self.values(context, x - step)) / (2 * eps))
        return np.stack(cols, axis=-1)

    def counts(self, context: Context, x: FloatArray) -> FloatArray:
        """Φ(ξ): the scaled mean of each feature over the samples ``x`` (shape (N, 3))."""
        phi: FloatArray = self.values(context, x).mean(axis=0) / np.asarray(self.scale, dtype=float)
        return phi

    def clip(self, theta: FloatArray) -> FloatArray:
        """Weights limited to the hand-tuned range."""
        return np.clip(theta, self.lower, self.upper)


# Radius (m) within which Bajcsy's distance features are active; theirs used 0.3–0.4 m.
_OBSTACLE_REACH = 0.25
_HUMAN_REACH = 0.40
# Where the (imagined) person stands: beyond the obstacle, seen from the robot base (m).
_HUMAN_BEHIND = 0.35


def human_position(context: Context) -> FloatArray:
    """The person PHI_φorig needs to prefer the close side: behind the obstacle, on the table top.

    The paper obtained the close-side choice "by assuming a person standing on the other side of
    the obstacle and making use of their human feature"; we place them ``_HUMAN_BEHIND`` metres
    beyond the obstacle centre along the horizontal base → obstacle direction.
    """
    away = (context.obstacle_center - context.robot_base)[:2]
    norm = float(np.linalg.norm(away))
    away = away / norm if norm > 1e-9 else np.array([1.0, 0.0])
    xy = context.obstacle_center[:2] + _HUMAN_BEHIND * away
    return np.array([xy[0], xy[1], context.table_height])


def _original_values(context: Context, x: FloatArray) -> FloatArray:
    height = x[:, 2] - context.table_height
    surface = np.linalg.norm(x - context.obstacle_center, axis=1) - context.obstacle_radius
    near_obstacle = np.maximum(0.0, _OBSTACLE_REACH - surface)
    human_xy = np.linalg.norm(x[:, :2] - human_position(context)[:2], axis=1)
    near_human = np.maximum(0.0, _HUMAN_REACH - human_xy)
    return np.column_stack([height, near_obstacle, near_human])


def _original_gradients(context: Context, x: FloatArray) -> FloatArray:
    grad = np.zeros((x.shape[0], 3, 3))
    grad[:, 0, 2] = 1.0
    rel = x - context.obstacle_center
    dist = np.maximum(np.linalg.norm(rel, axis=1), 1e-9)
    active = (dist - context.obstacle_radius) < _OBSTACLE_REACH
    grad[:, 1, :] = -(rel / dist[:, None]) * active[:, None]
    rel_h = x[:, :2] - human_position(context)[:2]
    dist_h = np.maximum(np.linalg.norm(rel_h, axis=1), 1e-9)
    grad[:, 2, :2] = -(rel_h / dist_h[:, None]) * (dist_h < _HUMAN_REACH)[:, None]
    return grad


def original_features() -> FeatureSet:
    """Bajcsy et al. 2017's features for this task: table height, obstacle ("laptop"), human.

    table: height above the table (m); obstacle: ``max(0, 0.25 − d_surface)``; human:
    ``max(0, 0.40 − d_xy(person))``. Their efficiency feature is kept as the fixed robot term of
    :mod:`planner.baselines.phi` (a learned efficiency weight can reach 0 and unlearn smoothness).
    """
    return FeatureSet(
        names=("table", "obstacle", "human"),
        values=_original_values,
        scale=(0.3, _OBSTACLE_REACH, _HUMAN_REACH),
        # ±5: beyond it the efficiency term no longer shapes the path (tuned on the training scene)
        lower=(-5.0, -5.0, -5.0),
        upper=(5.0, 5.0, 5.0),
        # α = 8: the smallest rate tried (0.5, 2, 4, 8) at which one far-side demonstration flips
        # the close-side plan; the training scene is then matched within ~0.13 normalised error
        learning_rate=8.0,
        gradients=_original_gradients,
    )


def _our_values(context: Context, x: FloatArray) -> FloatArray:
    return path_features(context, x, feature_set="paper")


def our_features() -> FeatureSet:
    """Ours: the paper's height, obstacle-distance and obstacle-side features (:mod:`planner.reward.features`).

    They are dimensionless already (in [0, 1] or [−1, 1]), so their scale is 1. In PHI they are
    cost features: a learned weight is the negative of the reward weight our learner would use.
    """
    names = tuple(name for name, _ in path_layout("paper"))
    n = len(names)
    # α = 2: of 2, 4, 8, 16 the best match of close-side demonstrations in the training scene
    # (≈ 0.09–0.12 normalised error); no rate tried made a far-side demonstration flip the side
    return FeatureSet(
        names=names, values=_our_values, scale=(1.0,) * n, lower=(-5.0,) * n, upper=(5.0,) * n, learning_rate=2.0
    )
