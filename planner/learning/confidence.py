"""What the belief is sure of, per preference, read from its samples.

Each sample w (a direction of θ: the likelihoods' one scale per part keeps θ ∝ w) implies a
preferred value of each preference: the height above the table h that maximises its height terms
θ_h·φ_h(h) on a grid (0.02–0.55 m), likewise the clearance q from the obstacle surface (0–0.30 m;
the obstacle-distance sigmoid read at a ``REFERENCE_RADIUS`` sphere), the near and far speeds
(0.03–0.5 m/s) from the speed RBFs, and the side from the sign of its side weights. The confidence
is the share of samples that agree: within ``TOLERANCE`` of the samples' median value (height and
clearance 4 cm, the study's tolerance for a repaired height; speeds 5 cm/s, one RBF width), and for
the side |2·(share on the close side) − 1|, 0 when the samples split evenly.

Example:
    >>> rng = np.random.default_rng(0)
    >>> spread = rng.normal(size=(100, 40)); spread /= np.linalg.norm(spread, axis=1, keepdims=True)
    >>> sure = np.tile(np.eye(40)[2], (100, 1))   # every sample: obstacle_side, the close side
    >>> preference_confidence(spread, np.zeros((100, 18)), "rbf")["side"] < 0.5
    True
    >>> preference_confidence(sure, np.zeros((100, 18)), "rbf")["side"]
    1.0
"""

from __future__ import annotations

import numpy as np

from planner._ops import NumpyOps
from planner.arrays import FloatArray
from planner.reward.features import DEFAULT_PARAMS, distance_terms, height_terms, path_layout, speed_rbf, term_groups

PREFERENCES = ("height", "side", "clearance", "speed_near", "speed_far")
TOLERANCE = {"height": 0.04, "clearance": 0.04, "speed_near": 0.05, "speed_far": 0.05}
REFERENCE_RADIUS = 0.1  # m: a typical obstacle of the study's scenes
_HEIGHTS = np.arange(0.02, 0.551, 0.005)
_CLEARANCES = np.arange(0.0, 0.301, 0.005)
_SPEEDS = np.linspace(0.03, 0.5, 95)


def preference_confidence(path_samples: FloatArray, velocity_samples: FloatArray, feature_set: str) -> dict[str, float]:
    """Confidence in [0, 1] per preference (module doc) from path (M × d) and velocity (M × 18) samples."""
    heights, distances, side = term_groups(feature_set)
    h_table = np.stack(height_terms(NumpyOps, _HEIGHTS, feature_set))  # terms × grid
    q_table = np.stack(distance_terms(NumpyOps, _CLEARANCES + REFERENCE_RADIUS, REFERENCE_RADIUS, feature_set))
    sides = [side] + ([_offset_of_passing(feature_set)] if feature_set == "rbf" else [])
    close = np.mean(path_samples[:, sides].sum(axis=1) > 0)  # φ_s > 0 on the close side
    psi = speed_rbf(_SPEEDS, DEFAULT_PARAMS)  # grid × 9
    n = psi.shape[1]
    implied = {
        "height": _HEIGHTS[np.argmax(path_samples[:, heights] @ h_table, axis=1)],
        "clearance": _CLEARANCES[np.argmax(path_samples[:, distances] @ q_table, axis=1)],
        "speed_near": _SPEEDS[np.argmax(velocity_samples[:, :n] @ psi.T, axis=1)],
        "speed_far": _SPEEDS[np.argmax(velocity_samples[:, n:] @ psi.T, axis=1)],
    }
    out = {name: _agreement(values, TOLERANCE[name]) for name, values in implied.items()}
    out["side"] = float(abs(2.0 * close - 1.0))
    return {name: out[name] for name in PREFERENCES}


def _agreement(values: FloatArray, tolerance: float) -> float:
    return float(np.mean(np.abs(values - np.median(values)) <= tolerance))


def _offset_of_passing(feature_set: str) -> int:
    offset = 0
    for name, size in path_layout(feature_set):
        if name == "passing_side":
            return offset
        offset += size
    raise KeyError(name)
