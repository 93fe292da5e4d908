"""Planner benchmarks for ``prefteach bench``: plan latency, global optimality, acceptance targets.

- ``planning``: wall-clock p50 / p90 / p99 (and the process's CPU time, which other work on the
  shared machine does not inflate) of a full ``plan()`` (path + velocity, casadi functions already
  built; each case's median of ``REPEATS``) over ``CASES`` random cases (:mod:`planner.bench.cases`:
  random scenes, weights learned from random people, some asking for less clearance than the held
  object allows and for heights at the edge of the reach) and the study cases; and of a live
  re-plan (``warm_start``) after the obstacle moved 1 cm; with the load average before and after.
  Targets: p50 ≤ 30 ms, p90 ≤ 60 ms. ``summary.targets`` states each target PASS or FAIL with its
  figure (also printed to stderr).
- ``global_optimality``: over the same cases, how many plans fall more than 0.5 % of J's spread
  below the best feasible point of a 2 cm grid over the search region, polished
  (:mod:`planner.bench.optimality`). Target: none.
- ``plan_ms``: the median plan time over the three scenarios and several weights, per feature set.
- ``optimality``: per feature set, the optimiser's J against the grid reference on the three
  scenarios for two learned weights; ``gap`` = (J_grid − J_opt)/|J_grid| (negative: the optimiser
  beat the grid, as it does between grid points) and ``shortfall`` as in ``global_optimality``.
- ``corrections``: ten successive fresh demonstrations per synthetic person (planner.bench.corrections),
  for the default (projected) learner and the paper's rule side by side: side flips, the largest
  error rise above the best so far, the plans in the other scenarios afterwards.
- ``acceptance``: learn in scenario 1 from the mean of four demonstrations of each synthetic
  demonstrator, plan in all three scenarios; worst distance error, closest-approach height and
  clearance errors, side kept, near/far speed ratios, the least clearance of the whole carried tool
  (planner.model.tool.TOOL, not just the TCP) and of the forearm boxes (planner.model.arm.ARM) from the
  obstacle, and the least gripper-down reach margin (planner.model.reach; < 0 would be refused by the
  arm, beyond its 1 cm margin) — for both feature sets.
- ``questions``: comparison questions after one demonstration (:mod:`planner.bench.questions`):
  information gain vs random vs none, poor first demonstrations repaired, question latency.
"""

from __future__ import annotations

import os
import sys
import time
from typing import Any

import numpy as np

from planner import metrics
from planner.bench.cases import BenchCase, random_cases, study_cases
from planner.bench.corrections import run_corrections
from planner.bench.optimality import MISS, REFERENCE_SPACING, grid_optimum
from planner.bench.questions import run_questions
from planner.learning.incremental import DEFAULT_LEARNER, learn
from planner.model.arm import ARM
from planner.model.context import Context, load_scenario, scenario_names
from planner.model.reach import GRIPPER_DOWN_REACH
from planner.model.tool import TOOL
from planner.model.trajectory import Trajectory
from planner.optimise.local_solve import combined_function
from planner.optimise.path_optimizer import optimize_path
from planner.optimise.planning import plan
from planner.reward.objective import casadi_functions
from planner.reward.weights import Weights
from planner.synthetic.demonstrators import PRESETS, mean_demonstration

TARGET_MS = 50.0  # the median over the scenarios (plan_ms): a plan must feel immediate beside a drag
TARGET_P50_MS = 30.0  # planning: over the random and study cases
TARGET_P90_MS = 60.0
TARGET_GAP = MISS
REPEATS = 3  # plans per case in ``planning``: the median of three shrugs off a passing burst of load
CASES = 200  # random cases of the full bench (quick: QUICK_CASES at QUICK_SPACING)
QUICK_CASES = 16
QUICK_SPACING = 0.04
# acceptance: worst normalised distance error, closest-approach height and clearance errors (m)
TARGET_DISTANCE_ERROR = 0.12
TARGET_HEIGHT_ERROR_M = 0.06
TARGET_CLEARANCE_ERROR_M = 0.05


