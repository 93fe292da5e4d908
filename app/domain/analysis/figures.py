"""The analysis's PNG figures, drawn as the paper's: every participant's value as a cross, the
mean as a dot and the sample sd as an error bar (matplotlib, headless Agg backend).

- ``fig_a_feedback.png`` — experiment 1's feedback count until satisfied, per scenario (Fig. A);
- ``fig_b_likert_first.png`` / ``likert_last.png`` — the three statements for the first / last
  trajectory of every scenario (Fig. B);
- ``interaction_time.png`` — hands-on time and wall time until satisfied, per scenario;
- ``tlx.png`` — NASA-TLX per scale and the raw TLX;
- ``e2_distance_error.png`` — experiment 2's normalised distance error per scenario and trajectory;
- ``e2_spider.png`` — mean feature-count error per path preference (one polygon per trajectory);
- ``e2_likert.png`` — "The robot adhered to the demonstrated preferences" per trajectory.

Example:
    >>> import os, tempfile
    >>> from app.domain.analysis.study import analyse
    >>> from app.domain.analysis.source import Participant, StudyData
    >>> analysis = analyse(StudyData.empty(participants=(Participant("A", 0, "study", "done", "scenario-1"),)))
    >>> with tempfile.TemporaryDirectory() as out:
    ...     paths = draw_figures(analysis, out)
    ...     [os.path.basename(p) for p in paths][:2], all(os.path.getsize(p) > 0 for p in paths)
    (['fig_a_feedback.png', 'fig_b_likert_first.png'], True)
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence

import matplotlib

matplotlib.use("Agg")  # no display: analysis runs headless and in CI

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from app.domain.analysis.experiment1 import Experiment1  # noqa: E402
from app.domain.analysis.experiment2 import Experiment2  # noqa: E402
from app.domain.analysis.study import Analysis  # noqa: E402
from app.domain.export import PATH_PREFERENCES  # noqa: E402
from app.domain.protocol import E1_STATEMENTS, LIKERT_MAX, LIKERT_MIN, PRESENTED, SCENARIOS, TLX_SCALES  # noqa: E402

# the paper's colours (its Fig. "trajs"): the robot's own trajectory green, the dummies light and dark blue
SOURCE_COLOURS = dict(zip(PRESENTED, ("#2ca02c", "#7fb3e6", "#0b3d91"), strict=True))
ONE_SERIES = "#1f3b99"  # figures with a single series
STATEMENT_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c")
DPI = 120
JITTER = 0.06  # x spread of the crosses (in group widths) so equal values stay visible


def points_mean_sd(ax: Axes, x: float, values: Sequence[float], colour: str, label: str | None = None) -> None:
    """One group at ``x``: crosses for the values (jittered), a dot at the mean, an sd error bar.

    Example:
        >>> fig, ax = plt.subplots()
        >>> points_mean_sd(ax, 0.0, [1, 2, 2, 3], "#1f3b99", "scenario-1")
        >>> len(ax.collections) > 0
        True
        >>> plt.close(fig)
    """
    a = np.asarray(values, dtype=float)
    if a.size == 0:
        ax.plot([], [], "o", color=colour, label=label)
        return
    spread = JITTER * (np.arange(a.size) - (a.size - 1) / 2) / max(a.size - 1, 1) * 2
    ax.scatter(x + spread, a, marker="x", color=colour, alpha=0.7, linewidths=1.2, zorder=2)
    sd = float(np.std(a, ddof=1)) if a.size > 1 else 0.0
    ax.errorbar(
        [x + 0.12], [a.mean()], yerr=[sd], fmt="o", color=colour, capsize=4, markersize=7, zorder=3, label=label
    )


def _grouped(
    ax: Axes,
    categories: Sequence[str],
    series: Sequence[str],
    colours: Sequence[str],
    values: Callable[[str, str], Sequence[float]],
) -> None:
    """Groups side by side: one per category on the x axis, one offset series within each."""
    width = 0.8 / max(len(series), 1)
    for j, (name, colour) in enumerate(zip(series, colours, strict=True)):
        for i, category in enumerate(categories):
            points_mean_sd(
                ax, i + (j - (len(series) - 1) / 2) * width, values(category, name), colour, name if i == 0 else None
            )
    ax.set_xticks(range(len(categories)), [c.replace("scenario-", "Scenario ") for c in categories])
    ax.grid(axis="y", alpha=0.3)


def _likert_axis(ax: Axes) -> None:
    ax.set_ylim(LIKERT_MIN - 0.5, LIKERT_MAX + 0.5)
    ax.set_yticks(range(LIKERT_MIN, LIKERT_MAX + 1))


def _save(fig: Figure, out_dir: str, name: str, n: int, bottom: float = 0.0) -> str:
    """Write ``fig`` as ``out_dir/name`` with its ``n`` in the corner; ``bottom``: room kept for a figure legend."""
    fig.text(0.99, 0.01, f"n = {n}", ha="right", va="bottom", fontsize=8, color="#555555")
    fig.tight_layout(rect=(0.0, bottom, 1.0, 1.0))
    path = os.path.join(out_dir, name)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def feedback_figure(e1: Experiment1, out_dir: str) -> str:
    """Fig. A: feedback given until satisfied (scenario 1's training demonstration counts)."""
    fig, ax = plt.subplots(figsize=(5, 3.6))
    for i, s in enumerate(SCENARIOS):
        points_mean_sd(ax, i, [e.feedback for e in e1.effort if e.scenario == s], ONE_SERIES)
    ax.set_xticks(range(len(SCENARIOS)), [s.replace("scenario-", "Scenario ") for s in SCENARIOS])
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))  # counts: no half demonstrations on the axis
    ax.set_ylabel("feedback given (demonstrations)")
    ax.set_title("Experiment 1: feedback until satisfied")
    ax.set_ylim(bottom=-0.3)
    ax.grid(axis="y", alpha=0.3)
    return _save(fig, out_dir, "fig_a_feedback.png", len(e1.participants))


