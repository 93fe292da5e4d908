"""`prefteach analyze` on a study taken through the real server by simulated participants.

A real ``prefteach serve`` (subprocess) gets four pilot participants through the whole protocol,
one more stopped at experiment 2's first rating (a second pilot, another prefix) and a free-play
session, all at once. Then every number ``prefteach analyze --json`` prints must equal the same
statistic recomputed here from ``prefteach export``'s CSV files with numpy and scipy only — this
module does not import the analysis code, so the two are independent computations of one spec.
"""

from __future__ import annotations

import contextlib
import csv
import hashlib
import json
import math
import os
import sqlite3
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import matplotlib.image
import numpy as np
import pytest
from scipy import stats

from app.client.headless import HeadlessClient
from app.client.server_process import ServerProcess
from app.provenance import describe, provenance

pytestmark = pytest.mark.e2e

SCENARIOS = ("scenario-1", "scenario-2", "scenario-3")
SOURCES = ("optimized", "dummy-1", "dummy-2")
E1_STATEMENTS = (
    "The robot accomplished the task well",
    "The robot understood my path preferences",
    "The robot understood my motion preferences",
)
E2_STATEMENT = "The robot adhered to the demonstrated preferences"
TLX = ("mental", "physical", "temporal", "performance", "effort", "frustration")
PREFERENCES = ("height", "obstacle_distance", "obstacle_side")
E2_STEPS = {f"e2-{s}-{k}" for s in SCENARIOS for k in ("ground-truth", "rate")}
PILOT = ["--speed", "10", "--execution-speed", "4", "--timeout", "300"]
COMPLETE = 4  # pilots through the whole protocol: enough for every statistic, few enough for CI


def _cli(*args: str, timeout: float = 900) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "app.cli.main", *args], capture_output=True, text=True, timeout=timeout
    )


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _read_csv(folder: Path) -> dict[str, list[dict[str, str]]]:
    tables = {}
    for path in folder.glob("*.csv"):
        with path.open(newline="", encoding="utf-8") as fh:
            tables[path.stem] = list(csv.DictReader(fh))
    return tables


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    root = tmp_path_factory.mktemp("analyze-pilot")
    db = root / "study.sqlite"
    t0 = time.perf_counter()
    with ServerProcess(str(db)) as server:
        pilots = [
            subprocess.Popen(
                [sys.executable, "-m", "app.cli.main", "pilot", "--url", server.url, *args, *PILOT],
                stdout=subprocess.PIPE,
                stderr=subprocess.PIPE,
                text=True,
            )
            for args in (
                ["--participants", str(COMPLETE)],
                ["--participants", "1", "--until", "e2-scenario-1-rate", "--prefix", "stopped", "--seed", "1"],
            )
        ]
        try:
            # free play is the experimenter's: in neither part of the analysis
            with HeadlessClient(server.experimenter_url, "free-1", free_play=True) as client:
                client.plan()
            for pilot in pilots:
                out, err = pilot.communicate(timeout=900)
                assert pilot.returncode == 0, out + err
        finally:
            for pilot in pilots:
                if pilot.poll() is None:
                    pilot.kill()
                    pilot.wait()
    pilot_s = time.perf_counter() - t0
    before = _digest(db)
    analysed = _cli("analyze", "--db", str(db), "--out", str(root / "analysis"), "--json")
    assert analysed.returncode == 0, analysed.stderr
    exported = _cli("export", "--db", str(db), "--out", str(root / "export"))
    assert exported.returncode == 0, exported.stderr
    print(f"pilot study {pilot_s:.0f} s", file=sys.stderr)
    return {
        "db": db,
        "unchanged": before == _digest(db),
        "doc": json.loads(analysed.stdout),
        "out": root / "analysis",
        "tables": _read_csv(root / "export"),
    }


# ---------------------------------------------------------------- the recomputation, from the CSVs
def _num(cell: str) -> float | None:
    return None if cell == "" else float(cell)


