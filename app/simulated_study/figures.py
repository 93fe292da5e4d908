"""The study's PNG figures (matplotlib, headless Agg backend).

- :func:`top_view`: trajectories seen from above, markers at equal time intervals (close markers =
  slow) and line width proportional to the inverse of the normalised speed (thick = slow), as in
  the paper's comparison figures.
- :func:`spider`: experiment 2's feature-count errors per path preference (smaller is better).
- :func:`feedback_counts`: experiment 1's corrections until satisfied, per scenario.
- :func:`kept_by_shift`: the comparison's share of random scenes that keep the velocity
  preference, per method and obstacle phase-shift bin.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import matplotlib

matplotlib.use("Agg")  # no display: the study runs headless and in CI

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

from app.simulated_study.experiment2 import DUMMIES  # noqa: E402
from planner import Context, Trajectory  # noqa: E402

# One colour per method, as in the paper (ours dark blue, PHI red/purple, DMP yellow, demo green).
STYLES: dict[str, tuple[str, str]] = {
    "demonstration": ("#2ca02c", "D"),
    "ours": ("#1f3b99", "o"),
    "dmp": ("#d4a017", "s"),
    "phi": ("#d62728", "+"),
    "phi_ours": ("#8e44ad", "x"),
    "phi_tau_0.45": ("#d62728", "."),
    "optimized": ("#1f3b99", "o"),
    **dict(zip(DUMMIES, (("#7fb3e6", "^"), ("#0b5394", "v")), strict=True)),
    "ground_truth": ("#2ca02c", "D"),
}
MARKER_DT = 0.25  # s between markers: 4 per second of motion
WIDTH_RANGE = (0.8, 5.0)  # points: line width of the fastest and of the slowest motion


@dataclass(frozen=True)
class Panel:
    """One top-view panel: a scene and the trajectories drawn in it (by method name).

    A method name in :data:`STYLES` gives the trajectory its colour and marker; any other is grey.

    Example:
        >>> import os, tempfile
        >>> from planner import Weights, load_scenario, plan
        >>> context = load_scenario("scenario-1")
        >>> panel = Panel("scenario-1", context, {"ours": plan(context, Weights()).trajectory})
        >>> with tempfile.TemporaryDirectory() as out:
        ...     top_view([panel], os.path.join(out, "top.png"))
        ...     with open(os.path.join(out, "top.png"), "rb") as png:
        ...         png.read(4)[1:]   # the PNG signature
        b'PNG'
    """

    title: str
    context: Context
    trajectories: Mapping[str, Trajectory]


def _speed_widths(traj: Trajectory) -> np.ndarray:
    """Per-segment line width ∝ inverse normalised speed, clipped to :data:`WIDTH_RANGE`."""
    seg = np.linalg.norm(np.diff(traj.x, axis=0), axis=1) / np.diff(traj.t)
    inverse = seg.mean() / np.maximum(seg, 1e-3)
    lo, hi = WIDTH_RANGE
    return np.clip(lo + (hi - lo) * (inverse - 0.5) / 2.5, lo, hi)


def _draw_trajectory(ax: Axes, name: str, traj: Trajectory) -> None:
    colour, marker = STYLES.get(name, ("#555555", "."))
    xy = traj.x[:, [1, 0]] * np.array([-1.0, 1.0])  # seen from above: y (left) to the left, x up
    segments = list(np.stack([xy[:-1], xy[1:]], axis=1))  # one (2, 2) array per segment
    ax.add_collection(LineCollection(segments, linewidths=_speed_widths(traj), colors=colour, alpha=0.85))
    t_marks = np.arange(traj.t[0], traj.t[-1] + 1e-9, MARKER_DT)
    marks = np.column_stack([np.interp(t_marks, traj.t, xy[:, i]) for i in range(2)])
    ax.plot(marks[:, 0], marks[:, 1], linestyle="none", marker=marker, markersize=3.5, color=colour, label=name)


def _draw_scene(ax: Axes, ctx: Context, near_distance: float | None) -> None:
    def flip(p: np.ndarray) -> tuple[float, float]:
        return (-float(p[1]), float(p[0]))

    ax.add_patch(Circle(flip(ctx.obstacle_center), ctx.obstacle_radius, color="black", alpha=0.8))
    if near_distance is not None:
        ax.add_patch(Circle(flip(ctx.obstacle_center), near_distance, fill=False, linestyle="--", color="black"))
    ax.plot(*flip(ctx.robot_base), marker="o", markersize=12, color="c", linestyle="none")
    ax.plot(*flip(ctx.start), marker="o", markersize=8, color="green", linestyle="none")
    ax.plot(*flip(ctx.goal), marker="o", markersize=8, color="blue", linestyle="none")
    ax.set_aspect("equal")
    ax.set_xlim(-0.8, 0.8)
    ax.set_ylim(-0.05, 0.9)
    ax.set_xlabel("−y (m)")
    ax.set_ylabel("x (m)")


def top_view(panels: Sequence[Panel], path: str, near_distance: float | None = None, columns: int = 5) -> None:
    """Write a grid of top-view panels to ``path`` (PNG)."""
    if not panels:
        raise ValueError("top_view needs at least one panel")
    columns = min(columns, len(panels))
    rows = int(np.ceil(len(panels) / columns))
    fig, axes = plt.subplots(rows, columns, figsize=(3.6 * columns, 3.2 * rows), squeeze=False)
    for ax, panel in zip(axes.flat, panels, strict=False):  # the grid's last row may have spare axes
        _draw_scene(ax, panel.context, near_distance)
        for name, traj in panel.trajectories.items():
            _draw_trajectory(ax, name, traj)
        ax.set_title(panel.title, fontsize=9)
    for ax in list(axes.flat)[len(panels) :]:
        ax.axis("off")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=max(1, len(labels)), fontsize=8)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def spider(errors: Mapping[str, Mapping[str, Mapping[str, float]]], path: str) -> None:
    """Radar chart per scenario: ``errors[scenario][trajectory][preference]`` (mean |ΔΦ|)."""
    scenarios = list(errors)
    if not scenarios:
        raise ValueError("spider needs at least one scenario")
    prefs = list(next(iter(next(iter(errors.values())).values())))
    angles = np.linspace(0, 2 * np.pi, len(prefs), endpoint=False)
    fig, axes = plt.subplots(
        1, len(scenarios), subplot_kw={"projection": "polar"}, figsize=(4.2 * len(scenarios), 4.2), squeeze=False
    )
    for ax, scenario in zip(axes.flat, scenarios, strict=True):  # one polar axes per scenario
        for name, per_pref in errors[scenario].items():
            colour, marker = STYLES.get(name, ("#555555", "."))
            values = np.array([per_pref[p] for p in prefs])
            closed = np.append(angles, angles[0]), np.append(values, values[0])
            ax.plot(*closed, color=colour, marker=marker, label=name)
            ax.fill(*closed, color=colour, alpha=0.12)
        ax.set_xticks(angles)
        ax.set_xticklabels([p.replace("_", " ") for p in prefs], fontsize=8)
        ax.set_title(scenario, fontsize=10)
    axes.flat[0].legend(loc="upper right", bbox_to_anchor=(1.35, 1.15), fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def feedback_counts(counts: Mapping[str, Sequence[int]], path: str, seed: int = 0) -> None:
    """Mean ± SD of the feedback count per scenario, with every participant as a jittered cross."""
    if not counts:
        raise ValueError("feedback_counts needs at least one scenario")
    rng = np.random.default_rng(seed)  # jitter only: a fixed seed keeps the PNG reproducible
    fig, ax = plt.subplots(figsize=(5, 3.5))
    for i, per_participant in enumerate(counts.values()):
        values = np.asarray(per_participant, dtype=float)
        ax.plot(i + rng.uniform(-0.12, 0.12, values.size), values, "x", color="grey")
        ax.errorbar(i, values.mean(), yerr=values.std(), fmt="o", color="#1f3b99", capsize=5)
    ax.set_xticks(range(len(counts)))
    ax.set_xticklabels(list(counts))
    ax.set_ylabel("feedback until satisfied")
    ax.set_ylim(bottom=0)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def kept_by_shift(rates: Mapping[str, Mapping[str, tuple[int, int]]], path: str) -> None:
    """Grouped bars: ``rates[method][bin] = (kept, judged)``; each bar is kept / judged, labelled."""
    if not rates or not any(rates.values()):
        raise ValueError("kept_by_shift needs at least one method with one bin")
    methods, bins = list(rates), list(next(iter(rates.values())))
    width = 0.8 / len(methods)
    fig, ax = plt.subplots(figsize=(1.6 + 1.8 * len(bins), 3.6))
    for j, method in enumerate(methods):
        kept, judged = (np.array([rates[method][b][k] for b in bins], dtype=float) for k in (0, 1))
        share = np.divide(kept, judged, out=np.zeros_like(kept), where=judged > 0)
        x = np.arange(len(bins)) + (j - (len(methods) - 1) / 2) * width
        ax.bar(x, share, width, color=STYLES.get(method, ("#555555", "."))[0], label=method)
        for xi, si, k, n in zip(x, share, kept, judged, strict=True):  # one entry per bin each
            ax.text(xi, si + 0.02, f"{int(k)}/{int(n)}", ha="center", fontsize=6)
    ax.set_xticks(range(len(bins)))
    ax.set_xticklabels([f"|shift| {b}" for b in bins])
    ax.set_ylabel("share slowing near the obstacle")
    ax.set_ylim(0, 1.15)
    ax.legend(fontsize=8, ncol=len(methods), loc="upper center")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
