"""Writes the study's ``report.md``, its PNG figures and its JSON files into one folder."""

from __future__ import annotations

import json
import os
from typing import Any

from app.domain.protocol import SCENARIOS
from app.provenance import describe, provenance_of
from app.simulated_study import figures, markdown
from app.simulated_study.exceptions import StudyConfigError
from app.simulated_study.experiment2 import DUMMIES, KINDS, PAPER_KIND, PAPER_RULE_KIND, PREFERENCES
from app.simulated_study.report_comparison import LABELS as METHOD_LABELS
from app.simulated_study.report_comparison import comparison_markdown, draw_comparison_figures
from planner import Trajectory, load_scenario
from planner.bench import TARGET_DISTANCE_ERROR  # the optimised plan's mean error bar, per scenario

DUMMY_1, DUMMY_2 = DUMMIES
# a baseline may keep the velocity preference by chance in a few scene runs, not in more than this share
BASELINE_VELOCITY_SHARE = 0.10
# The paper's Table (real participants): mean [min, max] normalised distance error.
PAPER_TABLE = {
    "optimized": ("0.14 [0.09, 0.18]", "0.20 [0.12, 0.27]", "0.17 [0.13, 0.24]"),
    DUMMY_1: ("0.24 [0.13, 0.34]", "0.26 [0.16, 0.38]", "0.30 [0.21, 0.41]"),
    DUMMY_2: ("0.27 [0.18, 0.33]", "0.39 [0.28, 0.47]", "0.23 [0.18, 0.28]"),
}
LABELS = {
    **METHOD_LABELS,
    "optimized": "Optimized",
    PAPER_KIND: "Optimized, paper features only",
    PAPER_RULE_KIND: "Optimized, paper's update rule",
    **{name: f"Dummy {i} ({kind.replace('_', ' ')})" for i, (name, kind) in enumerate(DUMMIES.items(), 1)},
}


def public_summary(result: dict[str, Any]) -> dict[str, Any]:
    """The ``--json`` document: the contract's keys plus experiment 1 and the settings."""
    exp2 = {
        s: {k: {f: v for f, v in row.items() if f != "per_participant"} for k, row in kinds.items()}
        for s, kinds in result["experiment2"].items()
    }
    comparison = {m: {k: v for k, v in row.items() if k != "training"} for m, row in result["comparison"].items()}
    return {
        "experiment2": exp2,
        "comparison": comparison,
        "experiment1": result["experiment1"],
        "targets": targets(result),
        "seed": result["config"]["seed"],
        "participants": result["config"]["participants"],
        **provenance_of(result),
    }


def targets(result: dict[str, Any]) -> dict[str, bool]:
    """The study's acceptance targets (the paper's claims and our error bar), each checked on this run."""
    exp2, cmp = result["experiment2"], result["comparison"]
    others = [m for m in cmp if m != "ours"]
    return {
        "ours_beats_both_dummies_everywhere": all(
            row["optimized"]["mean"] < min(row[d]["mean"] for d in DUMMIES) for row in exp2.values()
        ),
        "ours_error_at_most_0.12_everywhere": all(
            row["optimized"]["mean"] <= TARGET_DISTANCE_ERROR for row in exp2.values()
        ),
        # over every comparison demonstration: ours in every scene run, no baseline in more than 10 %
        "only_ours_keeps_velocity": _velocity_share(cmp["ours"]) == 1.0
        and all(_velocity_share(cmp[m]) <= BASELINE_VELOCITY_SHARE for m in others),
        "ours_keeps_side_in_all_scenes": cmp["ours"]["side_kept"] == cmp["ours"]["scenes"],
        "ours_keeps_side_and_velocity_in_every_repeat": all(
            cmp["ours"]["repeats"][k]["min"] == cmp["ours"]["scenes"] for k in ("side_kept", "velocity_kept")
        ),
    }


def _traj(doc: dict[str, Any]) -> Trajectory:
    return Trajectory.from_dict(doc)


