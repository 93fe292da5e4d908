"""Load benchmark: many participants at once, each a client in a process of its own, as users feel it.

For 1, 2, 4 and 8 participants at once (:data:`CROWDS`) against one ``prefteach serve``, each
participant (:mod:`app.bench.load_participant`) demonstrates and learns; the figures per crowd:

- ``latency_ms``: gizmo update → next arm pose, median / p90 / max over every update;
- ``recorded`` / ``rejected`` / ``distorted``: demonstrations the server stored, refused (the arm
  lagged the hand), or stored with a duration more than :data:`DURATION_TOLERANCE` off the wall
  time the recording was held (the arm's clock fell behind the person's);
- ``slowdown``: the slowest participant's session time over one participant's alone;
- ``cpu``: CPU use (fraction of one core) of the web server process and of each arm process;
  ``client_cpu_total`` the clients' (on this machine they take the same cores).

The 8-participant crowd is run as 16 trying to sign in to a server with ``--max-participants 8``:
those beyond capacity must get the "full" page. :func:`load_benchmark` states each target
(:data:`TARGETS`) with its value and whether it passed. Run it with ``prefteach bench --only app``.
"""

from __future__ import annotations

import multiprocessing
import os
import tempfile
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np

from app.bench.cpu import cpu_used, process_tree_cpu
from app.bench.load_participant import participant
from app.client.server_process import ServerProcess

CROWDS = (1, 2, 4, 8)
CAPACITY = 8  # the server's --max-participants in the bench (the default of prefteach serve)
TRIED = 16  # participants trying to sign in for the largest crowd
DURATION_TOLERANCE = 0.10
TARGETS = {  # for the 8-participant crowd
    "all_recorded": "every demonstration recorded",
    "durations_within_10_percent": "every recorded duration within 10 % of the held one",
    "slowdown_at_most_1.5": "no session more than 1.5x one participant's alone",
    "latency_median_at_most_50_ms": "gizmo -> pose latency median <= 50 ms",
    "latency_p90_at_most_150_ms": "gizmo -> pose latency p90 <= 150 ms",
    "beyond_capacity_get_full": f"of {TRIED} trying, those beyond {CAPACITY} get the 'full' page",
}


def run_load(
    url: str,
    participants: int = 8,
    *,
    demos: int = 2,
    drag_s: float = 4.0,
    timeout: float = 120.0,
    prefix: str = "load",
    tried: int | None = None,
    server_pid: int | None = None,
    on_go: Callable[[], None] | None = None,
) -> dict[str, Any]:
    """``tried`` (default ``participants``) clients try to sign in at once, each in its own process;
    the ones signed in then work together (``on_go()`` is called as they start). Returns the figures
    of the module docstring."""
    tried = tried or participants
    tag = f"{prefix}-{int(time.time() * 1000) % 10**8}"
    spawn = multiprocessing.get_context("spawn")  # a fresh interpreter per client, as a browser is its own
    with spawn.Manager() as manager, ProcessPoolExecutor(tried, mp_context=spawn) as pool:
        signals = signed, go, done, leave = manager.Queue(), manager.Event(), manager.Queue(), manager.Event()
        futures = [
            pool.submit(participant, url, f"{tag}-{i + 1}", demos, drag_s, timeout, signals) for i in range(tried)
        ]
        try:
            working = sum(signed.get(timeout=timeout) for _ in range(tried))
            cpu0, t0 = process_tree_cpu(server_pid) if server_pid else {}, time.perf_counter()
            if on_go is not None:
                on_go()
            go.set()
            for _ in range(working):
                done.get(timeout=timeout * demos)
            wall = time.perf_counter() - t0
            cpu1 = process_tree_cpu(server_pid) if server_pid else {}  # every tab still open: every arm counted
        finally:
            go.set()  # whatever went wrong, no client is left waiting
            leave.set()
        outs = [f.result() for f in futures]
    signed_in = [o for o in outs if o["signed_in"]]
    return {
        "participants": len(signed_in),
        "tried": tried,
        "full": sum(o["full"] for o in outs),
        "wall_s": round(wall, 2),
        "latency_ms": _latency([t for o in signed_in for t in o["latencies"]]),
        **_demonstrations(signed_in),
        "session_s": [round(o.get("session_s", float("nan")), 2) for o in signed_in],
        "cpu": _cpu(cpu_used(cpu0, cpu1), server_pid, wall) if server_pid else None,
        "client_cpu_total": _r(sum(o.get("cpu", 0.0) for o in signed_in), 3),
        "errors": [o["error"] for o in outs if o["error"]],
    }


