"""The headless client's figures for ``prefteach bench``: 8 participants dragging at once.

Goal: gizmo → arm pose latency median ≤ 100 ms with 8 concurrent participants on this
2-core machine, and no confirmed demonstration lost. See :mod:`app.bench.load`.
"""

from __future__ import annotations

from typing import Any

from app.bench.load import load_benchmark


def run_benchmarks(quick: bool) -> dict[str, Any]:
    """``{"load_8_participants": {...}}`` (quick: one demonstration each instead of three)."""
    return {"load_8_participants": load_benchmark(quick)}
