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

A moving start (the context's ``start_velocity``, a re-plan while the arm moves) starts the
spline's slope at u = ‖v₀‖ instead, and bounds the first segments' speeds on both sides by what
speeding up or braking from u at ``max_acceleration`` allows (:func:`ramp_caps`,
:func:`brake_floors`); a start too fast to stop at the goal within that deceleration is refused.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import CubicSpline

from planner.arrays import BoolArray, FloatArray
from planner.exceptions import InvalidInputError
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
    """Time a dense path (K×3 positions, K ≫ M) to maximise R_V + θ_RV·φ_RV; returns N samples.

    The path must leave its start along the context's ``start_velocity`` when that is not zero
    (the path model's start tangent does); the timing then starts at its speed.
    """
    path = np.asarray(path, dtype=float)
    s = cumulative_arc_length(path)
    m = params.n_segments
    u = check_start_speed(context.start_velocity, float(s[-1]), limits)
    bounds, near = segment_bins(context, path, s, params)
    speeds = _best_speeds(np.asarray(theta_v, dtype=float), near, s[-1] / m, limits, params, u)
    timestamps = np.concatenate([[0.0], np.cumsum((s[-1] / m) / speeds)])
    return VelocitySolution(_timed(path, s, bounds, timestamps, n, u), timestamps, speeds, near)


def check_start_speed(
    velocity: ArrayLike, length: float, limits: VelocityLimits, field: str = "start_velocity"
) -> float:
    """The start speed u = ‖v₀‖ (m/s), refused if above v_max or too fast to stop within ``length`` (m) at A.

    Example:
        >>> check_start_speed([0.3, 0.4, 0.0], 1.0, VelocityLimits())
        0.5
    """
    u = float(np.linalg.norm(velocity))
    if u > limits.v_max:
        raise InvalidInputError(
            field, f"{u:.3f} m/s is above the speed limit v_max = {limits.v_max} m/s; slow the arm before re-planning"
        )
    stop = u * u / (2 * limits.max_acceleration)
    if stop > length:
        raise InvalidInputError(
            field,
            f"at {u:.3f} m/s the arm needs {stop:.3f} m to stop at {limits.max_acceleration} m/s², "
            f"but only {length:.3f} m are left to the goal; slow the arm before re-planning",
        )
    return u


def _best_speeds(
    theta_v: FloatArray,
    near: BoolArray,
    seg_len: float,
    limits: VelocityLimits,
    params: FeatureParams,
    start_speed: float = 0.0,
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
    caps = ramp_caps(m, seg_len, limits, start_speed)
    floors = np.minimum(brake_floors(m, seg_len, limits, start_speed), caps)

    def pick(lam: float) -> FloatArray:
        chosen: FloatArray = np.clip(v[np.argmax(gain - lam * seg_len / v, axis=1)], floors, caps)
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


def ramp_caps(m: int, seg_len: float, limits: VelocityLimits, start_speed: float = 0.0) -> FloatArray:
    """Upper bounds on the M segment speeds so the object can start and stop at ≤ max_acceleration.

    From speed u at constant acceleration A the arc position s is reached at t = (√(u² + 2As) − u)/A
    (√(2s/A) from rest), so segment r (from s_{r−1} to s_r) can average at most ℓ/(t(s_r) − t(s_{r−1})),
    counted from the start with u = ``start_speed`` and from the goal with u = 0 (stopping).
    Never below v_min, so the speed bounds stay feasible on very short paths.

    Example:
        >>> ramp_caps(4, 0.05, VelocityLimits()).round(3).tolist()   # from rest, to rest
        [0.112, 0.27, 0.27, 0.112]
    """
    a = limits.max_acceleration
    ends = seg_len * np.arange(m + 1)
    from_start = seg_len / np.diff((np.sqrt(start_speed**2 + 2 * a * ends) - start_speed) / a)
    to_goal = (seg_len / np.diff(np.sqrt(2 * ends / a)))[::-1]
    caps: FloatArray = np.maximum(np.minimum(from_start, to_goal), limits.v_min)
    return caps


def brake_floors(m: int, seg_len: float, limits: VelocityLimits, start_speed: float) -> FloatArray:
    """Lower bounds on the M segment speeds for a start at u = ``start_speed``: no faster braking than A.

    Braking at A from u reaches s at t = (u − √(u² − 2As))/A while s ≤ u²/(2A), so segment r can
    average no less than ℓ/(t(s_r) − t(s_{r−1})) there; past the stopping point only v_min holds.

    Example:
        >>> brake_floors(3, 0.05, VelocityLimits(), 0.3).round(3).tolist()
        [0.25, 0.03, 0.03]
    """
    a = limits.max_acceleration
    ends = seg_len * np.arange(m + 1)
    inside = start_speed**2 - 2 * a * ends
    t = (start_speed - np.sqrt(np.maximum(inside, 0.0))) / a
    floors = np.full(m, limits.v_min)
    ok = inside[1:] >= 0  # segments that end before the stopping point
    floors[ok] = np.maximum(seg_len / np.diff(t)[ok], limits.v_min)
    return floors


def _timed(
    path: FloatArray, s: FloatArray, bounds: FloatArray, timestamps: FloatArray, n: int, start_speed: float = 0.0
) -> Trajectory:
    """Sample the path at N uniform times along the clamped spline s(t) through (t_r, s_r), slope u at t = 0."""
    law = CubicSpline(timestamps, bounds, bc_type=((1, start_speed), (1, 0.0)))
    t = np.linspace(0.0, timestamps[-1], n)
    arc = np.clip(np.maximum.accumulate(law(t)), 0.0, s[-1])  # guard against tiny overshoots
    rate = np.maximum(law(t, 1), 0.0)
    rate[[0, -1]] = start_speed, 0.0
    x = np.stack([np.interp(arc, s, path[:, i]) for i in range(3)], axis=-1)
    tangent = np.gradient(path, s, axis=0)
    tangent /= np.maximum(np.linalg.norm(tangent, axis=1, keepdims=True), 1e-12)
    v = np.stack([np.interp(arc, s, tangent[:, i]) for i in range(3)], axis=-1) * rate[:, None]
    return Trajectory(t=t, x=x, v=v)
