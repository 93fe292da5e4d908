"""Demonstration preprocessing: validate, filter, differentiate, arc-length resample.

A kinesthetic demonstration arrives as timestamped, noisy positions at any (irregular) rate. The
pipeline: reject what cannot be used (a clear :class:`InvalidTrajectoryError` naming the field);
interpolate onto a uniform 100 Hz clock; low-pass it with a Gaussian (σ = 40 ms: removes hand
tremor and sensor noise, keeps the motion, whose content is below ≈ 2 Hz); trim the rest at both
ends; differentiate; re-sample N = N_SAMPLES states evenly in arc length, carrying the time at which each
was reached (so velocity features know where in space each speed was observed).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from scipy.ndimage import gaussian_filter1d

from planner.arrays import FloatArray
from planner.exceptions import InvalidTrajectoryError
from planner.model.context import Context
from planner.model.trajectory import N_SAMPLES, Trajectory, cumulative_arc_length

MIN_SAMPLES = 5
END_TOLERANCE = 0.05  # m: a demonstration must start and end within 5 cm of the context's start/goal
MIN_LENGTH = 0.01  # m: shorter is "did not move"
RATE = 100.0  # Hz of the uniform clock used for filtering
SMOOTHING = 0.04  # s: σ of the Gaussian low-pass on positions
VELOCITY_SMOOTHING = 0.1  # s: σ on velocities (a person's speed changes over ≈ 0.5 s)
REST = 0.003  # m: samples within 3 mm of the first/last filtered position count as resting


def validate_demonstration(
    context: Context, demonstration: Trajectory | Mapping[str, Any], n: int = N_SAMPLES
) -> Trajectory:
    """Check a demonstration against ``context`` and return its clean N-state version.

    Raises :class:`InvalidTrajectoryError` (``.field`` names the problem) for fewer than 5
    samples, NaN/inf, non-increasing time, zero length, a start or end more than 5 cm from the
    context's start/goal, unknown keys or wrong shapes.

    Example:
        >>> from planner import load_scenario
        >>> ctx = load_scenario("scenario-3")
        >>> raw = {"t": np.linspace(0, 4, 60).tolist(), "x": np.linspace(ctx.start, ctx.goal, 60).tolist()}
        >>> validate_demonstration(ctx, raw).x.shape
        (80, 3)
    """
    if isinstance(demonstration, Mapping):
        t = demonstration.get("t")
        if isinstance(t, (list, tuple)) and len(t) < MIN_SAMPLES:
            raise InvalidTrajectoryError("t", f"needs at least {MIN_SAMPLES} samples, got {len(t)}")
        demonstration = Trajectory.from_dict(demonstration)
    elif not isinstance(demonstration, Trajectory):
        raise InvalidTrajectoryError(
            "demonstration", f"expected a trajectory or its JSON object, got {type(demonstration).__name__}"
        )
    traj = demonstration
    if traj.t.shape[0] < MIN_SAMPLES:
        raise InvalidTrajectoryError("t", f"needs at least {MIN_SAMPLES} samples, got {traj.t.shape[0]}")
    if traj.length < MIN_LENGTH:
        raise InvalidTrajectoryError("x", f"the demonstration does not move (length {traj.length:.4f} m)")
    for index, where, target in ((0, "start", context.start), (-1, "goal", context.goal)):
        gap = float(np.linalg.norm(traj.x[index] - target))
        if gap > END_TOLERANCE:
            which = "first" if index == 0 else "last"
            raise InvalidTrajectoryError(
                "x",
                f"its {which} sample is {gap * 100:.1f} cm from the context's {where} "
                f"(allowed: {END_TOLERANCE * 100:.0f} cm)",
            )
    return resample_arclength(traj, n)


def resample_arclength(trajectory: Trajectory, n: int = N_SAMPLES) -> Trajectory:
    """Filter, trim, differentiate and re-sample n states evenly in arc length (no context checks)."""
    return _resample(*_filtered(trajectory), n)


def _filtered(traj: Trajectory) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(t, x, v) on a uniform clock after low-pass filtering and trimming the rest at both ends."""
    k = max(int(np.ceil(traj.duration * RATE)) + 1, MIN_SAMPLES)
    t = np.linspace(traj.t[0], traj.t[-1], k)
    dt = t[1] - t[0]  # ≈ 1 / RATE
    x = np.stack([np.interp(t, traj.t, traj.x[:, i]) for i in range(3)], axis=-1)
    x = gaussian_filter1d(x, SMOOTHING / dt, axis=0, mode="nearest")
    moving = (np.linalg.norm(x - x[0], axis=1) > REST) & (np.linalg.norm(x - x[-1], axis=1) > REST)
    idx = np.flatnonzero(moving)
    if idx.size >= 2:
        lo, hi = max(idx[0] - 1, 0), min(idx[-1] + 1, k - 1)
        t, x = t[lo : hi + 1], x[lo : hi + 1]
    # differentiating amplifies what noise survives: low-pass the velocity again, more strongly
    v = gaussian_filter1d(np.gradient(x, t, axis=0), VELOCITY_SMOOTHING / dt, axis=0, mode="nearest")
    v[[0, -1]] = 0.0  # a demonstration starts and ends at rest once its idle ends are trimmed
    return t, x, v


def _resample(t: FloatArray, x: FloatArray, v: FloatArray, n: int) -> Trajectory:
    """N states evenly spaced in arc length, with the time and velocity at each."""
    s = cumulative_arc_length(x)
    s = s + np.arange(s.size) * 1e-12  # strictly increasing even where the hand paused
    if s[-1] < MIN_LENGTH:
        raise InvalidTrajectoryError("x", f"the demonstration does not move once filtered (length {s[-1]:.4f} m)")
    grid = np.linspace(0.0, s[-1], n)
    ts = np.interp(grid, s, t)
    ts = ts - ts[0]
    ts = np.maximum.accumulate(ts) + np.arange(n) * 1e-9  # strictly increasing for Trajectory
    xs = np.stack([np.interp(grid, s, x[:, i]) for i in range(3)], axis=-1)
    vs = np.stack([np.interp(grid, s, v[:, i]) for i in range(3)], axis=-1)
    return Trajectory(t=ts, x=xs, v=vs)
