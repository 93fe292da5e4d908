"""The load figures for ``prefteach bench`` (app part ``client``): 1, 2, 4 and 8 participants at once.

Each participant is a headless client in a process of its own; targets for 8 on this 2-core
machine: every demonstration recorded, durations within 10 %, slowdown ≤ 1.5×, gizmo → pose
latency median ≤ 50 ms and p90 ≤ 150 ms, and of 16 trying to sign in the 8 beyond capacity get
the "full" page. See :mod:`app.bench.load`.
"""

from __future__ import annotations

from typing import Any

from app.bench.load import load_benchmark


def run_benchmarks(quick: bool) -> dict[str, Any]:
    """``{"load": {...}}`` (quick: one 3 s demonstration each instead of two of 4 s)."""
    return {"load": load_benchmark(quick)}
