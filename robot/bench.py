"""Speed and quality figures of the simulated Panda for ``prefteach bench`` (never timed tests).

``run_benchmarks(quick)`` returns a JSON-ready dict:

- ``tick_us`` / ``tick_cpu_us``: wall / CPU µs per 1 ms tick (physics + controller) in each mode,
  and ``mj_step_only``; ``realtime_factor`` per mode = 1000 / tick_us (goal ≥ 10 headless on this
  2-core machine), ``cpu_realtime_factor`` the same from CPU time (what an idle machine reaches).
- ``execution``: per scenario, tracking errors of the default plan and its run's realtime factor.
- ``ik_ms``: cold and warm-started solve times for gripper-down targets across the workspace.
- ``simulator``: resident MB per extra PandaSim (one per browser client) and its build time.
- ``gravity_compensation``: drift of a released arm over 10 s (goal < 1 mm) and the time a 10 N,
  0.2 s push needs to come to rest (goal < 2 s).
- ``franka``: the Franka backend against franky-sim (:func:`robot.franka.bench.franka_figures`):
  its tracking of scenario 1 and its set-target → state-seen latency, or why it was skipped.

Example (a few seconds; the figures themselves depend on the machine and its load):
    >>> figures = run_benchmarks(quick=True)
    >>> sorted(figures["realtime_factor"])
    ['execute', 'hold', 'kinesthetic', 'velocity']
"""

from __future__ import annotations

import sys
import time
from typing import Any

import mujoco
import numpy as np

from planner import Trajectory, Weights, load_scenario, plan, scenario_names
from robot.execute import execute_plan
from robot.franka.bench import franka_figures
from robot.ik import PandaIK
from robot.sim import PandaSim


def _log(text: str) -> None:
    print(f"[robot bench] {text}", file=sys.stderr)


def _tick_us(sim: PandaSim, seconds: float) -> tuple[float, float]:
    # wall and CPU µs per 1 ms tick: with 6 engineers on 2 cores the wall figure includes waiting
    wall, cpu = time.perf_counter(), time.process_time()
    sim.step(seconds)
    return (time.perf_counter() - wall) / seconds * 1e3, (time.process_time() - cpu) / seconds * 1e3


def _mode_timings(seconds: float) -> dict[str, tuple[float, float]]:
    ctx = load_scenario("scenario-1")
    sim = PandaSim(ctx)
    out = {"hold": _tick_us(sim, seconds)}
    sim.set_mode("kinesthetic")
    sim.set_hand_target(ctx.start + [0.05, -0.2, 0.1])
    out["kinesthetic"] = _tick_us(sim, seconds)
    sim.set_mode("velocity")
    sim.set_hand_target(ctx.goal)
    out["velocity"] = _tick_us(sim, seconds)
    t = np.linspace(0.0, seconds, 50)
    s = t / seconds
    blend = 10 * s**3 - 15 * s**4 + 6 * s**5
    x = ctx.start + np.outer(blend, [0.0, -0.3, 0.1])
    sim.start_execution(Trajectory(t=t, x=x), settle_s=0.0)
    out["execute"] = _tick_us(sim, seconds)
    m, d = sim.model, sim.data
    n = int(seconds * 1000)
    wall, cpu = time.perf_counter(), time.process_time()
    for _ in range(n):
        mujoco.mj_step(m, d)
    out["mj_step_only"] = ((time.perf_counter() - wall) / n * 1e6, (time.process_time() - cpu) / n * 1e6)
    return out


