"""The analysis as tidy CSV tables: one row per statistic, per test, per observation.

- ``summary.csv``: every descriptive statistic — ``part, measure, scenario, group, n, mean, sd,
  median, min, max, note`` (``group`` is the statement, trajectory source or TLX scale);
- ``tests.csv``: experiment 2's Friedman and Wilcoxon tests per scenario;
- ``excluded.csv``: who was left out of which part, and why;
- the values behind them: ``e1_effort.csv`` (participant × scenario), ``e1_likert.csv``,
  ``e1_tlx.csv`` and ``e2_trajectories.csv`` (participant × scenario × trajectory).

Empty cells are values that do not exist or could not be computed (the ``note`` says why).

Example:
    >>> from app.domain.analysis.study import analyse
    >>> from app.domain.analysis.source import Participant, StudyData
    >>> analysis = analyse(StudyData.empty(participants=(Participant("A", 0, "study", "done", "scenario-1"),)))
    >>> tables = summary_tables(analysis)
    >>> sorted(tables)[:3], tables["excluded"]
    (['e1_effort', 'e1_likert', 'e1_tlx'], [])
    >>> tables["summary"][0]["measure"], tables["summary"][0]["n"]
    ('feedback', 1)
"""

from __future__ import annotations

import csv
import os
from typing import Any

from app.domain.analysis.describe import Summary
from app.domain.analysis.study import Analysis
from app.domain.protocol import TLX_SCALES

SUMMARY_COLUMNS = ["part", "measure", "scenario", "group", "n", "mean", "sd", "median", "min", "max", "note"]
TEST_COLUMNS = [
    "scenario",
    "test",
    "comparison",
    "n",
    "n_nonzero",
    "statistic",
    "p",
    "p_holm",
    "effect_size",
    "kendall_w",
    "note",
]
COLUMNS = {
    "summary": SUMMARY_COLUMNS,
    "tests": TEST_COLUMNS,
    "excluded": ["participant", "part", "reason"],
    "e1_effort": [
        "participant",
        "scenario",
        "feedback",
        "corrections",
        "interaction_time_s",
        "wall_time_s",
        "velocity_time_s",
    ],
    "e1_likert": ["participant", "scenario", "plan", "plan_id", "statement", "value"],
    "e1_tlx": ["participant", *TLX_SCALES, "raw_tlx"],
    "e2_trajectories": [
        "participant",
        "scenario",
        "source",
        "position",
        "training_scenario",
        "distance_error",
        "feature_error_height",
        "feature_error_obstacle_distance",
        "feature_error_obstacle_side",
        "rating",
    ],
}


def summary_tables(analysis: Analysis) -> dict[str, list[dict[str, Any]]]:
    """Every table of the module, by name (rows as dicts keyed by :data:`COLUMNS`)."""
    e1, e2 = analysis.experiment1, analysis.experiment2
    rows: list[dict[str, Any]] = []

    def add(part: str, measure: str, scenario: str, group: str, s: Summary) -> None:
        rows.append({"part": part, "measure": measure, "scenario": scenario, "group": group, **s.to_dict()})

    for measure in ("feedback", "corrections", "interaction_time_s", "wall_time_s"):
        for scenario, s in getattr(e1, measure).items():
            add("experiment1", measure, scenario, "", s)
    add("experiment1", "interaction_time_s", "all", "", e1.interaction_time_all_s)
    for measure in ("likert_first", "likert_last"):
        for scenario, by_statement in getattr(e1, measure).items():
            for statement, s in by_statement.items():
                add("experiment1", measure, scenario, statement, s)
    for scale, s in e1.tlx.items():
        add("experiment1", "tlx", "", scale, s)
    for scenario, by_source in e2.distance_error.items():
        for source, s in by_source.items():
            add("experiment2", "distance_error", scenario, source, s)
    for scenario, per_source in e2.feature_errors.items():
        for source, by_pref in per_source.items():
            for pref, s in by_pref.items():
                add("experiment2", f"feature_error_{pref}", scenario, source, s)
    for scenario, by_source in e2.likert.items():
        for source, s in by_source.items():
            add("experiment2", "likert", scenario, source, s)
    return {
        "summary": rows,
        "tests": _tests(analysis),
        "excluded": [e.to_dict() for e in analysis.cohort.excluded],
        "e1_effort": [vars(e) for e in e1.effort],
        "e1_likert": [vars(a) for a in e1.likert],
        "e1_tlx": [{"participant": p, **scales} for p, scales in e1.tlx_answers],
        "e2_trajectories": [x.to_dict() for x in e2.shown],
    }


def _tests(analysis: Analysis) -> list[dict[str, Any]]:
    out = []
    for scenario, tests in analysis.experiment2.tests.items():
        out.append({"scenario": scenario, "test": "friedman", "comparison": "all three", **tests["friedman"].to_dict()})
        for name, result in tests["wilcoxon"].items():
            out.append({"scenario": scenario, "test": "wilcoxon", "comparison": name, **result.to_dict()})
    return out


def write_tables(analysis: Analysis, out_dir: str) -> list[str]:
    """Write every table as ``<name>.csv`` into ``out_dir``; the paths written."""
    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for name, rows in summary_tables(analysis).items():
        path = os.path.join(out_dir, f"{name}.csv")
        with open(path, "w", newline="", encoding="utf-8") as fh:
            writer = csv.DictWriter(fh, fieldnames=COLUMNS[name], restval="", extrasaction="raise")
            writer.writeheader()
            writer.writerows({k: _cell(v) for k, v in row.items()} for row in rows)
        paths.append(path)
    return paths


def _cell(value: Any) -> Any:
    """``None`` as an empty cell; floats written in full (``repr``) so a reader gets the same number."""
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)
    return value
