"""Comparison questions in a study database: how many each participant was asked, and how long an answer took.

Every participant counts (free play too: questions are asked there). ``asked`` counts the questions
shown, ``answered`` the answers that count (an undone answer is counted in ``undone`` instead),
``time_per_answer_s`` runs from the question being stored to its answer arriving, over the answers
that count. Each statistic carries its n; one that cannot be computed is null with a note.

Example:
    >>> from app.domain.analysis.source import Comparison
    >>> rows = (Comparison("A", "path", "a", 3.0, False), Comparison("A", "path", "b", 5.0, True))
    >>> doc = analyse_questions(rows).to_dict()
    >>> doc["per_participant"][0]["answered"], doc["per_participant"][0]["undone"], doc["time_per_answer_s"]["n"]
    (1, 1, 1)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from app.domain.analysis.describe import Summary, describe
from app.domain.analysis.source import Comparison


@dataclass(frozen=True)
class ParticipantQuestions:
    """One participant's questions: shown, answered (counting), undone, and their answers' times (s)."""

    participant: str
    asked: int
    answered: int
    undone: int
    time_to_answer_s: Summary

    def to_dict(self) -> dict[str, Any]:
        return {
            "participant": self.participant,
            "asked": self.asked,
            "answered": self.answered,
            "undone": self.undone,
            "time_to_answer_s": self.time_to_answer_s.to_dict(),
        }


@dataclass(frozen=True)
class Questions:
    """Per participant asked any question, and over them: questions answered per participant (n =
    participants) and the time per answer (n = answers)."""

    per_participant: tuple[ParticipantQuestions, ...]
    answered_per_participant: Summary
    time_per_answer_s: Summary

    def to_dict(self) -> dict[str, Any]:
        return {
            "per_participant": [p.to_dict() for p in self.per_participant],
            "answered_per_participant": self.answered_per_participant.to_dict(),
            "time_per_answer_s": self.time_per_answer_s.to_dict(),
        }


def analyse_questions(comparisons: tuple[Comparison, ...]) -> Questions:
    """The :class:`Questions` of a database's comparison rows (in id order)."""
    people: dict[str, list[Comparison]] = {}
    for c in comparisons:
        people.setdefault(c.participant, []).append(c)
    per = tuple(
        ParticipantQuestions(
            name,
            len(rows),
            sum(c.counts for c in rows),
            sum(c.answer is not None and c.undone for c in rows),
            describe(_times(rows)),
        )
        for name, rows in people.items()
    )
    return Questions(per, describe(p.answered for p in per), describe(_times(comparisons)))


def _times(rows: tuple[Comparison, ...] | list[Comparison]) -> list[float]:
    return [c.time_to_answer_s for c in rows if c.counts and c.time_to_answer_s is not None]
