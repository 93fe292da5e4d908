"""``prefteach bench`` figure of the command line (app part ``cli``): how fast ``prefteach --help`` answers.

``help_wall_s`` is the median wall time of ``python -m app.cli.main --help`` in a fresh
interpreter (Python's own start included, as a user waits for it), over ``runs`` runs; the goal is
:data:`TARGET_S`. The CLI keeps every heavy import (scipy, MuJoCo, viser) inside the commands, so
help and argument errors answer at once.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from typing import Any

TARGET_S = 0.3


def help_wall_times(runs: int) -> list[float]:
    """Wall seconds of ``runs`` fresh ``prefteach --help`` processes, one after another."""
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "app.cli.main", "--help"], check=True, capture_output=True, timeout=60)
        times.append(time.perf_counter() - t0)
    return times


def run_benchmarks(quick: bool) -> dict[str, Any]:
    """``help_wall_s`` (median), every run's time, the target and whether the median met it."""
    times = help_wall_times(3 if quick else 10)
    median = statistics.median(times)
    return {
        "help_wall_s": median,
        "help_runs_s": times,
        "target_s": TARGET_S,
        "ok": median <= TARGET_S,
    }
