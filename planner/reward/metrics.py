"""Evaluation metrics shared by the tests, the benchmark, the session and the study.

All take trajectories in the world frame (metres, seconds). Paths are compared after re-sampling
N (:data:`planner.model.trajectory.N_SAMPLES`) states evenly in arc length, as the paper does.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from planner.model.context import Context
from planner.model.scene import side_normal
from planner.model.trajectory import Trajectory, arclength_points
from planner.reward.features import DEFAULT_FEATURE_SET, DEFAULT_PARAMS, FeatureParams, feature_vectors, segments


def distance_error(context: Context, trajectory: Trajectory, ground_truth_mean: Trajectory) -> float:
    """The paper's normalised distance error: mean ‖a_k − b_k‖ over N arc-length samples / ‖goal − start‖."""
    a, b = arclength_points(trajectory), arclength_points(ground_truth_mean)
    return float(np.mean(np.linalg.norm(a - b, axis=1)) / context.start_goal_distance)


def closest_approach(context: Context, trajectory: Trajectory) -> dict[str, Any]:
    """Where the path passes the obstacle closest: ``height`` above the table, ``clearance``
    from the obstacle surface, ``lateral`` (signed, + far side) and the ``point``, all in metres."""
    x = arclength_points(trajectory, 400)
    d = np.linalg.norm(x - context.obstacle_center, axis=1)
    k = int(np.argmin(d))
    lateral = float((x[k, :2] - context.obstacle_center[:2]) @ side_normal(context))
    return {
        "height": float(x[k, 2] - context.table_height),
        "clearance": float(d[k] - context.obstacle_radius),
        "lateral": lateral,
        "point": x[k].tolist(),
    }


def obstacle_side(context: Context, trajectory: Trajectory) -> str:
    """``"close"`` or ``"far"``: the side of the obstacle's plane at the closest approach."""
    return "far" if closest_approach(context, trajectory)["lateral"] > 0 else "close"


def speed_ratio(context: Context, trajectory: Trajectory, params: FeatureParams = DEFAULT_PARAMS) -> float | None:
    """Mean segment speed near the obstacle divided by far from it (None if a bin is empty)."""
    speeds, near = segments(context, trajectory, params)
    if not near.any() or near.all():
        return None
    return float(speeds[near].mean() / speeds[~near].mean())


def feature_count_error(
    context: Context, trajectory: Trajectory, reference: Trajectory, feature_set: str = DEFAULT_FEATURE_SET
) -> dict[str, float]:
    """‖Φ(trajectory) − Φ(reference)‖ for the path and the velocity counts (normalised counts)."""
    pa, va = feature_vectors(context, trajectory, feature_set)
    pb, vb = feature_vectors(context, reference, feature_set)
    return {"path": float(np.linalg.norm(pa - pb)), "velocity": float(np.linalg.norm(va - vb))}


def summary(context: Context, trajectory: Trajectory, ground_truth_mean: Trajectory | None = None) -> dict[str, Any]:
    """All metrics of one trajectory as a JSON-ready dict (``distance_error`` if a ground truth is given)."""
    out: dict[str, Any] = {
        "side": obstacle_side(context, trajectory),
        "closest_approach": closest_approach(context, trajectory),
        "speed_ratio": speed_ratio(context, trajectory),
        "duration": trajectory.duration,
        "length": trajectory.length,
    }
    if ground_truth_mean is not None:
        out["distance_error"] = distance_error(context, trajectory, ground_truth_mean)
    return out