def run_benchmarks(quick: bool = False) -> dict[str, Any]:
    """All planner benchmarks as a JSON-ready dict (``quick``: fewer cases and a coarser grid)."""
    contexts = [load_scenario(n) for n in scenario_names()]
    rng = np.random.default_rng(0)
    presets = ["slow-near", "far-high"] if quick else sorted(PRESETS)
    truths = {name: [mean_demonstration(PRESETS[name].ground_truth(c, 4, rng)) for c in contexts] for name in presets}
    out: dict[str, Any] = {"load_average_1min": os.getloadavg()[0], "plan_ms": {}, "optimality": {}, "acceptance": {}}
    for feature_set in ("rbf", "paper"):
        casadi_functions(feature_set)  # built once per process; not part of a plan's latency
        combined_function(feature_set)
    _log("planner: random and study cases")
    cases = random_cases(QUICK_CASES if quick else CASES) + study_cases(presets=presets)
    spacing = QUICK_SPACING if quick else REFERENCE_SPACING
    out["planning"] = _planning(cases)
    out["global_optimality"] = _global_optimality(cases, out["planning"].pop("values"), spacing)
    for feature_set in ("rbf", "paper"):
        _log(f"planner: {feature_set} features")
        learned = {name: learn(contexts[0], truths[name][0], Weights(feature_set)) for name in presets}
        weights = [Weights(feature_set), *learned.values()]
        out["plan_ms"][feature_set] = _latency(contexts, weights, repeats=2 if quick else 5)
        out["optimality"][feature_set] = _optimality(contexts, list(learned.values())[:2], spacing)
        out["acceptance"][feature_set] = {
            name: _acceptance(contexts, learned[name], truths[name], name) for name in presets
        }
    _log("planner: corrections (10 fresh demonstrations per synthetic person, both learners)")
    out["corrections"] = run_corrections(quick)
    _log("planner: questions (a belief asks after one demonstration; information gain, random, none)")
    out["questions"] = run_questions(quick)
    planning, optimal = out["planning"], out["global_optimality"]
    out["summary"] = {
        "plan_median_ms": out["plan_ms"]["rbf"]["median"],
        "plan_target_ms": TARGET_MS,
        "plan_ok": out["plan_ms"]["rbf"]["median"] <= TARGET_MS,
        "worst_optimality_gap": max(o["worst_gap"] for o in out["optimality"].values()),
        "optimality_ok": all(o["worst_gap"] <= TARGET_GAP for o in out["optimality"].values()),
        "acceptance_ok": {fs: all(r["ok"] for r in rows.values()) for fs, rows in out["acceptance"].items()},
        "plan_p50_ms": planning["p50_ms"],
        "plan_p90_ms": planning["p90_ms"],
        "plan_p99_ms": planning["p99_ms"],
        "optimality_misses": optimal["misses"],
        "optimality_cases": optimal["cases"],
        "targets_met": {
            f"plan p50 <= {TARGET_P50_MS:.0f} ms": planning["p50_ms"] <= TARGET_P50_MS,
            f"plan p90 <= {TARGET_P90_MS:.0f} ms": planning["p90_ms"] <= TARGET_P90_MS,
            f"0 of {optimal['cases']} cases > {100 * MISS:.1f} % below the {100 * spacing:.0f} cm grid": (
                optimal["misses"] == 0
            ),
            "corrections: the default learner keeps every side and rises <= 0.02": (
                out["corrections"]["summary"][DEFAULT_LEARNER]["ok"]
            ),
        },
    }
    out["summary"]["targets"] = _verdicts(
        planning, optimal, out["corrections"]["summary"][DEFAULT_LEARNER], out["summary"]["targets_met"]
    )
    out["summary"]["targets_met"].update(out["questions"]["summary"]["targets_met"])
    out["summary"]["targets"] += out["questions"]["summary"]["targets"]
    for line in out["summary"]["targets"]:
        _log(f"planner: {line}")
    return out