def _draw_figures(result: dict[str, Any], out: str) -> dict[str, str]:
    raw = result["raw"]
    files = {
        "spider": "experiment2_spider.png",
        "feedback": "experiment1_feedback.png",
        "experiment2": "experiment2_top_view.png",
        **draw_comparison_figures(result, out),
    }
    spider = {s: {k: kinds[k]["feature_errors"] for k in KINDS} for s, kinds in result["experiment2"].items()}
    figures.spider(spider, os.path.join(out, files["spider"]))
    figures.feedback_counts(
        {s: row["feedback"] for s, row in result["experiment1"].items()}, os.path.join(out, files["feedback"])
    )
    first = raw["experiment2"][0]
    exp2_panels = [
        figures.Panel(
            f"{s} ({first['participant']}, trained on {first['training_scenario']})",
            load_scenario(s),
            {
                "ground_truth": _traj(first["scenarios"][s]["ground_truth"]),
                **{k: _traj(first["scenarios"][s][k]["trajectory"]) for k in KINDS},
            },
        )
        for s in SCENARIOS
    ]
    figures.top_view(exp2_panels, os.path.join(out, files["experiment2"]), columns=3)
    return files


def _velocity_share(row: dict[str, Any]) -> float:
    """The share of scene runs (new scenes × comparison demonstrations) that keep the velocity preference."""
    kept = sum(row["repeats"]["velocity_kept"]["per_repeat"])
    return kept / (row["repeats"]["scenes"] * row["repeats"]["repeats"])


def _velocity_over_repeats(cmp: dict[str, Any]) -> str:
    """One line: how many of the new scenes keep the velocity preference, summed over the repeats."""
    cells = [
        f"{METHOD_LABELS[m]} {sum(row['repeats']['velocity_kept']['per_repeat'])}/"
        f"{row['repeats']['scenes'] * row['repeats']['repeats']}"
        for m, row in cmp.items()
    ]
    return (
        "Only ours keeps velocity, judged over all comparison demonstrations (ours in every scene run, "
        f"no baseline in more than {BASELINE_VELOCITY_SHARE:.0%} of its runs): "
        + ", ".join(cells)
        + " (per scene and per demonstration in the comparison section)."
    )


def _fmt(row: dict[str, Any]) -> str:
    return f"{row['mean']:.3f} [{row['min']:.3f}, {row['max']:.3f}]"


def _markdown(result: dict[str, Any], files: dict[str, str]) -> str:
    """The whole report: how to reproduce it, who took part, the targets, then each study."""
    return "\n".join(
        [
            *_reproduce(result["config"]),
            f"Made by {describe(provenance_of(result))}.",
            "",
            *_participants(result["participants"]),
            *_targets(result),
            *_experiment2(result["experiment2"], files),
            *_experiment1(result["experiment1"], files),
            *comparison_markdown(result, files),
        ]
    )


def _reproduce(cfg: dict[str, Any]) -> list[str]:
    return [
        "# prefteach — the paper's studies re-run with simulated participants",
        "",
        f"Seed **{cfg['seed']}**, **{cfg['participants']}** simulated participants. Reproduce with "
        f"`prefteach study --out DIR --participants {cfg['participants']} --seed {cfg['seed']} "
        f"--repeats {cfg['repeats']} --random-scenes {cfg['random_scenes']}`: every number "
        "below except wall-clock times is a function of the seed alone (each participant draws from "
        "`numpy.random.default_rng([seed, index, stream])`, the comparison's first demonstration from "
        "`[seed, 7919]`, repeat r's person and demonstration from `[seed, 7919, r, 1]` and `[seed, 7919, r]`, "
        "its random scenes from `[seed, 31, r]`), "
        "and the same for any `--processes` (each task seeds itself; checked with 1 and 2 workers).",
        "",
    ]


def _participants(people: list[dict[str, Any]]) -> list[str]:
    return [
        "Participants demonstrate through `planner.synthetic.demonstrators` (five-via-point splines with a human-like "
        "speed profile, irregular 20–100 Hz samples and noise), not through the planner's own trajectory model.",
        "",
        "| participant | exp. 1: side, height, clearance, speed style "
        "| exp. 2: height, clearance (close side) | exp. 2 trains on |",
        "|---|---|---|---|",
        *[
            f"| {p['id']} | {p['free']['side']}, {100 * p['free']['height_m']:.0f} cm, "
            f"{100 * p['free']['clearance_m']:.0f} cm, {p['speed_style']} | "
            f"{100 * p['predefined']['height_m']:.0f} cm, {100 * p['predefined']['clearance_m']:.0f} cm | "
            f"{p['training_scenario']} |"
            for p in people
        ],
        "",
    ]


