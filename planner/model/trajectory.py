"""A timed Cartesian trajectory of the carried object (TCP), as it travels in JSON."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from planner._validate import as_array, check_keys
from planner.arrays import FloatArray
from planner.exceptions import InvalidTrajectoryError

# N: the paper re-samples every trajectory (plan, demonstration, comparison) to N states
N_SAMPLES = 80


@dataclass(frozen=True, init=False)
class Trajectory:
    """Samples ``x[k]`` (metres, world frame) at times ``t[k]`` (seconds), optional velocities ``v[k]``.

    ``t`` has shape (N,), ``x`` and ``v`` (m/s) shape (N, 3); N ≥ 2, times are strictly increasing
    and every value is finite (anything array-like is accepted and stored as read-only float
    arrays). This is the plain data type that crosses process and package boundaries; the
    planner's trajectory *model* builds these.

    Example:
        >>> traj = Trajectory.from_dict({"t": [0, 1, 2], "x": [[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0]]})
        >>> traj.duration
        2.0
    """

    t: FloatArray
    x: FloatArray
    v: FloatArray | None

    def __init__(self, t: ArrayLike, x: ArrayLike, v: ArrayLike | None = None) -> None:
        times = as_array(t, "t", (None,), InvalidTrajectoryError)
        n = times.shape[0]
        arrays = {"t": times, "x": as_array(x, "x", (n, 3), InvalidTrajectoryError)}
        if n < 2:
            raise InvalidTrajectoryError("t", f"needs at least 2 samples, got {n}")
        bad = np.flatnonzero(np.diff(times) <= 0)
        if bad.size:
            i = int(bad[0]) + 1
            raise InvalidTrajectoryError(
                "t", f"must be strictly increasing (t[{i}] = {times[i]} after t[{i - 1}] = {times[i - 1]})"
            )
        if v is not None:
            arrays["v"] = as_array(v, "v", (n, 3), InvalidTrajectoryError)
        object.__setattr__(self, "v", None)
        for name, arr in arrays.items():
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def duration(self) -> float:
        """t[-1] − t[0] in seconds."""
        return float(self.t[-1] - self.t[0])

    @property
    def length(self) -> float:
        """Polyline length Σ‖x[k+1] − x[k]‖ in metres."""
        return float(cumulative_arc_length(self.x)[-1])

    @classmethod
    def from_dict(cls, doc: Any) -> Trajectory:
        """Build from ``{"t": [...], "x": [[x, y, z], ...], "v": [...]?}``."""
        check_keys(doc, "", ("t", "x"), ("v",), InvalidTrajectoryError)
        return cls(t=doc["t"], x=doc["x"], v=doc.get("v"))

    def to_dict(self) -> dict[str, Any]:
        """The JSON shape (``v`` only when present)."""
        out: dict[str, Any] = {"t": self.t.tolist(), "x": self.x.tolist()}
        if self.v is not None:
            out["v"] = self.v.tolist()
        return out


def cumulative_arc_length(x: ArrayLike) -> FloatArray:
    """Arc length from the first sample to each sample along the polyline through ``x`` (metres).

    For N positions x_0 … x_{N−1} (an N×D array, usually N×3 in metres):

        s_0 = 0,   s_k = Σ_{j<k} ‖x_{j+1} − x_j‖,

    so s has N values, never decreases, and s_{N−1} is the polyline length. Resampling "evenly in
    arc length" interpolates each coordinate over s.

    Example:
        >>> cumulative_arc_length([[0, 0, 0], [3, 4, 0], [3, 4, 1]]).tolist()
        [0.0, 5.0, 6.0]
    """
    points = np.asarray(x, dtype=float)
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])


def arclength_points(trajectory: Trajectory, n: int = N_SAMPLES) -> FloatArray:
    """n positions evenly spaced in arc length along the trajectory's polyline (m; no filtering).

    Example:
        >>> bent = Trajectory(t=[0, 1, 2], x=[[0, 0, 0], [0.1, 0, 0], [0.3, 0, 0]])
        >>> arclength_points(bent, 4)[:, 0].round(3).tolist()
        [0.0, 0.1, 0.2, 0.3]
    """
    x = trajectory.x
    s = cumulative_arc_length(x)
    grid = np.linspace(0.0, s[-1], n)
    return np.stack([np.interp(grid, s, x[:, i]) for i in range(3)], axis=-1)
