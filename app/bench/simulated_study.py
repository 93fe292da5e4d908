"""``prefteach bench`` figures of the simulated study: how long ``prefteach study`` takes here.

A study run must finish in minutes on this 2-core machine, using both cores: the full
default study (14 participants, 5 comparison repeats × 30 random scenes) is timed against
:data:`TARGET_S`, with the targets the run met, so a slowdown or a broken claim shows in one place.
``quick`` times a small study (4 participants, 1 repeat × 5 random scenes) instead.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from typing import Any

from app.progress import TaskProgress
from app.simulated_study.report import targets, write_report
from app.simulated_study.runner import StudyConfig, run_study

TARGET_S = 300.0  # "finishes in minutes": five at most for the default study on 2 cores


def _progress(done: int, total: int, label: str) -> None:
    if done == total or done % 10 == 0:
        print(f"bench: study {done}/{total} {label}", file=sys.stderr, flush=True)


QUICK = StudyConfig(participants=4, repeats=1, random_scenes=5)


def run_benchmarks(quick: bool, config: StudyConfig | None = None) -> dict[str, Any]:
    """Wall time of the study and of writing its report, the settings, and the targets it met.

    ``config`` overrides the study timed (default: :data:`QUICK` with ``quick``, else the full study).
    """
    config = config or (QUICK if quick else StudyConfig())
    t0, c0 = time.perf_counter(), time.process_time()
    result = run_study(config, progress=TaskProgress("bench: study", fallback=_progress))
    study_s = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as out:
        t1 = time.perf_counter()
        write_report(result, out)
        report_s = time.perf_counter() - t1
    return {
        "config": result["config"],
        "load_average_1min": os.getloadavg()[0],
        "study_wall_s": study_s,
        "report_wall_s": report_s,
        "parent_cpu_s": time.process_time() - c0,
        "target_s": TARGET_S,
        "ok": study_s + report_s <= TARGET_S,
        "targets": targets(result),
    }