def _planning(cases: list[BenchCase]) -> dict[str, Any]:
    """Plan every case REPEATS times (and re-plan it warm after a 1 cm obstacle move): latency
    percentiles over the cases of each case's median, wall-clock and the process's CPU time (other
    work on a shared machine inflates the one, not the other), and the load around the run."""
    wall, cpu, path, velocity, warm, values = [], [], [], [], [], []
    load_before = os.getloadavg()[0]
    for case in cases:
        runs = []
        for _ in range(REPEATS):
            t0, c0 = time.perf_counter(), time.process_time()
            p = plan(case.context, case.weights)
            runs.append((1000 * (time.perf_counter() - t0), 1000 * (time.process_time() - c0), p))
        wall.append(float(np.median([r[0] for r in runs])))
        cpu.append(float(np.median([r[1] for r in runs])))
        p = runs[0][2]
        path.append(1000 * p.timings["path"])
        velocity.append(1000 * p.timings["velocity"])
        values.append(p.path_value)
        moved = case.context.replace(obstacle_center=case.context.obstacle_center + [0.01, 0.0, 0.0])
        t0 = time.perf_counter()
        plan(moved, case.weights, warm_start=p)
        warm.append(1000 * (time.perf_counter() - t0))

    def pct(v: list[float], q: float) -> float:
        return float(np.percentile(v, q))

    return {
        "cases": len(cases),
        "repeats": REPEATS,
        "p50_ms": pct(wall, 50),
        "p90_ms": pct(wall, 90),
        "p99_ms": pct(wall, 99),
        "max_ms": max(wall),
        "cpu_p50_ms": pct(cpu, 50),
        "cpu_p90_ms": pct(cpu, 90),
        "cpu_p99_ms": pct(cpu, 99),
        "path_p50_ms": pct(path, 50),
        "path_p90_ms": pct(path, 90),
        "velocity_p50_ms": pct(velocity, 50),
        "warm_replan_p50_ms": pct(warm, 50),
        "warm_replan_p90_ms": pct(warm, 90),
        "load_average_1min": [load_before, os.getloadavg()[0]],
        "values": values,
    }


def _verdicts(
    planning: dict[str, Any], optimal: dict[str, Any], corrections: dict[str, Any], met: dict[str, bool]
) -> list[str]:
    """One line per target: whether it passed, with the measured figure beside it."""
    load = "/".join(f"{v:.1f}" for v in planning["load_average_1min"])
    figures = [
        f"{planning['p50_ms']:.1f} ms (CPU {planning['cpu_p50_ms']:.1f} ms, load {load})",
        f"{planning['p90_ms']:.1f} ms (CPU {planning['cpu_p90_ms']:.1f} ms; p99 {planning['p99_ms']:.1f} ms)",
        f"{optimal['misses']} misses, worst shortfall {100 * optimal['worst_shortfall']:.2f} %",
        f"{sum(corrections['side_flips'].values())} side flips, largest error rise "
        f"{max(corrections['max_error_rise'].values()):.3f}",
    ]
    return [
        f"{'PASS' if ok else 'FAIL'} {name}: {figure}" for (name, ok), figure in zip(met.items(), figures, strict=True)
    ]


def _global_optimality(cases: list[BenchCase], values: list[float], spacing: float) -> dict[str, Any]:
    """Each plan's path objective against the case's grid reference (planner.bench.optimality)."""
    shortfalls, missed = [], []
    for i, (case, value) in enumerate(zip(cases, values, strict=True)):
        if i % 20 == 0:
            _log(f"planner: grid references {i}/{len(cases)}")
        ref = grid_optimum(case.context, case.weights, spacing)
        shortfalls.append(ref.shortfall(value))
        if ref.missed(value):
            missed.append(
                {
                    "case": case.context.name,
                    "person": case.person,
                    "plan": value,
                    "grid": ref.best,
                    "shortfall": shortfalls[-1],
                }
            )
    return {
        "cases": len(cases),
        "grid_spacing_m": spacing,
        "misses": len(missed),
        "missed": missed,
        "worst_shortfall": max(shortfalls),
        "median_shortfall": float(np.median(shortfalls)),
    }


