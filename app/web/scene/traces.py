"""Trajectories drawn in the scene: the plan coloured by speed with time markers, and traces.

A plan is drawn as in the paper's figures: a line whose colour runs from blue (slow) to red
(fast), with a dot every :data:`MARKER_INTERVAL_S` seconds, so dots crowd where the robot slows.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import viser

from planner import Trajectory

# 0.25 s between markers: at a typical 0.2 m/s they sit 5 cm apart, easy to count by eye.
MARKER_INTERVAL_S = 0.25
# Colour scale top: the planner's speeds stay below ~0.5 m/s; faster saturates red.
SPEED_SCALE_MAX = 0.5
SLOW = np.array([40.0, 90.0, 230.0])
FAST = np.array([230.0, 40.0, 40.0])
DEMO_COLOR = (255, 150, 0)
EXECUTED_COLOR = (150, 60, 200)
GUIDE_COLOR = (120, 120, 120)  # the straight start→goal line a velocity demonstration moves along
_COLORS = {"demo": DEMO_COLOR, "executed": EXECUTED_COLOR, "guide": GUIDE_COLOR}


def speeds(traj: Trajectory) -> np.ndarray:
    """Speed ‖ẋ‖ (m/s) per sample: the given velocities, else finite differences of x over t."""
    if traj.v is not None:
        return np.linalg.norm(traj.v, axis=1)
    return np.linalg.norm(np.gradient(traj.x, traj.t, axis=0), axis=1)


def speed_colors(v: np.ndarray) -> np.ndarray:
    """RGB uint8 per speed: linear blend SLOW → FAST over [0, SPEED_SCALE_MAX] m/s."""
    a = np.clip(np.asarray(v, dtype=float) / SPEED_SCALE_MAX, 0.0, 1.0)[:, None]
    return ((1 - a) * SLOW + a * FAST).astype(np.uint8)


def line_segments(x: np.ndarray) -> np.ndarray:
    """Polyline points (N, 3) → line segments (N−1, 2, 3) for ``add_line_segments``."""
    x = np.asarray(x, dtype=float)
    return np.stack([x[:-1], x[1:]], axis=1)


def time_markers(traj: Trajectory, interval: float = MARKER_INTERVAL_S) -> np.ndarray:
    """Positions at t0, t0 + interval, … (linear interpolation), and the final sample."""
    times = np.arange(traj.t[0], traj.t[-1], interval)
    marks = np.stack([np.interp(times, traj.t, traj.x[:, k]) for k in range(3)], axis=1)
    return np.vstack([marks, traj.x[-1:]])


@dataclass
class TraceView:
    """The plan, the live demonstration trace and the executed trace under ``/traces``.

    Example:
        >>> from planner import Weights, load_scenario, plan
        >>> context = load_scenario("scenario-1")
        >>> view = TraceView(client.scene)
        >>> view.show_plan(plan(context, Weights()).trajectory)   # blue (slow) to red (fast), dots every 0.25 s
        >>> view.show_trace("demo", np.stack([context.start, context.goal]))
        >>> view.extend_trace("executed", np.stack([context.start, context.goal]))   # live: only new points are sent
        >>> view.hide_plan()
    """

    scene: viser.SceneApi
    _live: dict[str, list[Any]] = field(default_factory=dict)  # per trace: the handles of its appended pieces
    _drawn: dict[str, int] = field(default_factory=dict)  # per trace: how many of its points are drawn

    def show_plan(self, traj: Trajectory) -> None:
        """Draw the plan coloured by speed (per segment: the mean of its end speeds) with time markers."""
        v = speeds(traj)
        colors = speed_colors(v)
        seg_colors = np.stack([colors[:-1], colors[1:]], axis=1)
        self.scene.add_line_segments("/traces/plan", line_segments(traj.x), seg_colors, thickness=0.012)
        # Small light dots on the coloured line: they count time without hiding the speed colour.
        self.scene.add_point_cloud(
            "/traces/plan_markers", time_markers(traj), (245, 245, 245), point_size=0.009, point_shape="circle"
        )

    def hide_plan(self) -> None:
        """Remove the plan line and its markers."""
        for name in ("/traces/plan", "/traces/plan_markers"):
            self.scene.add_frame(name, show_axes=False)  # replacing by an empty frame removes it

    def show_trace(self, which: str, points: np.ndarray) -> None:
        """Draw ``which`` ("demo", "executed" or "guide") as a thin polyline; fewer than 2 points clears it."""
        self._clear_live(which)
        color = _COLORS[which]
        name = f"/traces/{which}"
        if len(points) < 2:
            self.scene.add_frame(name, show_axes=False)
            return
        self.scene.add_line_segments(name, line_segments(points), color, thickness=0.005)

    def extend_trace(self, which: str, points: np.ndarray) -> None:
        """Draw a growing trace live: ``points`` is the whole trace so far, and only the segments
        after the points already drawn are sent, as one new piece (a 2-minute recording at 6 Hz sends
        each point once, not the whole line 720 times). Fewer points than drawn starts it anew."""
        drawn = self._drawn.get(which, 0)
        if len(points) < drawn:
            self._clear_live(which)
            drawn = 0
        if len(points) < 2 or len(points) == drawn:
            return
        new = np.asarray(points[max(drawn - 1, 0) :], dtype=float)  # from the last drawn point on: no gap
        pieces = self._live.setdefault(which, [])
        name = f"/traces/{which}-live/{len(pieces)}"
        pieces.append(self.scene.add_line_segments(name, line_segments(new), _COLORS[which], thickness=0.005))
        self._drawn[which] = len(points)

    def _clear_live(self, which: str) -> None:
        for piece in self._live.pop(which, []):
            piece.remove()
        self._drawn.pop(which, None)