def _summary(values: list[float]) -> dict[str, Any]:
    a = np.asarray(values, dtype=float)
    if a.size == 0:
        return {"n": 0, "mean": None, "sd": None, "median": None, "min": None, "max": None, "note": "no values"}
    out = {
        "n": int(a.size),
        "mean": float(a.mean()),
        "sd": float(np.std(a, ddof=1)) if a.size > 1 else None,
        "median": float(np.median(a)),
        "min": float(a.min()),
        "max": float(a.max()),
    }
    if a.size == 1:
        out["note"] = "sd needs at least 2 values"
    return out


def _members(tables) -> tuple[list[str], list[str], list[dict[str, str]]]:
    people = sorted(tables["participants"], key=lambda r: int(r["number"]))
    e1, e2, excluded = [], [], []
    for r in people:
        p, step = r["participant"], r["step"]
        if r["mode"] != "study":
            excluded += [
                {"participant": p, "part": part, "reason": "free play"} for part in ("experiment1", "experiment2")
            ]
            continue
        if step in E2_STEPS or step == "done":
            e1.append(p)
        else:
            excluded.append(
                {"participant": p, "part": "experiment1", "reason": f"did not finish experiment 1 (stopped at {step})"}
            )
        if step == "done":
            e2.append(p)
        else:
            verb = "finish" if step in E2_STEPS else "reach"
            excluded.append(
                {"participant": p, "part": "experiment2", "reason": f"did not {verb} experiment 2 (stopped at {step})"}
            )
    return e1, e2, excluded


def _experiment1(tables, members: list[str]) -> dict[str, Any]:
    effort = []
    for p in members:
        for s in SCENARIOS:
            demos = [
                r
                for r in tables["demonstrations"]
                if r["participant"] == p and r["experiment"] == "experiment-1" and r["scenario"] == s
            ]
            path = [r for r in demos if r["kind"] != "velocity"]
            walls = [
                float(r["interaction_time_s"])
                for r in tables["feedback"]
                if r["participant"] == p and r["scenario"] == s
            ]
            effort.append(
                {
                    "participant": p,
                    "scenario": s,
                    "feedback": len(path),
                    "corrections": sum(r["purpose"] == "correction" for r in path),
                    "interaction_time_s": sum(float(r["duration_s"]) for r in path),
                    "wall_time_s": walls[-1] if walls else None,
                    "velocity_time_s": sum(float(r["duration_s"]) for r in demos if r["kind"] == "velocity"),
                }
            )
    for row in effort:  # the store's own count agrees with the one recomputed from the demonstrations
        (stored,) = [
            r for r in tables["feedback"] if r["participant"] == row["participant"] and r["scenario"] == row["scenario"]
        ]
        assert int(stored["feedback_count"]) == row["feedback"]

    def by_scenario(key: str) -> dict[str, Any]:
        return {s: _summary([e[key] for e in effort if e["scenario"] == s and e[key] is not None]) for s in SCENARIOS}

    ratings: dict[str, dict[str, dict[str, list[int]]]] = {
        w: {s: {st: [] for st in E1_STATEMENTS} for s in SCENARIOS} for w in ("first", "last")
    }
    for p in members:
        for s in SCENARIOS:
            rows = [r for r in tables["likert"] if r["participant"] == p and r["step"] == f"e1-{s}-review"]
            if not rows:
                continue
            last = max(int(r["plan_attempt"]) for r in rows)
            for which, attempt in (("first", 1), ("last", last)):
                for st in E1_STATEMENTS:
                    values = [
                        int(r["value"]) for r in rows if int(r["plan_attempt"]) == attempt and r["statement"] == st
                    ]
                    ratings[which][s][st] += values[-1:]
    tlx = [r for r in tables["tlx"] if r["participant"] in members and r["step"] == "e1-tlx"]
    tlx_rows = [{"participant": r["participant"], **{k: float(r[k]) for k in (*TLX, "raw_tlx")}} for r in tlx]
    tlx_rows.sort(key=lambda r: members.index(r["participant"]))
    return {
        "n": len(members),
        "feedback": by_scenario("feedback"),
        "corrections": by_scenario("corrections"),
        "interaction_time_s": by_scenario("interaction_time_s"),
        "wall_time_s": by_scenario("wall_time_s"),
        "interaction_time_all_scenarios_s": _summary([e["interaction_time_s"] for e in effort]),
        "likert_first": {s: {st: _summary(v) for st, v in d.items()} for s, d in ratings["first"].items()},
        "likert_last": {s: {st: _summary(v) for st, v in d.items()} for s, d in ratings["last"].items()},
        "tlx": {k: _summary([r[k] for r in tlx_rows]) for k in (*TLX, "raw_tlx")},
        "per_participant": effort,
        "tlx_per_participant": tlx_rows,
    }