def likert1_figure(e1: Experiment1, out_dir: str, which: str) -> str:
    """Fig. B (``which="first"``) or the same for the last trajectory of every scenario."""
    fig, ax = plt.subplots(figsize=(7.5, 4))

    def values(scenario: str, statement: str) -> list[int]:
        return [a.value for a in e1.likert if a.scenario == scenario and a.plan == which and a.statement == statement]

    _grouped(ax, SCENARIOS, E1_STATEMENTS, STATEMENT_COLOURS, values)
    _likert_axis(ax)
    ax.set_ylabel("rating (1 = strongly disagree, 7 = strongly agree)")
    ax.set_title(f"Experiment 1: ratings of the {which} trajectory in every scenario")
    ax.legend(fontsize=7, loc="lower left")
    name = "fig_b_likert_first.png" if which == "first" else "likert_last.png"
    return _save(fig, out_dir, name, len(e1.participants))


def interaction_time_figure(e1: Experiment1, out_dir: str) -> str:
    """Hands-on time (summed demonstration durations) and wall time until satisfied."""
    fig, axes = plt.subplots(1, 2, figsize=(8, 3.6))
    for ax, field, title in (
        (axes[0], "interaction_time_s", "hands on the robot (demonstrations)"),
        (axes[1], "wall_time_s", "wall time, first step to Continue"),
    ):
        for i, s in enumerate(SCENARIOS):
            values = [getattr(e, field) for e in e1.effort if e.scenario == s and getattr(e, field) is not None]
            points_mean_sd(ax, i, values, ONE_SERIES)
        ax.set_xticks(range(len(SCENARIOS)), [s.replace("scenario-", "Scenario ") for s in SCENARIOS])
        ax.set_ylabel("s")
        ax.set_title(title, fontsize=10)
        ax.set_ylim(bottom=0)
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle("Experiment 1: interaction time until satisfied")
    return _save(fig, out_dir, "interaction_time.png", len(e1.participants))


def tlx_figure(e1: Experiment1, out_dir: str) -> str:
    """NASA-TLX after experiment 1: each scale (0-100) and the raw TLX."""
    fig, ax = plt.subplots(figsize=(7, 3.6))
    scales = (*TLX_SCALES, "raw_tlx")
    for i, k in enumerate(scales):
        colour = "#444444" if k == "raw_tlx" else ONE_SERIES
        points_mean_sd(ax, i, [scales_[k] for _, scales_ in e1.tlx_answers], colour)
    ax.set_xticks(range(len(scales)), [k.replace("raw_tlx", "raw TLX") for k in scales])
    ax.set_ylim(-5, 105)
    ax.set_ylabel("workload (0 = very low, 100 = very high)")
    ax.set_title("NASA-TLX after experiment 1")
    ax.grid(axis="y", alpha=0.3)
    return _save(fig, out_dir, "tlx.png", len(e1.tlx_answers))


