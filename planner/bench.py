"""Planner benchmarks for ``prefteach bench``: plan latency, global optimality, acceptance targets.

- ``plan_ms``: wall-clock (and CPU) time of a full ``plan()`` (path + velocity), median over the
  three scenarios and several weights (untrained and learned), per feature set. Target ≤ 50 ms.
- ``optimality``: the optimiser's J against a dense grid search over the waypoint search region
  (the default contract) computed in the same run; ``gap`` = (J_grid − J_opt)/|J_grid| must be
  ≤ 0.5 % (negative: the optimiser beat the grid, which it usually does between grid points).
- ``acceptance``: learn in scenario 1 from the mean of four demonstrations of each synthetic
  demonstrator, plan in all three scenarios; worst distance error, closest-approach height and
  clearance errors, side kept, near/far speed ratios, the least clearance of the whole carried tool
  (planner.tool.TOOL, not just the TCP) and of the forearm boxes (planner.arm.ARM) from the
  obstacle, and the least gripper-down reach margin (planner.reach; < 0 would be refused by the
  arm, beyond its 1 cm margin) — for both feature sets.
"""

from __future__ import annotations

import os
import sys
import time
from typing import Any

import numpy as np

from planner import metrics
from planner.arm import ARM
from planner.context import Context, load_scenario, scenario_names
from planner.demonstrators import PRESETS, mean_demonstration
from planner.learning import learn
from planner.objective import casadi_functions, evaluate_candidates
from planner.path_optimizer import DEFAULT_REGION, optimize_path
from planner.planning import plan
from planner.reach import GRIPPER_DOWN_REACH
from planner.tool import TOOL
from planner.trajectory import Trajectory
from planner.weights import Weights

TARGET_MS = 50.0
TARGET_GAP = 0.005
# acceptance: worst normalised distance error, closest-approach height and clearance errors (m)
TARGET_DISTANCE_ERROR = 0.12
TARGET_HEIGHT_ERROR_M = 0.06
TARGET_CLEARANCE_ERROR_M = 0.05


def run_benchmarks(quick: bool = False) -> dict[str, Any]:
    """All planner benchmarks as a JSON-ready dict (``quick``: fewer repeats and a coarser grid)."""
    contexts = [load_scenario(n) for n in scenario_names()]
    rng = np.random.default_rng(0)
    presets = ["slow-near", "far-high"] if quick else sorted(PRESETS)
    truths = {name: [mean_demonstration(PRESETS[name].ground_truth(c, 4, rng)) for c in contexts] for name in presets}
    out: dict[str, Any] = {"load_average_1min": os.getloadavg()[0], "plan_ms": {}, "optimality": {}, "acceptance": {}}
    for feature_set in ("rbf", "paper"):
        _log(f"planner: {feature_set} features")
        casadi_functions(feature_set)  # built once per process; not part of a plan's latency
        learned = {name: learn(contexts[0], truths[name][0], Weights(feature_set)) for name in presets}
        weights = [Weights(feature_set), *learned.values()]
        out["plan_ms"][feature_set] = _latency(contexts, weights, repeats=2 if quick else 5)
        out["optimality"][feature_set] = _optimality(contexts, list(learned.values())[:2], 0.04 if quick else 0.02)
        out["acceptance"][feature_set] = {
            name: _acceptance(contexts, learned[name], truths[name], name) for name in presets
        }
    out["summary"] = {
        "plan_median_ms": out["plan_ms"]["rbf"]["median"],
        "plan_target_ms": TARGET_MS,
        "plan_ok": out["plan_ms"]["rbf"]["median"] <= TARGET_MS,
        "worst_optimality_gap": max(o["worst_gap"] for o in out["optimality"].values()),
        "optimality_ok": all(o["worst_gap"] <= TARGET_GAP for o in out["optimality"].values()),
        "acceptance_ok": {fs: all(r["ok"] for r in rows.values()) for fs, rows in out["acceptance"].items()},
    }
    return out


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
    for ctx in contexts:
        grid = DEFAULT_REGION.grid(ctx.table_height, ctx.robot_base, spacing)
        for w in weights:
            best = -np.inf
            for chunk in np.array_split(grid, max(1, len(grid) // 2000)):
                values, feasible = evaluate_candidates(ctx, w, chunk)
                if feasible.any():
                    best = max(best, float(values[feasible].max()))
            opt = optimize_path(ctx, w).value
            rows.append(
                {
                    "scenario": ctx.name,
                    "optimizer": opt,
                    "grid": best,
                    "ratio": opt / best,
                    "gap": (best - opt) / abs(best),
                }
            )
    return {
        "grid_spacing_m": spacing,
        "grid_points": int(len(grid)),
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