def _latency(contexts: list[Context], weights: list[Weights], repeats: int) -> dict[str, Any]:
    per: dict[str | None, list[float]] = {}  # by scenario name
    cpu: list[float] = []
    path: list[float] = []
    vel: list[float] = []
    for ctx in contexts:
        for w in weights:
            for _ in range(repeats):
                t0, c0 = time.perf_counter(), time.process_time()
                p = plan(ctx, w)
                per.setdefault(ctx.name, []).append(1000 * (time.perf_counter() - t0))
                cpu.append(1000 * (time.process_time() - c0))
                path.append(1000 * p.timings["path"])
                vel.append(1000 * p.timings["velocity"])
    every = [v for vs in per.values() for v in vs]
    return {
        "median": float(np.median(every)),
        "median_cpu": float(np.median(cpu)),
        "median_path": float(np.median(path)),
        "median_velocity": float(np.median(vel)),
        "p90": float(np.percentile(every, 90)),
        "per_scenario": {k: float(np.median(v)) for k, v in per.items()},
        "plans": len(every),
    }


def _optimality(contexts: list[Context], weights: list[Weights], spacing: float) -> dict[str, Any]:
    rows: list[dict[str, Any]] = []
    points = 0
    for ctx in contexts:
        for w in weights:
            ref = grid_optimum(ctx, w, spacing)
            points = ref.points
            opt = optimize_path(ctx, w).value
            rows.append(
                {
                    "scenario": ctx.name,
                    "optimizer": opt,
                    "grid": ref.best,
                    "ratio": opt / ref.best,
                    "gap": (ref.best - opt) / abs(ref.best),
                    "shortfall": ref.shortfall(opt),
                }
            )
    return {
        "grid_spacing_m": spacing,
        "grid_points": points,
        "cases": rows,
        "worst_gap": max(r["gap"] for r in rows),
    }


def _acceptance(contexts: list[Context], weights: Weights, truths: list[Trajectory], name: str) -> dict[str, Any]:
    person = PRESETS[name]
    rows: list[dict[str, Any]] = []
    for ctx, gt in zip(contexts, truths, strict=True):
        tr = plan(ctx, weights).trajectory
        got, want = metrics.closest_approach(ctx, tr), metrics.closest_approach(ctx, gt)
        rows.append(
            {
                "error": metrics.distance_error(ctx, tr, gt),
                "dh": got["height"] - want["height"],
                "dq": got["clearance"] - want["clearance"],
                "side_kept": metrics.obstacle_side(ctx, tr) == person.side,
                "speed_ratio": metrics.speed_ratio(ctx, tr),
                "tool_clearance": float(TOOL.clearance(tr.x, ctx.obstacle_center, ctx.obstacle_radius).min()),
                "arm_clearance": float(
                    ARM.clearance(tr.x, ctx.obstacle_center, ctx.obstacle_radius, ctx.robot_base).min()
                ),
                "reach_margin": float(GRIPPER_DOWN_REACH.margin(tr.x, ctx.robot_base).min()),
            }
        )
    result = {
        "worst_error": max(r["error"] for r in rows),
        "worst_height_error": max(abs(r["dh"]) for r in rows),
        "worst_clearance_error": max(abs(r["dq"]) for r in rows),
        "side_kept": all(r["side_kept"] for r in rows),
        "speed_ratios": [r["speed_ratio"] for r in rows],
        "min_tool_clearance_m": min(r["tool_clearance"] for r in rows),
        "min_arm_clearance_m": min(r["arm_clearance"] for r in rows),
        "min_reach_margin_m": min(r["reach_margin"] for r in rows),
    }
    result["ok"] = (
        result["side_kept"]
        and result["worst_error"] <= TARGET_DISTANCE_ERROR
        and result["worst_height_error"] <= TARGET_HEIGHT_ERROR_M
        and result["worst_clearance_error"] <= TARGET_CLEARANCE_ERROR_M
    )
    return result


def _log(message: str) -> None:
    print(message, file=sys.stderr, flush=True)