def _targets(result: dict[str, Any]) -> list[str]:
    return [
        "## Targets",
        "",
        *[f"- {'PASS' if ok else 'FAIL'} — {name.replace('_', ' ')}" for name, ok in targets(result).items()],
        "",
        _velocity_over_repeats(result["comparison"]),
        "",
    ]


def _experiment2(exp2: dict[str, Any], files: dict[str, str]) -> list[str]:
    lines = [
        "## Experiment 2 — predefined preferences (close side, far from the obstacle, high)",
        "",
        "Normalised distance error to the mean of four ground-truth demonstrations (80 arc-length samples, "
        "divided by the start–goal distance), mean [min, max] over participants; training on scenario 1 "
        "for half of them and scenario 3 for the others. The paper's values (real people) in parentheses.",
        "",
        "| | " + " | ".join(SCENARIOS) + " |",  # an empty corner cell
        "|---|" + "---|" * len(SCENARIOS),
    ]
    for kind in KINDS:
        paper = PAPER_TABLE[kind]
        lines.append(
            markdown.row(LABELS[kind], *(f"{_fmt(exp2[s][kind])} ({paper[i]})" for i, s in enumerate(SCENARIOS)))
        )
    for kind in (PAPER_KIND, PAPER_RULE_KIND):
        lines.append(markdown.row(LABELS[kind], *(_fmt(exp2[s][kind]) for s in SCENARIOS)))
    lines += [
        "",
        f"{LABELS[PAPER_KIND]}: the same learner restricted to the paper's three path features; its monotone "
        'height sigmoid cannot say "about this high" when start and goal heights differ, hence the default RBF set.',
        "",
        f"{LABELS[PAPER_RULE_KIND]}: the default features learned with the paper's update rule as published "
        "(learner 'paper') instead of the default projected learner; both learn from the one training mean here.",
        "",
        "Mean feature-count error |ΔΦ| per preference (the spider plot; smaller is better):",
        "",
        *markdown.header(["scenario", "trajectory", *PREFERENCES]),
    ]
    for s in SCENARIOS:
        for kind in KINDS:
            errors = exp2[s][kind]["feature_errors"]
            lines.append(markdown.row(s, LABELS[kind], *(f"{errors[f]:.3f}" for f in PREFERENCES)))
    return [*lines, "", f"![spider]({files['spider']})", "", f"![experiment 2 paths]({files['experiment2']})", ""]


def _experiment1(exp1: dict[str, Any], files: dict[str, str]) -> list[str]:
    lines = [
        "## Experiment 1 — free preferences: feedback until satisfied",
        "",
        "Scenario 1 counts the training step (path + separate velocity demonstration) as one feedback, as "
        "the paper did; a participant is satisfied when the plan passes on their side within 0.08 normalised "
        "error of their intended path; at most 5 corrections per scenario.",
        "",
        "| scenario | feedback (mean) | per participant | satisfied | first-plan error (mean) | speed style kept |",
        "|---|---|---|---|---|---|",
    ]
    for s, row in exp1.items():
        lines.append(
            f"| {s} | {row['feedback_mean']:.2f} | {row['feedback']} | {row['satisfied']}/{row['participants']} | "
            f"{row['first_error_mean']:.3f} | {row['speed_kept']}/{row['speed_preferences']} |"
        )
    return [*lines, "", f"![feedback]({files['feedback']})", ""]


def prepare_out(out: str) -> None:
    """Create the output folder (before the study runs, so a bad ``--out`` costs no run)."""
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as exc:
        raise StudyConfigError("out", f"cannot create folder {out!r}: {exc.strerror or exc}") from None
    if not os.access(out, os.W_OK):
        raise StudyConfigError("out", f"folder {out!r} is not writable")


def write_report(result: dict[str, Any], out: str) -> str:
    """Write ``report.md``, the figures, ``summary.json`` and ``raw.json`` into ``out``; returns the report path."""
    prepare_out(out)
    files = _draw_figures(result, out)
    path = os.path.join(out, "report.md")
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(_markdown(result, files))
    with open(os.path.join(out, "summary.json"), "w", encoding="utf-8") as fh:
        json.dump(public_summary(result), fh, indent=2)
    with open(os.path.join(out, "raw.json"), "w", encoding="utf-8") as fh:
        json.dump(result["raw"], fh)
    return path