def distance_error_figure(e2: Experiment2, out_dir: str) -> str:
    """Experiment 2's normalised distance error per scenario and trajectory (the paper's Table)."""
    fig, ax = plt.subplots(figsize=(7, 3.8))

    def values(scenario: str, source: str) -> list[float]:
        return [
            x.distance_error
            for x in e2.shown
            if x.scenario == scenario and x.source == source and x.distance_error is not None
        ]

    _grouped(ax, SCENARIOS, PRESENTED, [SOURCE_COLOURS[s] for s in PRESENTED], values)
    ax.set_ylim(bottom=0)
    ax.set_ylabel("distance error / start–goal distance")
    ax.set_title("Experiment 2: distance to the ground-truth mean")
    ax.legend(fontsize=8)
    return _save(fig, out_dir, "e2_distance_error.png", len(e2.participants))


def spider_figure(e2: Experiment2, out_dir: str) -> str:
    """The spider plot: mean feature-count error per path preference, one polygon per trajectory."""
    fig, axes = plt.subplots(1, len(SCENARIOS), figsize=(11, 4.4), subplot_kw={"projection": "polar"})
    angles = np.linspace(0, 2 * np.pi, len(PATH_PREFERENCES), endpoint=False)
    top = max(
        [s.mean for d in e2.feature_errors.values() for by in d.values() for s in by.values() if s.mean is not None],
        default=1.0,
    )
    for ax, scenario in zip(axes, SCENARIOS, strict=True):
        for source in PRESENTED:
            means = [e2.feature_errors[scenario][source][k].mean for k in PATH_PREFERENCES]
            r = np.array([m if m is not None else np.nan for m in means])
            ring = np.append(angles, angles[0])
            ax.plot(ring, np.append(r, r[0]), "o-", color=SOURCE_COLOURS[source], label=source, linewidth=1.5)
            ax.fill(ring, np.append(r, r[0]), color=SOURCE_COLOURS[source], alpha=0.12)
        ax.set_xticks(angles, [k.replace("_", " ") for k in PATH_PREFERENCES], fontsize=8)
        ax.set_ylim(0, top * 1.1 if top > 0 else 1.0)
        ax.set_title(scenario.replace("scenario-", "Scenario "), fontsize=10, pad=14)
        ax.tick_params(axis="y", labelsize=7)
        ax.set_rlabel_position(100)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(PRESENTED), fontsize=8)
    fig.suptitle("Experiment 2: feature-count error per path preference (smaller is better)")
    return _save(fig, out_dir, "e2_spider.png", len(e2.participants), bottom=0.08)


def likert2_figure(e2: Experiment2, out_dir: str) -> str:
    """Experiment 2's ratings of adherence to the demonstrated preferences, per trajectory."""
    fig, ax = plt.subplots(figsize=(7, 3.8))

    def values(scenario: str, source: str) -> list[int]:
        return [x.rating for x in e2.shown if x.scenario == scenario and x.source == source and x.rating is not None]

    _grouped(ax, SCENARIOS, PRESENTED, [SOURCE_COLOURS[s] for s in PRESENTED], values)
    _likert_axis(ax)
    ax.set_ylabel("rating (1-7)")
    ax.set_title('Experiment 2: "The robot adhered to the demonstrated preferences"')
    ax.legend(fontsize=8, loc="lower left")
    return _save(fig, out_dir, "e2_likert.png", len(e2.participants))


def draw_figures(analysis: Analysis, out_dir: str) -> list[str]:
    """Every figure of the module into ``out_dir`` (created if needed); the paths written."""
    os.makedirs(out_dir, exist_ok=True)
    e1, e2 = analysis.experiment1, analysis.experiment2
    return [
        feedback_figure(e1, out_dir),
        likert1_figure(e1, out_dir, "first"),
        likert1_figure(e1, out_dir, "last"),
        interaction_time_figure(e1, out_dir),
        tlx_figure(e1, out_dir),
        distance_error_figure(e2, out_dir),
        spider_figure(e2, out_dir),
        likert2_figure(e2, out_dir),
    ]
