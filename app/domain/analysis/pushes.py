"""Pushes in a study database: how many each participant gave while the arm moved, and for how long.

Every participant counts (pushes teach in free play). ``pushes`` counts the pushes that count (an
undone one is counted in ``undone`` instead); ``pushing_s`` is the time spent pushing, the sum of
those pushes' durations (s). Each statistic over participants carries its n.

Example:
    >>> from app.domain.analysis.source import PushRow
    >>> rows = (PushRow("A", 0.4, False), PushRow("A", 0.6, False), PushRow("A", 0.3, True))
    >>> doc = analyse_pushes(rows).to_dict()
    >>> doc["per_participant"][0]["pushes"], doc["per_participant"][0]["undone"], doc["per_participant"][0]["pushing_s"]
    (2, 1, 1.0)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from app.domain.analysis.describe import Summary, describe
from app.domain.analysis.source import PushRow


@dataclass(frozen=True)
class ParticipantPushes:
    """One participant's pushes: counting, undone, and the seconds spent pushing (counting ones)."""

    participant: str
    pushes: int
    undone: int
    pushing_s: float

    def to_dict(self) -> dict[str, Any]:
        return {
            "participant": self.participant,
            "pushes": self.pushes,
            "undone": self.undone,
            "pushing_s": self.pushing_s,
        }


@dataclass(frozen=True)
class Pushes:
    """Per participant who pushed, and over them: pushes per participant and seconds pushing (n = participants)."""

    per_participant: tuple[ParticipantPushes, ...]
    pushes_per_participant: Summary
    pushing_s_per_participant: Summary

    def to_dict(self) -> dict[str, Any]:
        return {
            "per_participant": [p.to_dict() for p in self.per_participant],
            "pushes_per_participant": self.pushes_per_participant.to_dict(),
            "pushing_s_per_participant": self.pushing_s_per_participant.to_dict(),
        }


def analyse_pushes(rows: tuple[PushRow, ...]) -> Pushes:
    """The :class:`Pushes` of a database's push rows (in id order)."""
    people: dict[str, list[PushRow]] = {}
    for r in rows:
        people.setdefault(r.participant, []).append(r)
    per = tuple(
        ParticipantPushes(
            name,
            sum(not r.undone for r in mine),
            sum(r.undone for r in mine),
            round(sum(r.duration_s for r in mine if not r.undone), 6),
        )
        for name, mine in people.items()
    )
    return Pushes(per, describe(p.pushes for p in per), describe(p.pushing_s for p in per))
