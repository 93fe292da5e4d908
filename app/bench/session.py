"""Session figures for ``prefteach bench``: what each participant action costs on top of the maths.

``run_benchmarks(quick)`` walks scripted participants through the study on a temporary database
(an ideal arm stands in for the simulator, whose cost ``robot.bench`` reports) and returns median
milliseconds per action kind, the cost of ``state()``, and the whole protocol's wall time for
one participant alone and for several at once in threads (the viser server's situation).
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from app.client.side_by_side import side_by_side
from app.domain.protocol import TLX_SCALES
from app.domain.session import TeachingSession
from planner import Context, Trajectory
from planner.synthetic import Demonstrator

_FREE = Demonstrator(side="close", height_m=0.28, clearance_m=0.15)
_PREDEFINED = Demonstrator(side="close", height_m=0.30, clearance_m=0.15)


def _ideal_arm(context: Context, trajectory: Trajectory) -> dict[str, Any]:
    return {"rms_error_m": 0.0, "max_error_m": 0.0, "contacts": []}


def _walk(session: TeachingSession, seed: int, timings: dict[str, list[float]]) -> None:
    """The whole protocol, each action timed (the velocity demonstration reuses a path one: only
    its speeds are learned)."""
    rng = np.random.default_rng(seed)
    while (st := session.state())["step_kind"] != "done":
        kind, allowed, ctx = st["step_kind"], st["allowed"], Context.from_dict(st["context"])
        t0 = time.perf_counter()
        if kind in ("familiarisation", "review") and "advance" in allowed:
            name = "advance"
            session.advance()
        elif kind == "tlx":
            name = "submit_tlx"
            session.submit_tlx({k: 50 for k in TLX_SCALES})
        elif "demonstrate" in allowed:
            name = "demonstrate"
            who = _PREDEFINED if kind == "ground-truth" else _FREE
            session.add_demonstration(who.demonstrate(ctx, rng).to_dict(), "velocity" if kind == "velocity" else "path")
        elif "plan" in allowed:
            name = "plan"
            session.plan()
        elif "rate" in allowed:
            name = "rate"
            session.rate(st["plan"]["id"], st["statements"][0], 5)
        else:
            name = "execute"
            session.execute()
        timings.setdefault(name, []).append((time.perf_counter() - t0) * 1000)


def run_benchmarks(quick: bool) -> dict[str, Any]:
    """Median ms per action, ``state()`` ms, protocol wall time alone and with N concurrent threads."""
    n_threads = 2 if quick else 4
    with tempfile.TemporaryDirectory() as tmp:
        db = str(Path(tmp) / "bench.db")
        timings: dict[str, list[float]] = {}
        t0 = time.perf_counter()
        solo = TeachingSession.open(db, "solo", executor=_ideal_arm)
        _walk(solo, 0, timings)
        alone_s = time.perf_counter() - t0
        state_ms = []
        for _ in range(20):
            t = time.perf_counter()
            solo.state()
            state_ms.append((time.perf_counter() - t) * 1000)
        shared: dict[str, list[float]] = {}
        sessions = [TeachingSession.open(db, f"p{i}", executor=_ideal_arm) for i in range(n_threads)]
        together_s = side_by_side(n_threads, lambda i: _walk(sessions[i], i + 1, shared), "session")
        for s in [solo, *sessions]:
            s.close()
    return {
        "action_ms_median": {k: round(statistics.median(v), 2) for k, v in sorted(timings.items())},
        "action_count": {k: len(v) for k, v in sorted(timings.items())},
        "state_ms_median": round(statistics.median(state_ms), 2),
        "protocol_s_one_participant": round(alone_s, 2),
        "protocol_s_concurrent": {
            "participants": n_threads,
            "wall_s": round(together_s, 2),
            "rate_ms_median": round(statistics.median(shared.get("rate", [0.0])), 2),
        },
    }
