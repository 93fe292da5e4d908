"""``report.md``: the analysis in the paper's order, every number with its n.

Experiment 1: feedback until satisfied (Fig. A), interaction time (hands-on and wall time), the
ratings of the first (Fig. B) and last trajectory of every scenario, NASA-TLX. Experiment 2: the
distance-error table (mean [min, max]), the feature-count errors (spider plot), the adherence
ratings and the tests. Who was left out of which part, and why, comes first.

Example:
    >>> from app.domain.analysis.study import analyse
    >>> from app.domain.analysis.source import Participant, StudyData
    >>> analysis = analyse(StudyData.empty(participants=(Participant("A", 0, "study", "e1-tlx", "scenario-1"),)))
    >>> text = report_markdown(analysis, [])
    >>> text.splitlines()[0], "| A | experiment1 | did not finish experiment 1 (stopped at e1-tlx) |" in text
    ('# Study analysis', True)
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence

from app.domain.analysis.describe import Summary
from app.domain.analysis.experiment2 import DUMMIES, OPTIMIZED, STATEMENT, comparison
from app.domain.analysis.inference import TestResult
from app.domain.analysis.study import Analysis
from app.domain.export import PATH_PREFERENCES
from app.domain.protocol import E1_STATEMENTS, PRESENTED, SCENARIOS, TLX_SCALES
from app.provenance import describe, provenance, provenance_of

SOURCE_NAMES = {"optimized": "Optimized", "dummy-1": "Dummy 1 (low)", "dummy-2": "Dummy 2 (far side)"}


def row(*cells: object) -> str:
    """One Markdown table row.

    Example:
        >>> row("a", 1)
        '| a | 1 |'
    """
    return "| " + " | ".join(str(c) for c in cells) + " |"


def header(*cells: object) -> list[str]:
    """A header row and its rule.

    Example:
        >>> header("a", "b")
        ['| a | b |', '|---|---|']
    """
    return [row(*cells), "|" + "---|" * len(cells)]


def _title(scenario: str) -> str:
    return scenario.replace("scenario-", "Scenario ")


def _msd(s: Summary, digits: int = 2) -> str:
    """``mean ± sd (n = k)``."""
    return f"{s.mean_sd(digits)} (n = {s.n})"


def _p(x: float | None) -> str:
    return "–" if x is None else f"{x:.3g}"


def _participants(analysis: Analysis) -> list[str]:
    d = analysis.to_dict()["participants"]
    lines = [
        f"Database `{analysis.data.path}` (schema version {analysis.data.schema_version}): {d['total']} participants, "
        f"{d['study']} in the study protocol, {d['free_play']} in free play. Experiment 1 analyses "
        f"**n = {len(analysis.cohort.experiment1)}**, experiment 2 **n = {len(analysis.cohort.experiment2)}** "
        "(each participant is left out only of a part they did not finish).",
        "",
        f"Analysed by {describe(provenance())}; the database was made by "
        f"{describe(provenance_of(analysis.data.meta))}.",
        "",
    ]
    if d["excluded"]:
        lines += ["**Left out**", "", *header("participant", "part", "reason")]
        lines += [row(e["participant"], e["part"], e["reason"]) for e in d["excluded"]]
        lines.append("")
    if d["forced_steps"]:
        forced = ", ".join(f"{f['participant']} ({f['step']})" for f in d["forced_steps"])
        lines += [f"Steps the experimenter ended with a forced Continue: {forced}.", ""]
    return lines


def _experiment1(analysis: Analysis) -> list[str]:
    e1 = analysis.experiment1
    lines = ["## Experiment 1: the participants' own preferences", "", "### Feedback until satisfied (Fig. A)", ""]
    lines += [
        "Path demonstrations per scenario; scenario 1's training demonstration counts, as in the paper.",
        "",
        *header("scenario", "feedback, mean ± sd (n)", "corrections, mean ± sd", "each participant"),
    ]
    for s in SCENARIOS:
        values = ", ".join(f"{e.participant} {e.feedback}" for e in e1.effort if e.scenario == s)
        lines.append(row(_title(s), _msd(e1.feedback[s]), e1.corrections[s].mean_sd(), values or "–"))
    every = e1.interaction_time_all_s
    lines += [
        "",
        "### Interaction time until satisfied",
        "",
        "*Hands-on time* (the paper's measure) is the summed duration of the path demonstrations counted above "
        "(from each one's first to its last sample); the velocity demonstration is left out, as it may come from "
        "the speed sliders. *Wall time* is what the store records: from the scenario's first step to Continue "
        "(planning, watching and rating included).",
        "",
        *header("scenario", "hands-on time (s), mean ± sd (n)", "wall time (s), mean ± sd (n)"),
    ]
    lines += [row(_title(s), _msd(e1.interaction_time_s[s], 1), _msd(e1.wall_time_s[s], 1)) for s in SCENARIOS]
    lines += [
        row("all scenarios", _msd(every, 1), "–"),
        "",
        f"On average participants spent **{every.mean_sd(1)} s** (n = {every.n} participant-scenarios) with their "
        "hands on the robot before they were satisfied (the paper: 16.5 s).",
        "",
    ]
    for which, title in (("first", "first trajectory of every scenario (Fig. B)"), ("last", "last trajectory")):
        table = e1.likert_first if which == "first" else e1.likert_last
        lines += [f"### Ratings of the {title}", "", *header("statement", *(_title(s) for s in SCENARIOS))]
        for st in E1_STATEMENTS:
            lines.append(row(st, *(f"{_msd(table[s][st])}, median {_p(table[s][st].median)}" for s in SCENARIOS)))
        lines.append("")
    lines += ["### NASA-TLX after experiment 1", "", *header("scale", "mean ± sd (n)", "median", "min", "max")]
    for k in (*TLX_SCALES, "raw_tlx"):
        stat = e1.tlx[k]
        name = "raw TLX (mean of the six)" if k == "raw_tlx" else k
        lines.append(row(name, _msd(stat, 1), _p(stat.median), _p(stat.min), _p(stat.max)))
    lines += ["", "Scales run 0-100; low is good on every scale (performance: 0 = perfect).", ""]
    return lines


def _experiment2(analysis: Analysis) -> list[str]:
    e2 = analysis.experiment2
    training = ", ".join(f"{_title(k)} {v}" for k, v in sorted(e2.training.items()))
    lines = [
        "## Experiment 2: given preferences (close side, far from the obstacle, high above the table)",
        "",
        f"Trained on: {training or '–'}.",
        "",
        "### Distance error (the paper's Table)",
        "",
        "Mean distance of the trajectory's 80 samples to the ground-truth mean, normalised by the start–goal "
        "distance: mean [min, max] (n).",
        "",
        *header("", *(_title(s) for s in SCENARIOS)),
    ]
    for src in PRESENTED:
        cells = (f"{e2.distance_error[s][src].mean_range()} (n = {e2.distance_error[s][src].n})" for s in SCENARIOS)
        lines.append(row(SOURCE_NAMES[src], *cells))
    lines += [
        "",
        "### Feature-count errors per path preference (spider plot)",
        "",
        "Feature-count error |Φ(ξ) − Φ(ξ_GT)| with the paper's features, mean ± sd (n); smaller is better.",
        "",
    ]
    lines += header("scenario", "trajectory", *(k.replace("_", " ") for k in PATH_PREFERENCES))
    for s in SCENARIOS:
        for src in PRESENTED:
            lines.append(
                row(_title(s), SOURCE_NAMES[src], *(_msd(e2.feature_errors[s][src][k], 3) for k in PATH_PREFERENCES))
            )
    lines += ["", f'### Ratings: "{STATEMENT}"', "", *header("", *(_title(s) for s in SCENARIOS))]
    for src in PRESENTED:
        lines.append(
            row(
                SOURCE_NAMES[src],
                *(f"{_msd(e2.likert[s][src])}, median {_p(e2.likert[s][src].median)}" for s in SCENARIOS),
            )
        )
    lines += ["", *_tests(analysis)]
    return lines


def _tests(analysis: Analysis) -> list[str]:
    lines = [
        "### Tests (beyond the paper)",
        "",
        "Per scenario: Friedman over the three trajectories' ratings (participants who rated all three; Kendall's W); "
        f"Wilcoxon signed-rank, two-sided, {OPTIMIZED} vs each dummy (equal pairs dropped), p Holm-corrected over the "
        "scenario's two comparisons, effect size the matched-pairs rank-biserial r (> 0: optimised rated higher).",
        "",
        *header("scenario", "test", "n", "statistic", "p", "p (Holm)", "effect size", "note"),
    ]
    for s in SCENARIOS:
        tests = analysis.experiment2.tests[s]
        f: TestResult = tests["friedman"]
        w = dict(f.extra).get("kendall_w")
        lines.append(row(_title(s), "Friedman χ²", f.n, _p(f.statistic), _p(f.p), "–", f"W = {_p(w)}", f.note or ""))
        for dummy in DUMMIES:
            r: TestResult = tests["wilcoxon"][comparison(dummy)]
            cells = (_p(r.statistic), _p(r.p), _p(r.p_holm), f"r = {_p(r.effect_size)}", r.note or "")
            lines.append(row(_title(s), f"Wilcoxon {comparison(dummy)}", r.n, *cells))
    return [*lines, ""]


def _questions(analysis: Analysis) -> list[str]:
    q = analysis.questions
    if not q.per_participant:
        return []
    lines = ["## Comparison questions", "", *header("participant", "asked", "answered", "undone", "s per answer")]
    lines += [row(p.participant, p.asked, p.answered, p.undone, _msd(p.time_to_answer_s, 1)) for p in q.per_participant]
    lines += [
        "",
        f"Answers per participant: {_msd(q.answered_per_participant, 1)}; seconds per answer: "
        f"{_msd(q.time_per_answer_s, 1)} (undone answers left out).",
        "",
    ]
    return lines


def _pushes(analysis: Analysis) -> list[str]:
    q = analysis.pushes
    if not q.per_participant:
        return []
    lines = ["## Pushes while the arm moved", "", *header("participant", "pushes", "undone", "s pushing")]
    lines += [row(p.participant, p.pushes, p.undone, f"{p.pushing_s:.1f}") for p in q.per_participant]
    lines += [
        "",
        f"Pushes per participant: {_msd(q.pushes_per_participant, 1)}; seconds pushing per participant: "
        f"{_msd(q.pushing_s_per_participant, 1)} (undone pushes left out).",
        "",
    ]
    return lines


def _figures(paths: Iterable[str]) -> list[str]:
    lines = ["## Figures", ""]
    for path in paths:
        name = os.path.basename(path)
        lines += [f"![{name}]({name})", ""]
    return lines


def report_markdown(analysis: Analysis, figures: Sequence[str]) -> str:
    """The whole report as Markdown text; ``figures`` are embedded by file name (same folder)."""
    lines = ["# Study analysis", "", *_participants(analysis)]
    lines += (
        _experiment1(analysis) + _experiment2(analysis) + _questions(analysis) + _pushes(analysis) + _figures(figures)
    )
    lines += [
        "sd is the sample standard deviation (n − 1). The tidy CSV tables next to this report hold every "
        "statistic (summary.csv, tests.csv) and the values behind them.",
        "",
    ]
    return "\n".join(lines)
