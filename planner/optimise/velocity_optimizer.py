"""Velocity optimisation: with the path fixed, choose the M segment timestamps t* (paper, Sec. III-C).

The path is cut into M segments of equal arc length ℓ; choosing the timestamps is choosing each
segment's mean speed v_r = ℓ/Δt_r. The objective R_V + θ_RV·φ_RV is a sum over segments,

    Σ_r a_r·ψ(v_r) + θ_RV·ψ_R(v_r)/M,   a_r = θ_bin(r)/n_bin(r)  (+ θ_empty/M for an empty bin),

because Φ_V is a per-bin mean of ψ (:mod:`planner.reward.features`). Subject to v_min ≤ v_r ≤ v_max and
Σ ℓ/v_r ≤ T_max, it separates per segment given a multiplier λ for the duration bound: a dense
search over speed per segment and bisection on λ find the global optimum (up to the segments
that are indifferent between two speeds at λ*, which are switched one by one until the bound
holds). Near both ends a segment's speed is then clipped to what a start/stop at
``max_acceleration`` allows (:func:`ramp_caps`).
The timed trajectory follows a clamped cubic spline s(t) through the segment boundaries
(t_r, s_r) with zero end slopes: smooth, at rest at both ends, and honouring every t_r.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import CubicSpline

from planner.arrays import BoolArray, FloatArray
from planner.model.context import Context
from planner.model.trajectory import N_SAMPLES, Trajectory, cumulative_arc_length
from planner.reward.features import DEFAULT_PARAMS, FeatureParams, segment_bins, speed_rbf


@dataclass(frozen=True)
class VelocityLimits:
    """Speed bounds (m/s), the duration bound (s) and the robot's own speed reward.

    Example:
        >>> VelocityLimits().robot_speed
        0.15
    """

    v_min: float = 0.03
    v_max: float = 0.5  # a carried object at half a metre per second is brisk for a person nearby
    max_duration: float = 30.0
    max_acceleration: float = 0.5  # m/s² when starting and stopping: gentle for a carried object
    robot_speed: float = 0.15  # ẋ_robot: a slow, safe default carrying speed
    robot_weight: float = 0.5  # θ_RV: smaller than a unit learned weight so one demonstration overrides it


LIMITS = VelocityLimits()
_SPEED_GRID = 400  # speeds searched per segment: 1.2 mm/s resolution over the default range


@dataclass(frozen=True)
class VelocitySolution:
    """The timed trajectory, its M + 1 segment timestamps t (s), M mean speeds (m/s) and near flags.

    Example:
        >>> from planner import load_scenario
        >>> from planner.model.path_model import sample_path
        >>> ctx = load_scenario("scenario-1")
        >>> sol = optimize_velocity(ctx, sample_path(ctx, np.array([0.3, 0.0, 0.25]), 801), np.zeros((2, 9)))
        >>> sol.timestamps.shape, sol.speeds.shape, sol.near.dtype.name, sol.trajectory.x.shape
        ((17,), (16,), 'bool', (80, 3))
    """

    trajectory: Trajectory
    timestamps: FloatArray
    speeds: FloatArray
    near: BoolArray


def optimize_velocity(
    context: Context,
    path: ArrayLike,
    theta_v: ArrayLike,
    limits: VelocityLimits = LIMITS,
    params: FeatureParams = DEFAULT_PARAMS,
    n: int = N_SAMPLES,
) -> VelocitySolution:
    """Time a dense path (K×3 positions, K ≫ M) to maximise R_V + θ_RV·φ_RV; returns N samples."""
    path = np.asarray(path, dtype=float)
    s = cumulative_arc_length(path)
    m = params.n_segments
    bounds, near = segment_bins(context, path, s, params)
    speeds = _best_speeds(np.asarray(theta_v, dtype=float), near, s[-1] / m, limits, params)
    timestamps = np.concatenate([[0.0], np.cumsum((s[-1] / m) / speeds)])
    return VelocitySolution(_timed(path, s, bounds, timestamps, n), timestamps, speeds, near)


def _best_speeds(
    theta_v: FloatArray, near: BoolArray, seg_len: float, limits: VelocityLimits, params: FeatureParams
) -> FloatArray:
    m = near.size
    coef = np.zeros((m, theta_v.shape[1]))
    for row, mask in ((0, near), (1, ~near)):
        if mask.any():  # Φ_V of a bin is a mean over its segments
            coef[mask] += theta_v[row] / mask.sum()
        else:  # empty bin: its count is the mean over all segments (imputation)
            coef += theta_v[row] / m
    v = np.linspace(limits.v_min, limits.v_max, _SPEED_GRID)
    robot = limits.robot_weight * np.exp(-(((v - limits.robot_speed) / params.speed_width) ** 2)) / m
    gain = coef @ speed_rbf(v, params).T + robot  # (M, speeds)
    # the objective picks each segment's cruise speed; near the ends the ramp limit clips it
    # (capping inside the argmax instead would let a negative weight just below the cap pick a crawl)
    caps = ramp_caps(m, seg_len, limits)

    def pick(lam: float) -> FloatArray:
        chosen: FloatArray = np.minimum(v[np.argmax(gain - lam * seg_len / v, axis=1)], caps)
        return chosen

    speeds = pick(0.0)
    if np.sum(seg_len / speeds) <= limits.max_duration:
        return speeds
    if m * seg_len / limits.v_max > limits.max_duration:
        return np.full(m, limits.v_max)  # path too long for the bound even at top speed: go as fast as allowed
    lo, hi = 0.0, 1.0
    while np.sum(seg_len / pick(hi)) > limits.max_duration:
        hi *= 4.0
    for _ in range(40):  # bisection on the duration multiplier λ
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if np.sum(seg_len / pick(mid)) > limits.max_duration else (lo, mid)
    # the per-segment argmax can jump between two speeds at λ*: switch segments from the slow
    # choice to the fast one only until the bound holds, so the duration ends up at the bound
    speeds, fast = pick(lo), pick(hi)
    for r in np.argsort(fast - speeds)[::-1]:
        if np.sum(seg_len / speeds) <= limits.max_duration:
            break
        speeds[r] = fast[r]
    return speeds


def ramp_caps(m: int, seg_len: float, limits: VelocityLimits) -> FloatArray:
    """Upper bounds on the M segment speeds so the object can start and stop at ≤ max_acceleration.

    From rest at constant acceleration A the arc position s is reached at t = √(2s/A), so segment
    r (from s_{r−1} to s_r, counted from the nearer end) can average at most ℓ/(√(2s_r/A) − √(2s_{r−1}/A)).
    Never below v_min, so the speed bounds stay feasible on very short paths.
    """
    ends = seg_len * np.arange(m + 1)
    t = np.sqrt(2 * ends / limits.max_acceleration)
    from_start = seg_len / np.diff(t)
    caps: FloatArray = np.maximum(np.minimum(from_start, from_start[::-1]), limits.v_min)
    return caps


def _timed(path: FloatArray, s: FloatArray, bounds: FloatArray, timestamps: FloatArray, n: int) -> Trajectory:
    """Sample the path at N uniform times along the clamped spline s(t) through (t_r, s_r)."""
    law = CubicSpline(timestamps, bounds, bc_type=((1, 0.0), (1, 0.0)))
    t = np.linspace(0.0, timestamps[-1], n)
    arc = np.clip(np.maximum.accumulate(law(t)), 0.0, s[-1])  # guard against tiny overshoots
    rate = np.maximum(law(t, 1), 0.0)
    rate[[0, -1]] = 0.0
    x = np.stack([np.interp(arc, s, path[:, i]) for i in range(3)], axis=-1)
    tangent = np.gradient(path, s, axis=0)
    tangent /= np.maximum(np.linalg.norm(tangent, axis=1, keepdims=True), 1e-12)
    v = np.stack([np.interp(arc, s, tangent[:, i]) for i in range(3)], axis=-1) * rate[:, None]
    return Trajectory(t=t, x=x, v=v)