def _shown(tables, members: list[str], training: dict[str, str | None]) -> list[dict[str, Any]]:
    out = []
    for p in members:
        for s in SCENARIOS:
            step = f"e2-{s}-rate"
            plans = [r for r in tables["plans"] if r["participant"] == p and r["step"] == step]
            for src in SOURCES:
                mine = sorted((r for r in plans if r["source"] == src), key=lambda r: int(r["id"]))
                if not mine:
                    continue
                plan = mine[-1]
                rated = [
                    int(r["value"])
                    for r in tables["likert"]
                    if r["participant"] == p and r["plan_id"] == plan["id"] and r["statement"] == E2_STATEMENT
                ]
                out.append(
                    {
                        "participant": p,
                        "scenario": s,
                        "source": src,
                        "position": None if plan["position"] == "" else int(plan["position"]),
                        "training_scenario": training[p],
                        "distance_error": _num(plan["distance_error"]),
                        **{f"feature_error_{k}": _num(plan[f"feature_error_{k}"]) for k in PREFERENCES},
                        "rating": rated[-1] if rated else None,
                    }
                )
    return out


def _wilcoxon(x: list[int], y: list[int]) -> dict[str, Any]:
    d = np.asarray(x, float) - np.asarray(y, float)
    out: dict[str, Any] = {"statistic": None, "p": None, "n": len(d), "p_holm": None, "effect_size": None}
    out["n_nonzero"] = int(np.count_nonzero(d))
    if len(d) < 3:
        return {**out, "note": "needs at least 3 participants"}
    if not np.any(d):
        return {**out, "note": "all ratings tied"}
    result = stats.wilcoxon(x, y)  # defaults: two-sided, zero_method="wilcox", method="auto"
    nz = d[d != 0]
    ranks = stats.rankdata(np.abs(nz))
    r = (ranks[nz > 0].sum() - ranks[nz < 0].sum()) / ranks.sum()
    return {**out, "statistic": float(result.statistic), "p": float(result.pvalue), "effect_size": float(r)}


def _tests(shown: list[dict[str, Any]], scenario: str) -> dict[str, Any]:
    table: dict[str, dict[str, int]] = {}
    for x in shown:
        if x["scenario"] == scenario and x["rating"] is not None:
            table.setdefault(x["participant"], {})[x["source"]] = x["rating"]
    complete = np.array([[row[s] for s in SOURCES] for row in table.values() if len(row) == 3], dtype=float)
    friedman: dict[str, Any] = {"statistic": None, "p": None, "n": len(complete)}
    if len(complete) < 3:
        friedman["note"] = "needs at least 3 participants"
    elif np.all(complete == complete[:, :1]):
        friedman["note"] = "all ratings tied"
    else:
        chi2, p = stats.friedmanchisquare(*complete.T)
        friedman.update(statistic=float(chi2), p=float(p), kendall_w=float(chi2) / (len(complete) * 2))
    pairs = {}
    for dummy in SOURCES[1:]:
        both = [row for row in table.values() if "optimized" in row and dummy in row]
        pairs[f"optimized vs {dummy}"] = _wilcoxon([r["optimized"] for r in both], [r[dummy] for r in both])
    ready = sorted((v["p"], k) for k, v in pairs.items() if v["p"] is not None)
    running = 0.0
    for i, (p, k) in enumerate(ready):  # Holm's step-down adjustment
        running = max(running, min(1.0, (len(ready) - i) * p))
        pairs[k]["p_holm"] = running
    return {"friedman": friedman, "wilcoxon": pairs, "holm_family": sorted(k for _, k in ready)}


