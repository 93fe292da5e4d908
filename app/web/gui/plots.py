"""uPlot charts: learned weights and their history, plan vs demonstration path and speed.

Profiles are compared over normalised arc length s ∈ [0, 1] (0 = start, 1 = goal), so a plan and
a demonstration of different durations line up point by point.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import viser
import viser.uplot as uplot

from app.web.scene.traces import speeds
from planner import Trajectory, cumulative_arc_length

PROFILE_SAMPLES = 60
_COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f")


def profile(traj: Trajectory, table_height: float, n: int = PROFILE_SAMPLES) -> tuple[np.ndarray, np.ndarray]:
    """Height above the table (m) and speed (m/s) at ``n`` equal steps of normalised arc length."""
    s = cumulative_arc_length(traj.x)
    if s[-1] <= 0:
        s = np.linspace(0.0, 1.0, len(s))
    s = s / s[-1]
    grid = np.linspace(0.0, 1.0, n)
    height = np.interp(grid, s, traj.x[:, 2] - table_height)
    return height, np.interp(grid, s, speeds(traj))


def flatten_weights(weights: dict[str, Any]) -> dict[str, float]:
    """The path weights as one number each: ``{"height": h, ..., "‖height_rbf‖": n}``.

    Scalars stay as they are; an RBF weight vector becomes its Euclidean norm, so the history
    plot keeps a handful of readable lines whatever the feature set. Velocity weights are
    plotted per speed bin instead.
    """
    path = weights.get("path", {}) if isinstance(weights, dict) else {}
    out: dict[str, float] = {}
    for key, value in path.items():
        if isinstance(value, (int, float)):
            out[key] = float(value)
        elif isinstance(value, Sequence):
            out[f"‖{key}‖"] = float(np.linalg.norm(np.asarray(value, dtype=float)))
    return out


_PLAIN_X = {"x": uplot.Scale(time=False)}  # x is an index or a fraction, not a timestamp


def _series(names: Sequence[str], x_label: str) -> tuple[uplot.Series, ...]:
    return (uplot.Series(label=x_label),) + tuple(
        uplot.Series(label=name, stroke=_COLORS[i % len(_COLORS)], width=2) for i, name in enumerate(names)
    )


@dataclass
class LearningPlots:
    """Charts of what was learned: height and speed profiles of the plan against the demonstration,
    and (``weights=True``, the experimenter's tab) the path-weight history and the velocity weights.

    Example:
        >>> from planner import Weights, load_scenario, plan
        >>> plots = LearningPlots(client.gui)
        >>> plots.show_weights([Weights().to_dict()])
        >>> context = load_scenario("scenario-1")
        >>> plots.show_profiles(plan(context, Weights()).trajectory, None, context.table_height)
        >>> len(plots.height.data)   # progress, then one height series: the plan's
        2
    """

    gui: viser.GuiApi
    weights: bool = True

    def __post_init__(self) -> None:
        with self.gui.add_folder("Learning" if self.weights else "The plan and your demonstration"):
            self.history = self._chart("Path weights per update", "update") if self.weights else None
            self.velocity = self._chart("Velocity weights (latest)", "speed bin") if self.weights else None
            self.height = self._chart("Height above table (m): plan vs demonstration", "progress")
            self.speed = self._chart("Speed (m/s): plan vs demonstration", "progress")

    def _chart(self, title: str, x_label: str) -> viser.GuiUplotHandle:
        """An empty chart (one placeholder series) that :func:`_set` fills later."""
        zero = (np.zeros(1), np.zeros(1))
        return self.gui.add_uplot(zero, _series(["-"], x_label), title=title, aspect=1.6, scales=_PLAIN_X)

    def show_weights(self, history: Sequence[dict[str, Any]]) -> None:
        """Plot each path weight over the updates so far, and the latest velocity weights per bin."""
        if not history or self.history is None or self.velocity is None:
            return
        flat = [flatten_weights(w) for w in history]
        names = sorted({k for f in flat for k in f})
        if names:
            x = np.arange(len(flat), dtype=float)
            ys = tuple(np.array([f.get(n, np.nan) for f in flat]) for n in names)
            _set(self.history, (x, *ys), _series(names, "update"))
        velocity = history[-1].get("velocity", {}) if isinstance(history[-1], dict) else {}
        bins = {k: np.asarray(v, dtype=float) for k, v in velocity.items() if isinstance(v, Sequence) and len(v)}
        if bins and len({len(v) for v in bins.values()}) == 1:
            n = len(next(iter(bins.values())))
            _set(self.velocity, (np.arange(1.0, n + 1), *bins.values()), _series(list(bins), "speed bin"))

    def show_profiles(self, plan: Trajectory | None, demo: Trajectory | None, table_height: float) -> None:
        """Height and speed along the path for the plan and the demonstration (whichever exist)."""
        named = [(name, t) for name, t in (("plan", plan), ("demonstration", demo)) if t is not None]
        if not named:
            return
        grid = np.linspace(0.0, 1.0, PROFILE_SAMPLES)
        profiles = [profile(t, table_height) for _, t in named]
        names = [name for name, _ in named]
        _set(self.height, (grid, *(p[0] for p in profiles)), _series(names, "progress"))
        _set(self.speed, (grid, *(p[1] for p in profiles)), _series(names, "progress"))


def _set(handle: viser.GuiUplotHandle, data: tuple[np.ndarray, ...], series: tuple[uplot.Series, ...]) -> None:
    # Series before data: the browser redraws on data, and by then the series count matches.
    handle.series = series
    handle.data = data
