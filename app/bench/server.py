"""The browser app's responsiveness for ``prefteach bench`` (app part ``server``).

Measured against a real ``prefteach serve`` subprocess with viser's own protocol (the headless
client), as a browser would see it:

- ``gizmo_to_pose_ms``: one participant drags the gizmo at the browser's 20 Hz; latency of each
  update = arrival of the next arm pose pushed back (goal: median ≤ 50 ms).
- ``learn_to_plan_s``: "Learn from this demonstration" pressed → the new plan is in the page
  (session state with the new plan and the outcome in Status; goal ≤ 1 s).
- ``preview_plans_per_s``: plans drawn per second while a scene gizmo is dragged (plan + line
  resend, back to back; goal ≥ 10 Hz).

Run it with ``prefteach bench --only app`` (part ``server``): its figures are benchmarks, not tests.
"""

from __future__ import annotations

import os
import tempfile
import time
from typing import Any

import numpy as np

from planner import Context, demonstrators, load_scenario

POSE_GOAL_MS = 50.0
PLAN_GOAL_S = 1.0
PREVIEW_GOAL_HZ = 10.0


def run_benchmarks(quick: bool) -> dict[str, Any]:
    """Start a server on a free port with a temporary database and measure the three figures."""
    from app.bench.load import run_load
    from app.client.server_process import ServerProcess

    with tempfile.TemporaryDirectory(prefix="prefteach-serve-bench-") as tmp:
        with ServerProcess(os.path.join(tmp, "study.sqlite")) as server:
            load = run_load(server.url, 1, demos=1 if quick else 3, drag_s=3.0, prefix="bench-pose")
            learn = _learn_to_plan(server.url, repeats=1 if quick else 3)
    return {
        "gizmo_to_pose_ms": {**load["latency_ms"], "goal_median": POSE_GOAL_MS},
        "learn_to_plan_s": {**learn, "goal": PLAN_GOAL_S},
        "preview_plans_per_s": {"value": _preview_rate(1.0 if quick else 3.0), "goal": PREVIEW_GOAL_HZ},
    }


def _learn_to_plan(url: str, repeats: int) -> dict[str, Any]:
    """Through experiment 1 to its review step; each corrective demonstration's Learn is timed."""
    from app.client.headless import HeadlessClient

    ctx = load_scenario("scenario-1")
    rng = np.random.default_rng(0)
    demo = demonstrators.PRESETS["far-high"]
    times: list[float] = []
    with HeadlessClient(url, f"bench-learn-{int(time.time())}", timeout=120, speed=5.0) as client:
        client.continue_()
        client.demonstrate(demo.demonstrate(ctx, rng), "path")
        client.learn("path")
        client.set_speeds(0.06, 0.3)
        times.append(_timed_learn(client, "velocity"))
        for _ in range(repeats - 1):
            client.execute()
            client.rate_all({s: 4 for s in client.pending_statements()})
            client.demonstrate(demo.demonstrate(ctx, rng), "path")
            times.append(_timed_learn(client, "path"))
    return {"median": round(float(np.median(times)), 3), "max": round(max(times), 3), "n": len(times)}


def _timed_learn(client: Any, part: str) -> float:
    before = (client.state().get("plan") or {}).get("id")
    started = time.perf_counter()
    state = client.learn(part)
    elapsed = time.perf_counter() - started
    if (state.get("plan") or {}).get("id") in (None, before):
        raise RuntimeError(f"no new plan after Learn ({client.status()!r})")
    return elapsed


def _preview_rate(seconds: float) -> float:
    """Plans per second for an obstacle dragged across the table (what the scene editor draws)."""
    import planner
    from app.web.scene import TraceView

    class _NullScene:  # the line is built exactly as for a browser; only the sending is skipped
        def add_line_segments(self, *args: Any, **kwargs: Any) -> None: ...
        def add_point_cloud(self, *args: Any, **kwargs: Any) -> None: ...

    ctx = load_scenario("scenario-1")
    weights = planner.Weights.default()
    view = TraceView(_NullScene())  # type: ignore[arg-type]
    n, started = 0, time.perf_counter()
    while time.perf_counter() - started < seconds:
        dragged: Context = ctx.replace(obstacle_center=ctx.obstacle_center + np.array([0.0, 0.004 * (n % 40), 0.0]))
        view.show_plan(planner.plan(dragged, weights).trajectory)
        n += 1
    return round(n / (time.perf_counter() - started), 1)