def _latency(seconds: list[float]) -> dict[str, Any]:
    ms = np.asarray(seconds) * 1000.0
    if not ms.size:
        return {"n": 0}
    return {"median": _r(np.median(ms)), "p90": _r(np.percentile(ms, 90)), "max": _r(ms.max()), "n": int(ms.size)}


def _demonstrations(working: list[dict[str, Any]]) -> dict[str, Any]:
    demos = [d for o in working for d in o["demos"]]
    kept = [d for d in demos if not d["rejected"]]
    errors = [d["recorded_s"] / d["held_s"] - 1.0 for d in kept]
    return {
        "demonstrations": len(demos),
        "recorded": len(kept),
        "rejected": len(demos) - len(kept),
        "distorted": sum(abs(e) > DURATION_TOLERANCE for e in errors),
        "duration_error": {"min": _r(min(errors, default=0.0), 3), "max": _r(max(errors, default=0.0), 3)},
    }


def _cpu(used: dict[int, float], server_pid: int, wall: float) -> dict[str, Any]:
    """Fraction of one core each process used: the web server, and its busiest other processes (arms)."""
    others = sorted((s / wall for pid, s in used.items() if pid != server_pid), reverse=True)
    return {
        "web_server": _r(used.get(server_pid, 0.0) / wall, 3),
        "other_processes": [_r(f, 3) for f in others],
        "total": _r(sum(used.values()) / wall, 3),
    }


def _crowd(participants: int, demos: int, drag_s: float, tried: int | None = None) -> dict[str, Any]:
    with tempfile.TemporaryDirectory(prefix="prefteach-load-") as tmp:
        extra = ("--max-participants", str(CAPACITY))
        with ServerProcess(os.path.join(tmp, "study.sqlite"), extra=extra) as server:
            assert server.proc is not None
            pid = server.proc.pid
            result = run_load(server.url, participants, demos=demos, drag_s=drag_s, tried=tried, server_pid=pid)
    result["load_average_1min"] = round(os.getloadavg()[0], 2)
    return result


def load_benchmark(quick: bool = False) -> dict[str, Any]:
    """Every crowd of :data:`CROWDS` on a fresh server, then the targets of the largest."""
    demos, drag_s = (1, 3.0) if quick else (2, 4.0)
    crowds: dict[str, Any] = {}
    for n in CROWDS:
        crowds[str(n)] = _crowd(n, demos, drag_s, tried=TRIED if n == CAPACITY else None)
    alone = float(np.nanmax(crowds["1"]["session_s"]))
    for crowd in crowds.values():
        crowd["slowdown"] = _r(float(np.nanmax(crowd["session_s"])) / alone, 2)
    return {"cores": os.cpu_count(), "demos_each": demos, "drag_s": drag_s, "crowds": crowds, **_targets(crowds)}


def _targets(crowds: dict[str, Any]) -> dict[str, Any]:
    big = crowds[str(CAPACITY)]
    lat = big["latency_ms"]
    values = {
        "all_recorded": (big["recorded"], big["demonstrations"], big["recorded"] == big["demonstrations"] > 0),
        "durations_within_10_percent": (big["distorted"], 0, big["distorted"] == 0 and big["recorded"] > 0),
        "slowdown_at_most_1.5": (big["slowdown"], 1.5, big["slowdown"] <= 1.5),
        "latency_median_at_most_50_ms": (lat.get("median"), 50.0, (lat.get("median") or 1e9) <= 50.0),
        "latency_p90_at_most_150_ms": (lat.get("p90"), 150.0, (lat.get("p90") or 1e9) <= 150.0),
        "beyond_capacity_get_full": (
            big["full"],
            TRIED - CAPACITY,
            big["full"] == TRIED - CAPACITY and big["participants"] == CAPACITY,
        ),
    }
    return stated_targets(TARGETS, values)


def stated_targets(what: dict[str, str], values: dict[str, tuple[Any, Any, bool]]) -> dict[str, Any]:
    """``{"targets": {name: {what, value, goal, passed}}, "targets_failed": [name, ...]}`` from
    ``values[name] = (value, goal, passed)`` and the words ``what[name]``."""
    targets = {
        name: {"what": what[name], "value": value, "goal": goal, "passed": bool(passed)}
        for name, (value, goal, passed) in values.items()
    }
    return {"targets": targets, "targets_failed": [name for name, t in targets.items() if not t["passed"]]}


def _r(value: float, digits: int = 1) -> float:
    return round(float(value), digits)