def _ik_timings() -> dict[str, float]:
    ik = PandaIK(PandaSim(load_scenario("scenario-1")).scene)
    rng = np.random.default_rng(0)
    targets = rng.uniform([0.3, -0.3, 0.05], [0.7, 0.3, 0.3], size=(40, 3))
    wall = time.perf_counter()
    results = [ik.solve(p) for p in targets]
    cold = (time.perf_counter() - wall) / len(targets) * 1e3
    q = results[0].q
    wall = time.perf_counter()
    drag = targets[0] + np.outer(np.linspace(0, 1, 40), [0.0, 0.2, 0.1])
    for p in drag:  # a gizmo drag: each target a few mm from the last
        q = ik.solve(p, q).q
    warm = (time.perf_counter() - wall) / len(drag) * 1e3
    return {"cold_ms": cold, "warm_drag_ms": warm, "reached_fraction": float(np.mean([r.reached for r in results]))}


def _gravity_compensation() -> dict[str, float | None]:
    sim = PandaSim(load_scenario("scenario-1"))
    sim.reset([0.5, 0.1, 0.3])
    sim.set_mode("kinesthetic")
    before = sim.tcp_position
    sim.step(10.0)
    drift = float(np.linalg.norm(sim.tcp_position - before))
    sim.apply_external_force([10.0, 0.0, 0.0])
    sim.step(0.2)
    sim.apply_external_force([0.0, 0.0, 0.0])
    settle = None
    for k in range(1, 501):  # 5 s in 10 ms slices
        sim.step(0.01)
        if np.linalg.norm(sim.tcp_velocity) < 1e-3:
            settle = k * 0.01
            break
    return {"drift_10s_mm": drift * 1e3, "push_settle_s": settle}  # None: not at rest within 5 s


def _memory_per_sim_mb(count: int = 8) -> dict[str, float]:
    # each browser client owns one PandaSim: resident memory per extra simulator (Linux /proc)
    def rss_mb() -> float:
        with open("/proc/self/statm") as fh:
            return int(fh.read().split()[1]) * 4096 / 1e6

    ctx = load_scenario("scenario-1")
    keep = [PandaSim(ctx)]
    before = rss_mb()
    keep += [PandaSim(ctx) for _ in range(count)]
    per_sim = (rss_mb() - before) / count
    build = time.perf_counter()
    keep.append(PandaSim(ctx))
    return {"memory_per_sim_mb": per_sim, "build_ms": (time.perf_counter() - build) * 1e3}


def run_benchmarks(quick: bool) -> dict[str, Any]:
    """Robot figures (quick: shorter runs, one scenario)."""
    _log("timing 1 kHz ticks per mode ...")
    ticks = _mode_timings(1.0 if quick else 5.0)
    execution = {}
    for name in scenario_names()[: 1 if quick else None]:
        _log(f"executing the default plan of {name} ...")
        ctx = load_scenario(name)
        result = execute_plan(ctx, plan(ctx, Weights()).trajectory)
        execution[name] = {
            "rms_error_mm": result.rms_error_m * 1e3,
            "max_error_mm": result.max_error_m * 1e3,
            "final_error_mm": result.final_error_m * 1e3,
            "max_torque_ratio": result.max_torque_ratio,
            "joint_limit_violations": result.joint_limit_violations,
            "obstacle_contacts": sum(1 for c in result.contacts or [] if c.kind == "obstacle"),
            "realtime_factor": result.realtime_factor,
        }
    _log("IK ...")
    ik = _ik_timings()
    _log("gravity compensation ...")
    gravity = _gravity_compensation()
    _log("memory per simulator ...")
    memory = _memory_per_sim_mb()
    _log("Franka backend against franky-sim ...")
    franka = franka_figures(quick)
    return {
        "tick_us": {k: round(v[0], 2) for k, v in ticks.items()},
        "tick_cpu_us": {k: round(v[1], 2) for k, v in ticks.items()},
        "realtime_factor": {k: round(1e3 / v[0], 1) for k, v in ticks.items() if k != "mj_step_only"},
        "cpu_realtime_factor": {k: round(1e3 / max(v[1], 1e-3), 1) for k, v in ticks.items() if k != "mj_step_only"},
        "execution": execution,
        "ik_ms": ik,
        "gravity_compensation": gravity,
        "simulator": memory,
        "franka": franka,
    }