def _experiment2(tables, members: list[str]) -> dict[str, Any]:
    training = {r["participant"]: r["training_scenario"] or None for r in tables["participants"]}
    shown = _shown(tables, members, training)

    def of(s: str, src: str, key: str) -> list[float]:
        return [x[key] for x in shown if x["scenario"] == s and x["source"] == src and x[key] is not None]

    counts: dict[str, int] = {}
    for p in members:
        counts[training[p] or "unknown"] = counts.get(training[p] or "unknown", 0) + 1
    return {
        "n": len(members),
        "statement": E2_STATEMENT,
        "training_scenarios": counts,
        "distance_error": {s: {src: _summary(of(s, src, "distance_error")) for src in SOURCES} for s in SCENARIOS},
        "feature_errors": {
            s: {src: {k: _summary(of(s, src, f"feature_error_{k}")) for k in PREFERENCES} for src in SOURCES}
            for s in SCENARIOS
        },
        "likert": {s: {src: _summary(of(s, src, "rating")) for src in SOURCES} for s in SCENARIOS},
        "tests": {s: _tests(shown, s) for s in SCENARIOS},
        "per_trajectory": shown,
    }


def _by_participant(rows) -> dict[str, list]:
    people: dict[str, list] = {}
    for r in sorted(rows, key=lambda r: int(r["id"])):
        people.setdefault(r["participant"], []).append(r)
    return people


def _questions(tables) -> dict[str, Any]:
    def times(rows) -> list[float]:
        return [float(r["time_to_answer_s"]) for r in rows if r["answer"] and r["undone"] == "0"]

    per = [
        {
            "participant": name,
            "asked": len(rows),
            "answered": sum(bool(r["answer"]) and r["undone"] == "0" for r in rows),
            "undone": sum(bool(r["answer"]) and r["undone"] == "1" for r in rows),
            "time_to_answer_s": _summary(times(rows)),
        }
        for name, rows in _by_participant(tables["comparisons"]).items()
    ]
    return {
        "per_participant": per,
        "answered_per_participant": _summary([p["answered"] for p in per]),
        "time_per_answer_s": _summary(times(tables["comparisons"])),
    }


def _pushes(tables) -> dict[str, Any]:
    per = [
        {
            "participant": name,
            "pushes": sum(r["undone"] == "0" for r in rows),
            "undone": sum(r["undone"] == "1" for r in rows),
            "pushing_s": round(sum(float(r["duration_s"]) for r in rows if r["undone"] == "0"), 6),
        }
        for name, rows in _by_participant(tables["pushes"]).items()
    ]
    return {
        "per_participant": per,
        "pushes_per_participant": _summary([p["pushes"] for p in per]),
        "pushing_s_per_participant": _summary([p["pushing_s"] for p in per]),
    }


def _recompute(tables, db: Path) -> dict[str, Any]:
    e1, e2, excluded = _members(tables)
    forced = [
        {"participant": r["participant"], "step": str(json.loads(r["detail"]).get("from"))}
        for r in sorted(tables["events"], key=lambda r: int(r["id"]))
        if r["kind"] == "advance" and json.loads(r["detail"]).get("forced")
    ]
    study = [r for r in tables["participants"] if r["mode"] == "study"]
    meta = {r["key"]: r["value"] or None for r in tables["meta"]}  # the exporting and the recording prefteach
    return {
        "prefteach_version": meta["prefteach_version"],
        "git_commit": meta["git_commit"],
        "database": {
            "path": str(db),
            "schema_version": _user_version(db),
            "meta": {k.removeprefix("database_"): v for k, v in meta.items() if k.startswith("database_")},
        },
        "participants": {
            "total": len(tables["participants"]),
            "study": len(study),
            "free_play": len(tables["participants"]) - len(study),
            "experiment1": e1,
            "experiment2": e2,
            "excluded": excluded,
            "forced_steps": forced,
        },
        "experiment1": _experiment1(tables, e1),
        "experiment2": _experiment2(tables, e2),
        "questions": _questions(tables),
        "pushes": _pushes(tables),
    }


