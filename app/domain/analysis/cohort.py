"""Who is in each part of the analysis, and who is left out of which part and why.

A study participant is in experiment 1 once they have passed its NASA-TLX (every step of
experiment 1 is behind them) and in experiment 2 once the protocol reached ``done``. Someone who
stopped in experiment 2 still counts in experiment 1: each participant is left out of the part
they did not finish only. Free-play sessions follow no protocol and are in neither part.

Example:
    >>> from app.domain.analysis.source import Participant
    >>> people = (
    ...     Participant("A", 0, "study", "done", "scenario-1"),
    ...     Participant("B", 1, "study", "e2-scenario-1-rate", "scenario-3"),
    ...     Participant("C", 2, "free", "free-play", None),
    ... )
    >>> cohort = select_cohort(people)
    >>> cohort.experiment1, cohort.experiment2
    (('A', 'B'), ('A',))
    >>> [(e.participant, e.part, e.reason) for e in cohort.excluded][:2]
    [('B', 'experiment2', 'did not finish experiment 2 (stopped at e2-scenario-1-rate)'),
     ('C', 'experiment1', 'free play')]
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from app.domain.analysis.source import Participant
from app.domain.protocol import STUDY_STEPS

PARTS = ("experiment1", "experiment2")  # the JSON's names of the two parts
FREE_PLAY = "free play"
_ORDER = [s.id for s in STUDY_STEPS]
_E1_LAST = _ORDER.index("e1-tlx")


@dataclass(frozen=True)
class Exclusion:
    """One participant left out of one part (``experiment1`` or ``experiment2``), with the reason.

    Example:
        >>> Exclusion("C", "experiment1", FREE_PLAY).to_dict()
        {'participant': 'C', 'part': 'experiment1', 'reason': 'free play'}
    """

    participant: str
    part: str
    reason: str

    def to_dict(self) -> dict[str, str]:
        return {"participant": self.participant, "part": self.part, "reason": self.reason}


@dataclass(frozen=True)
class Cohort:
    """The participants analysed in each part (sign-in order) and everyone left out.

    Example:
        >>> Cohort(("A",), (), ()).experiment1
        ('A',)
    """

    experiment1: tuple[str, ...]
    experiment2: tuple[str, ...]
    excluded: tuple[Exclusion, ...]

    def members(self, part: str) -> tuple[str, ...]:
        """The participants in ``part`` (one of :data:`PARTS`)."""
        return {"experiment1": self.experiment1, "experiment2": self.experiment2}[part]


def select_cohort(participants: Sequence[Participant]) -> Cohort:
    """Split ``participants`` into the two parts' members and the exclusions (see the module)."""
    e1: list[str] = []
    e2: list[str] = []
    excluded: list[Exclusion] = []
    for p in participants:
        if p.mode != "study":
            excluded += [Exclusion(p.participant, part, FREE_PLAY) for part in PARTS]
            continue
        if p.step not in _ORDER:  # a step this version does not know: say so rather than guess
            excluded += [Exclusion(p.participant, part, f"unknown protocol step {p.step!r}") for part in PARTS]
            continue
        at = _ORDER.index(p.step)
        if at > _E1_LAST:
            e1.append(p.participant)
        else:
            excluded.append(
                Exclusion(p.participant, "experiment1", f"did not finish experiment 1 (stopped at {p.step})")
            )
        if p.finished_study:
            e2.append(p.participant)
        else:
            reason = f"did not finish experiment 2 (stopped at {p.step})"
            if at <= _E1_LAST:
                reason = f"did not reach experiment 2 (stopped at {p.step})"
            excluded.append(Exclusion(p.participant, "experiment2", reason))
    return Cohort(tuple(e1), tuple(e2), tuple(excluded))
