"""Runs the whole simulated study on a process pool and gathers the numbers.

Tasks run in freshly spawned worker processes (even with one worker) and are independent (one
per participant and experiment, one per comparison method); each
draws its randomness from the study seed alone, so the result does not depend on the number of
processes or the order tasks finish in: the same seed gives the same numbers (wall-clock timings
aside).
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

from app.progress import TaskProgress
from app.provenance import provenance
from app.simulated_study.comparison import ComparisonJob, assemble_comparison, comparison_jobs, summarise_comparison
from app.simulated_study.defaults import DEFAULT_PARTICIPANTS, DEFAULT_SEED, RANDOM_SCENES, REPEATS
from app.simulated_study.experiment1 import run_experiment1, summarise_experiment1
from app.simulated_study.experiment2 import run_experiment2, summarise_experiment2
from app.simulated_study.participants import SimulatedParticipant, make_participants

_THREAD_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
# A task's result is keyed by the participant's ID (experiments) or by (method, repeat) (comparison).
TaskKey = str | tuple[str, int]


@dataclass(frozen=True)
class StudyConfig:
    """``participants`` simulated people, all randomness from ``seed``, ``processes`` workers,
    ``repeats`` comparison demonstrations (the first is the contract's), ``random_scenes`` per repeat.

    Example (the people :func:`run_study` would simulate; the study itself takes minutes):
        >>> config = StudyConfig(participants=4, seed=7)
        >>> config.repeats, config.random_scenes, StudyConfig().participants   # as many as the paper's
        (5, 30, 14)
        >>> [(p.id, p.speed_style) for p in make_participants(config.participants, config.seed)]   # seed 7's
        [('P01', 'slow-near'), ('P02', 'fast-near'), ('P03', 'constant'), ('P04', 'fast-near')]
    """

    participants: int = DEFAULT_PARTICIPANTS
    seed: int = DEFAULT_SEED
    repeats: int = REPEATS
    random_scenes: int = RANDOM_SCENES
    processes: int = max(1, min(2, os.cpu_count() or 1))


def _task(job: tuple[str, Any]) -> tuple[str, TaskKey, dict[str, Any]]:
    kind, arg = job
    if kind == "exp1":
        return kind, arg.id, run_experiment1(arg)
    if kind == "exp2":
        return kind, arg.id, run_experiment2(arg)
    assert isinstance(arg, ComparisonJob)
    return kind, arg.key, arg.run()


@contextlib.contextmanager
def _single_threaded_children() -> Iterator[None]:
    """Start workers with one BLAS thread each: with both cores busy, OpenBLAS's spinning
    threads made PHI 15× slower (measured: 39 s vs 2.7 s for one comparison method)."""
    saved = {var: os.environ.get(var) for var in _THREAD_VARS}
    os.environ.update({var: "1" for var in _THREAD_VARS})
    try:
        yield
    finally:
        for var, value in saved.items():
            if value is None:
                os.environ.pop(var, None)
            else:
                os.environ[var] = value


def _progress_to_stderr(done: int, total: int, label: str) -> None:
    print(f"study: {done}/{total} {label}", file=sys.stderr, flush=True)


def run_study(config: StudyConfig, progress: Callable[[int, int, str], None] | None = None) -> dict[str, Any]:
    """Experiments 1 and 2 for every participant and the comparison study; raw and summarised.

    ``progress(done, total, label)`` hears of each finished task (default: a bar with the time left
    on a terminal's stderr, else one line per task).

    Returns ``{"config", "prefteach_version", "git_commit", "participants", "experiment1", "experiment2",
    "comparison", "raw"}``: summaries in the ``prefteach study --json`` shapes, ``raw`` with every
    trajectory.
    """
    people: list[SimulatedParticipant] = make_participants(config.participants, config.seed)
    jobs: list[tuple[str, Any]] = [
        ("cmp", job) for job in comparison_jobs(config.seed, config.repeats, config.random_scenes)
    ]  # slowest first
    jobs += [(kind, p) for p in people for kind in ("exp2", "exp1")]
    results: dict[str, dict[Any, dict[str, Any]]] = {"exp1": {}, "exp2": {}, "cmp": {}}  # kind -> TaskKey -> row
    progress = progress or TaskProgress("study", fallback=_progress_to_stderr)
    started = time.perf_counter()
    with _single_threaded_children():
        pool = multiprocessing.get_context("spawn").Pool(config.processes)
    with pool:
        for i, (kind, key, value) in enumerate(pool.imap_unordered(_task, jobs), 1):
            results[kind][key] = value
            progress(i, len(jobs), f"{kind} {key}")
    comparison = assemble_comparison(config.seed, results["cmp"], config.repeats)
    exp1 = [results["exp1"][p.id] for p in people]
    exp2 = [results["exp2"][p.id] for p in people]
    return {
        "config": {
            "participants": config.participants,
            "seed": config.seed,
            "processes": config.processes,
            "repeats": config.repeats,
            "random_scenes": config.random_scenes,
        },
        "wall_time_s": time.perf_counter() - started,
        **provenance(),
        "participants": [p.to_dict() for p in people],
        "experiment1": summarise_experiment1(exp1),
        "experiment2": summarise_experiment2(exp2),
        "comparison": summarise_comparison(comparison),
        "raw": {"experiment1": exp1, "experiment2": exp2, "comparison": comparison},
    }
