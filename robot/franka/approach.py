"""The slow move of a real arm from wherever it is to a plan's start (only when a plan is executed).

Three straight legs, each a minimum-jerk blend s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (at rest at both ends):
up to the travel height, across, down to the start. The travel height is the highest of the
arm's height, the start's, and :data:`OBSTACLE_CLEARANCE_M` above the obstacle's top (the carried
gripper hangs below the TCP), capped at the reach model's ceiling. A leg of length L takes
T = 1.875 L / v_peak (min-jerk peaks at 1.875× its mean speed), v_peak = :data:`APPROACH_SPEED_M_S`.
If a leg would leave :data:`planner.model.reach.GRIPPER_DOWN_REACH` the straight line is tried; if that
leaves it too, the approach is refused before anything moves.

Example:
    >>> from planner import load_scenario
    >>> ctx = load_scenario("scenario-1")
    >>> low = approach_path(np.array([0.45, -0.3, 0.1]), ctx)    # over the obstacle: up, across, down
    >>> np.round(low.x[-1], 3).tolist(), round(low.duration, 2), round(float(low.x[:, 2].max()), 3)
    ([0.45, 0.5, 0.1], 12.94, 0.39)
    >>> high = approach_path(np.array([0.554, 0.0, 0.521]), ctx)  # franky-sim's initial pose: the
    >>> round(high.duration, 2), len(high.t)                      # corner at 0.52 m is out of reach: straight
    (6.2, 40)
    >>> approach_path(ctx.start + [0.002, 0, 0], ctx) is None   # already there (2 mm)
    True
"""

from __future__ import annotations

import numpy as np

from planner import Context, Trajectory
from planner.arrays import FloatArray
from planner.model import GRIPPER_DOWN_REACH
from robot.exceptions import UnreachableTargetError

APPROACH_SPEED_M_S = 0.2  # peak TCP speed of the approach: slow, a person can step aside
OBSTACLE_CLEARANCE_M = 0.15  # travel this far above the obstacle's top (the gripper's depth + margin)
AT_START_M = 0.005  # nearer than this the arm starts the plan where it is
SAMPLES_PER_LEG = 40


def _leg(a: FloatArray, b: FloatArray, t0: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    length = float(np.linalg.norm(b - a))
    duration = max(1.875 * length / APPROACH_SPEED_M_S, 0.2)
    tau = np.linspace(0.0, 1.0, SAMPLES_PER_LEG)
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    ds = (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / duration
    return t0 + tau * duration, a + np.outer(s, b - a), np.outer(ds, b - a)


def _path(points: list[FloatArray]) -> Trajectory:
    ts, xs, vs = [], [], []
    t0 = 0.0
    legs = [(a, b) for a, b in zip(points[:-1], points[1:], strict=True) if np.linalg.norm(b - a) > 1e-4]
    for k, (a, b) in enumerate(legs):
        t, x, v = _leg(a, b, t0)
        skip = 0 if k == 0 else 1  # each leg starts where the last one stopped
        ts.append(t[skip:])
        xs.append(x[skip:])
        vs.append(v[skip:])
        t0 = float(t[-1])
    return Trajectory(t=np.concatenate(ts), x=np.concatenate(xs), v=np.concatenate(vs))


def approach_path(x_now: FloatArray, context: Context) -> Trajectory | None:
    """The approach from the TCP at ``x_now`` (m) to ``context.start``; None when it is already there."""
    start = np.asarray(context.start, dtype=float)
    x_now = np.asarray(x_now, dtype=float)
    if np.linalg.norm(start - x_now) < AT_START_M:
        return None
    obstacle_top = float(context.obstacle_center[2]) + context.obstacle_radius + OBSTACLE_CLEARANCE_M
    travel = min(max(float(x_now[2]), float(start[2]), obstacle_top), GRIPPER_DOWN_REACH.z_max - 0.02)
    up = np.array([x_now[0], x_now[1], max(travel, x_now[2])])
    over = np.array([start[0], start[1], max(travel, start[2])])
    for points in ([x_now, up, over, start], [x_now, start]):
        path = _path(points)
        margin = GRIPPER_DOWN_REACH.margin(path.x)
        if margin.min() >= 0.0:
            return path
    raise UnreachableTargetError(
        f"the approach from ({x_now[0]:.3f}, {x_now[1]:.3f}, {x_now[2]:.3f}) to the start", float(-margin.min())
    )
