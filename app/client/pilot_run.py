"""What a simulated participant of ``prefteach pilot`` did, and how it is summed up.

Example:
    >>> stats([0.5, 1.0, 2.0])
    {'n': 3, 'median_s': 1.0, 'max_s': 2.0}
"""

from __future__ import annotations

import time
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass
class ParticipantRun:
    """What one simulated participant did: timings per action (s), outcome, what was stored.

    Example:
        >>> ParticipantRun("P01", "close-low").to_dict()["ok"]
        True
    """

    participant: str
    preset: str
    timings: dict[str, list[float]] = field(default_factory=lambda: defaultdict(list))
    corrections: dict[str, int] = field(default_factory=dict)
    ratings: list[dict[str, Any]] = field(default_factory=list)
    tlx: dict[str, int] = field(default_factory=dict)
    demos: list[str] = field(default_factory=list)  # kind of each demonstration the server confirmed
    retries: int = 0  # demonstrations the server rejected and the participant redid
    resumes: list[dict[str, Any]] = field(default_factory=list)  # protocol position before/after each reconnect
    answers: list[dict[str, Any]] = field(default_factory=list)  # comparison questions answered in free play
    error: str | None = None
    final_step: str | None = None
    stored: dict[str, int] = field(default_factory=dict)
    elapsed_s: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return {
            "participant": self.participant,
            "preset": self.preset,
            "ok": self.error is None,
            "error": self.error,
            "final_step": self.final_step,
            "elapsed_s": round(self.elapsed_s, 2),
            "corrections": self.corrections,
            "ratings": len(self.ratings),
            "retries": self.retries,
            "resumes": self.resumes,
            "answers": self.answers,
            "stored": self.stored,
            "timings": {k: stats(v) for k, v in self.timings.items()},
        }


def position(state: dict[str, Any]) -> dict[str, Any]:
    """Where a participant stands: protocol step, session revision, confirmed demonstrations."""
    return {
        "step": state.get("step"),
        "revision": state.get("revision"),
        "demonstrations": len(state.get("demonstrations") or []),
    }


def stored(state: dict[str, Any]) -> dict[str, int]:
    """What the server confirmed for this participant, from its own state."""
    demos = state.get("demonstrations") or []
    return {
        "demonstrations": len(demos),
        "weight_updates": len(state.get("history") or []),
        "revision": int(state.get("revision") or 0),
        "answers": int((state.get("questions") or {}).get("answered") or 0),
    }


def stats(values: list[float]) -> dict[str, float]:
    a = np.asarray(values, dtype=float)
    return (
        {"n": int(a.size), "median_s": round(float(np.median(a)), 3), "max_s": round(float(a.max()), 3)}
        if a.size
        else {"n": 0}
    )


def timed(run: ParticipantRun, name: str, fn: Callable[..., Any], *args: Any) -> Any:
    """Call ``fn(*args)`` and add its wall time (s) to ``run``'s timings under ``name``."""
    t0 = time.perf_counter()
    result = fn(*args)
    run.timings[name].append(time.perf_counter() - t0)
    return result