def _assert_same(actual: Any, expected: Any, where: str = "$") -> None:
    if isinstance(expected, dict):
        assert isinstance(actual, dict) and sorted(actual) == sorted(expected), f"{where}: keys {actual} vs {expected}"
        for k in expected:
            _assert_same(actual[k], expected[k], f"{where}.{k}")
    elif isinstance(expected, list):
        assert isinstance(actual, list) and len(actual) == len(expected), f"{where}: {actual} vs {expected}"
        for i, (a, e) in enumerate(zip(actual, expected, strict=True)):
            _assert_same(a, e, f"{where}[{i}]")
    elif isinstance(expected, (int, float)) and not isinstance(expected, bool):
        assert isinstance(actual, (int, float)) and math.isfinite(actual), f"{where}: {actual!r}"
        assert actual == pytest.approx(expected, rel=1e-9, abs=1e-12), f"{where}: {actual} vs {expected}"
    else:
        assert actual == expected, f"{where}: {actual!r} vs {expected!r}"


# ---------------------------------------------------------------- the tests
def test_every_number_equals_its_recomputation_from_the_exported_csv(study):
    _assert_same(study["doc"], _recompute(study["tables"], study["db"]))


def test_the_study_is_the_one_the_pilots_took(study):
    doc = study["doc"]
    assert doc["participants"]["total"] == COMPLETE + 2  # the stopped one and free play
    assert doc["experiment1"]["n"] == COMPLETE + 1 and doc["experiment2"]["n"] == COMPLETE
    assert all(v["n"] == COMPLETE + 1 for v in doc["experiment1"]["feedback"].values())
    assert all(v["n"] == COMPLETE for by_source in doc["experiment2"]["likert"].values() for v in by_source.values())
    assert doc["experiment1"]["tlx"]["raw_tlx"]["n"] == COMPLETE + 1  # the free-play TLX is not among them
    tests = doc["experiment2"]["tests"]
    assert all(
        t["friedman"]["n"] == COMPLETE and set(t["wilcoxon"]) == {"optimized vs dummy-1", "optimized vs dummy-2"}
        for t in tests.values()
    )


def test_the_stopped_and_the_free_play_participants_are_listed_with_their_reason(study):
    excluded = study["doc"]["participants"]["excluded"]
    assert {
        "participant": "stopped-1-1",
        "part": "experiment2",
        "reason": "did not finish experiment 2 (stopped at e2-scenario-1-rate)",
    } in excluded
    assert "stopped-1-1" in study["doc"]["participants"]["experiment1"]  # left out of the part they did not finish only
    assert [e for e in excluded if e["participant"] == "free-1"] == [
        {"participant": "free-1", "part": "experiment1", "reason": "free play"},
        {"participant": "free-1", "part": "experiment2", "reason": "free play"},
    ]
    assert len(excluded) == 3


def test_report_figures_and_tables_are_written(study):
    out = study["out"]
    report = (out / "report.md").read_text(encoding="utf-8")
    assert "stopped-1-1" in report and "free play" in report and f"n = {COMPLETE}" in report
    doc = study["doc"]  # the analysing and the recording prefteach, as analysis.json names them
    assert doc["prefteach_version"] == provenance()["prefteach_version"] and len(doc["git_commit"]) == 40
    assert doc["database"]["meta"]["prefteach_version"] == doc["prefteach_version"]
    assert f"Analysed by {describe(doc)}; the database was made by {describe(doc['database']['meta'])}." in report
    pngs = sorted(out.glob("*.png"))
    assert len(pngs) >= 5
    for png in pngs:
        pixels = matplotlib.image.imread(png)
        assert np.any(pixels != pixels[0, 0]), f"{png.name} is blank"  # more than one distinct colour
        assert f"![{png.name}]({png.name})" in report
    for name in ("summary", "tests", "excluded", "e1_effort", "e1_likert", "e1_tlx", "e2_trajectories"):
        assert (out / f"{name}.csv").is_file()
    assert json.loads((out / "analysis.json").read_text(encoding="utf-8")) == study["doc"]


def test_the_database_was_not_modified(study):
    assert study["unchanged"]
    assert not [p for p in os.listdir(study["db"].parent) if p.endswith(".bak")]


def _user_version(db: Any) -> int:
    """The database's schema version as SQLite itself reports it (read-only)."""
    with contextlib.closing(sqlite3.connect(f"file:{db}?mode=ro", uri=True)) as conn:
        return int(conn.execute("PRAGMA user_version").fetchone()[0])
