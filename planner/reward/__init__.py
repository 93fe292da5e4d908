"""What a trajectory is worth: features, weights, the objective J, and the study's evaluation.

The paper's reward is linear in features, R = θ·Φ(ξ), with separate path features (height,
obstacle distance and side; the default ``rbf`` set adds height and clearance RBFs) and velocity
features (speed near and far from the obstacle). ``path_objective`` is the planner's J (the human
reward plus the robot's own terms). The evaluation scores plans against a person's own paths
(``metrics``: distance error, closest approach, side, speed ratio) and builds Experiment 2's
dummies, which keep only two of the three given preferences.
"""

from planner.reward import metrics
from planner.reward.dummies import DUMMY_KINDS, PREFERENCES, dummy_trajectory, preferences_met
from planner.reward.features import (
    DEFAULT_PARAMS,
    FEATURE_SETS,
    NEAR_DISTANCE_M,
    FeatureParams,
    feature_counts,
    path_features,
    velocity_features,
)
from planner.reward.metrics import closest_approach, distance_error, feature_count_error, obstacle_side, speed_ratio
from planner.reward.objective import path_objective
from planner.reward.weights import Weights

__all__ = [
    "DEFAULT_PARAMS",
    "DUMMY_KINDS",
    "FEATURE_SETS",
    "FeatureParams",
    "NEAR_DISTANCE_M",
    "PREFERENCES",
    "Weights",
    "closest_approach",
    "distance_error",
    "dummy_trajectory",
    "feature_count_error",
    "feature_counts",
    "metrics",
    "obstacle_side",
    "path_features",
    "path_objective",
    "preferences_met",
    "speed_ratio",
    "velocity_features",
]
