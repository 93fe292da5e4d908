"""The fixed set of the robot's plans in a scene, against which a demonstration's likelihood is normalised.

Path: the robot's trajectory model (:func:`planner.model.path_model.sample_path`) through the
middle waypoints of a ``SPACING`` lattice over the search region that the screen
(:class:`planner.optimise.screen.Screen`) finds feasible for the tool, the forearm and the reach,
thinned evenly to at most ``MAX_PLANS``: every path the robot could be asked to fly, not only the
optima of some weights, so the normaliser does not depend on the belief and is computed once per
scene (and remembered, ``REMEMBERED`` scenes). Velocity: along a given path, the speed profiles
that hold one speed near the obstacle and one far from it (each from the speed RBF centres,
clipped by the start and stop ramps as the velocity optimiser clips them): 9 × 9 = 81 profiles.

Example:
    >>> from planner import load_scenario
    >>> plans = path_plan_set(load_scenario("scenario-1"), "paper")
    >>> plans.features.shape[1], len(plans.features) <= MAX_PLANS, plans.waypoints.shape[1]
    (3, True, 3)
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass
from functools import cache

import numpy as np

from planner.arrays import FloatArray
from planner.model.context import Context, load_scenario, scenario_names
from planner.model.path_model import sample_path
from planner.model.scene import scene_vector
from planner.model.trajectory import Trajectory, cumulative_arc_length
from planner.optimise.region import DEFAULT_REGION
from planner.optimise.screen import Screen
from planner.optimise.velocity_optimizer import LIMITS, ramp_caps
from planner.reward.features import DEFAULT_PARAMS, feature_vectors, segment_bins, velocity_features
from planner.reward.weights import Weights

SPACING = 0.08  # m between lattice waypoints: ≈ 400 feasible in a study scene before thinning
MAX_PLANS = 96  # paths kept per scene: the demonstration's softmax costs K dot products per MH step
REMEMBERED = 16  # scenes whose plan sets are kept in memory
_sets: OrderedDict[tuple[bytes, str], PathPlanSet] = OrderedDict()


@dataclass(frozen=True)
class PathPlanSet:
    """A scene's fixed plans: ``waypoints`` (K × 3, m) and their raw path counts ``features`` (K × d).

    Example:
        >>> PathPlanSet(np.zeros((1, 3)), np.zeros((1, 3))).features.shape
        (1, 3)
    """

    waypoints: FloatArray
    features: FloatArray


def path_plan_set(context: Context, feature_set: str) -> PathPlanSet:
    """The scene's fixed path plans (module doc), computed once per scene and feature set."""
    key = (scene_vector(context).tobytes(), feature_set)
    if key in _sets:
        _sets.move_to_end(key)
        return _sets[key]
    lattice = DEFAULT_REGION.grid(context.table_height, context.robot_base, SPACING)
    feasible = lattice[Screen(context, Weights(feature_set))(lattice).margin > 0]
    keep = feasible[np.unique(np.linspace(0, len(feasible) - 1, min(MAX_PLANS, len(feasible))).astype(int))]
    features = np.stack([path_counts_of(context, sample_path(context, p), feature_set) for p in keep])
    _sets[key] = PathPlanSet(keep, features)
    if len(_sets) > REMEMBERED:
        _sets.popitem(last=False)
    return _sets[key]


def path_counts_of(context: Context, x: FloatArray, feature_set: str) -> FloatArray:
    """Raw path counts Φ_P (flat) of the positions ``x`` (N × 3, m); path counts do not depend on time."""
    return feature_vectors(context, Trajectory(t=np.arange(len(x), dtype=float), x=x), feature_set)[0]


def velocity_plan_set(context: Context, x: FloatArray) -> FloatArray:
    """Raw velocity counts (81 × 18: ``near`` then ``far``) of the speed profiles along ``x`` (module doc)."""
    s = cumulative_arc_length(x)
    _, near = segment_bins(context, x, s)
    caps = ramp_caps(near.size, s[-1] / near.size, LIMITS)
    rows = []
    for v_near in DEFAULT_PARAMS.speed_centers:
        for v_far in DEFAULT_PARAMS.speed_centers:
            speeds = np.minimum(np.where(near, v_near, v_far), caps)
            rows.append(velocity_features(speeds, near).ravel())
    return np.stack(rows)


@cache
def feature_scale(part: str, feature_set: str) -> float:
    """s of a part: the RMS of ‖Φ − Φ̄‖ over the study scenes' plan sets (each scene centred on its own mean)."""
    spreads = []
    for name in scenario_names():
        context = load_scenario(name)
        plans = path_plan_set(context, feature_set)
        if part == "path":
            rows = plans.features
        else:  # along the scene's middle lattice path: the speed profiles differ, not where they are held
            rows = velocity_plan_set(context, sample_path(context, plans.waypoints[len(plans.waypoints) // 2]))
        spreads.append(np.sum((rows - rows.mean(axis=0)) ** 2, axis=1))
    return float(np.sqrt(np.mean(np.concatenate(spreads))))
