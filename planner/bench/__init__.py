"""The planner's benchmarks: planning speed and global optimality, corrections, one demonstration.

``run_benchmarks(quick)`` is what ``prefteach bench`` calls for the planner part; the targets it
reports against are named here so the tests and the simulated study's report use the same bars.
``corrections`` runs ten successive fresh demonstrations per synthetic person; ``random_scene``
draws one admissible test scene (the app offers a few as scenes to teach next).
"""

from planner.bench import corrections
from planner.bench.benchmarks import (
    TARGET_CLEARANCE_ERROR_M,
    TARGET_DISTANCE_ERROR,
    TARGET_HEIGHT_ERROR_M,
    run_benchmarks,
)
from planner.bench.cases import random_scene
from planner.bench.corrections import run_corrections

__all__ = [
    "TARGET_CLEARANCE_ERROR_M",
    "TARGET_DISTANCE_ERROR",
    "TARGET_HEIGHT_ERROR_M",
    "corrections",
    "random_scene",
    "run_benchmarks",
    "run_corrections",
]
