"""A planned :class:`planner.Trajectory` resampled at the controller rate: x, ẋ, ẍ per 1 ms tick.

Between samples the path is a C¹ cubic: Hermite on the plan's own velocities when it has them,
otherwise a spline with zero velocity at both ends (the arm starts and stops at rest). Sampling
once up front keeps the 1 kHz loop to an array lookup.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicHermiteSpline, CubicSpline

from planner import Trajectory
from planner.arrays import FloatArray


class TrajectoryReference:
    """Reference arrays ``x`` (m), ``v`` (m/s), ``a`` (m/s²) of shape (n, 3) at times ``k·dt`` (s) after the start.

    n = round(duration / dt) + 1 ticks; the last tick holds the goal at rest (v = a = 0).

    Example:
        >>> move = Trajectory.from_dict({"t": [0, 2], "x": [[0.4, 0, 0.2], [0.5, 0, 0.2]]})
        >>> ref = TrajectoryReference(move, dt=0.001)
        >>> ref.x.shape, ref.duration, ref.index(0.5)
        ((2001, 3), 2.0, 500)
    """

    def __init__(self, trajectory: Trajectory, dt: float) -> None:
        t = trajectory.t - trajectory.t[0]
        if trajectory.v is not None:
            spline = CubicHermiteSpline(t, trajectory.x, trajectory.v, axis=0)
        else:
            spline = CubicSpline(t, trajectory.x, axis=0, bc_type="clamped")
        n = int(round(t[-1] / dt)) + 1
        times = np.minimum(np.arange(n) * dt, t[-1])
        self.trajectory = trajectory
        self.dt = dt
        self.duration = float(t[-1])
        self.x: FloatArray = spline(times)  # m
        self.v: FloatArray = spline(times, 1)  # m/s
        self.a: FloatArray = spline(times, 2)  # m/s²
        self.v[-1] = 0.0  # after the last sample the arm holds the goal at rest
        self.a[-1] = 0.0

    def __len__(self) -> int:
        return len(self.x)

    def index(self, elapsed: float) -> int:
        """The tick for ``elapsed`` seconds since the start (the last tick once the plan is over)."""
        return min(int(round(elapsed / self.dt)), len(self.x) - 1)
