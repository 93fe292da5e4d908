"""The simulated study's sizes when ``prefteach study`` is not told otherwise.

Kept apart from the runner so the command line can show them in ``--help`` without importing the
planner (scipy) and the baselines.

Example:
    >>> DEFAULT_PARTICIPANTS, DEFAULT_SEED, REPEATS, RANDOM_SCENES
    (14, 0, 5, 30)
"""

from __future__ import annotations

DEFAULT_PARTICIPANTS = 14  # as many as the paper's user study
DEFAULT_SEED = 0
REPEATS = 5  # comparison demonstrations: the contract's DEMONSTRATOR's, then four people drawn from REPEAT_RANGES
RANDOM_SCENES = 30  # per repeat, from scenes.random_scenes
