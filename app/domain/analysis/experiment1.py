"""Experiment 1 (the participants' own preferences): effort until satisfied, ratings, workload.

Per participant and scenario (the paper's Fig. A and its "16.5 s"):

- ``feedback``: path demonstrations given in the scenario — scenario 1's training demonstration
  counts, as in the paper, plus every correction in the review step. The velocity demonstration
  is not feedback: speed is trained once.
- ``interaction_time_s``: hands on the robot until satisfied — the summed durations (s) of those
  same path demonstrations, each the time from its first to its last recorded sample. The
  velocity demonstration is left out because it may have been made with the speed sliders
  (hands off the arm); its duration is kept apart as ``velocity_time_s``.
- ``wall_time_s``: what the store keeps (``feedback.interaction_time_s``): wall-clock seconds from
  the scenario's first step to Continue, so it includes planning, watching and rating.

Ratings: the three statements for the first trajectory of every scenario (before any correction,
Fig. B) and for the last one (the one the participant was satisfied with). NASA-TLX: each scale
(0-100) and the raw TLX, the unweighted mean of the six.

Example:
    >>> from app.domain.analysis.source import StudyData
    >>> result = analyse_experiment1(StudyData.empty(), ())
    >>> result.to_dict()["feedback"]["scenario-1"]
    {'n': 0, 'mean': None, 'sd': None, 'median': None, 'min': None, 'max': None, 'note': 'no values'}
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from app.domain.analysis.describe import Summary, describe
from app.domain.analysis.source import StudyData
from app.domain.protocol import E1_STATEMENTS, SCENARIOS, TLX_SCALES

EXPERIMENT = "experiment-1"


@dataclass(frozen=True)
class Effort:
    """One participant's effort in one scenario (see the module for each measure's definition).

    Example:
        >>> Effort("P01", "scenario-1", 2, 1, 21.5, 95.0, 8.0).interaction_time_s
        21.5
    """

    participant: str
    scenario: str
    feedback: int
    corrections: int
    interaction_time_s: float
    wall_time_s: float | None  # None: the store holds no effort row for this scenario
    velocity_time_s: float


@dataclass(frozen=True)
class LikertAnswer:
    """One rating of the ``first`` or ``last`` trajectory of a scenario.

    Example:
        >>> LikertAnswer("P01", "scenario-2", "first", 12, E1_STATEMENTS[0], 6).value
        6
    """

    participant: str
    scenario: str
    plan: str  # first | last
    plan_id: int
    statement: str
    value: int


@dataclass(frozen=True)
class Experiment1:
    """Experiment 1's per-participant values and their summaries, keyed by scenario (and statement).

    Example:
        >>> Experiment1((), (), (), {}, {}, {}, {}, describe([]), {}, {}, {}).participants
        ()
    """

    participants: tuple[str, ...]
    effort: tuple[Effort, ...]
    likert: tuple[LikertAnswer, ...]
    feedback: dict[str, Summary]
    corrections: dict[str, Summary]
    interaction_time_s: dict[str, Summary]
    wall_time_s: dict[str, Summary]
    interaction_time_all_s: Summary
    likert_first: dict[str, dict[str, Summary]]
    likert_last: dict[str, dict[str, Summary]]
    tlx: dict[str, Summary]
    tlx_answers: tuple[tuple[str, dict[str, float]], ...] = ()

    def to_dict(self) -> dict[str, Any]:
        def per(d: dict[str, Summary]) -> dict[str, Any]:
            return {k: v.to_dict() for k, v in d.items()}

        return {
            "n": len(self.participants),
            "feedback": per(self.feedback),
            "corrections": per(self.corrections),
            "interaction_time_s": per(self.interaction_time_s),
            "wall_time_s": per(self.wall_time_s),
            "interaction_time_all_scenarios_s": self.interaction_time_all_s.to_dict(),
            "likert_first": {s: per(v) for s, v in self.likert_first.items()},
            "likert_last": {s: per(v) for s, v in self.likert_last.items()},
            "tlx": per(self.tlx),
            "per_participant": [vars(e) for e in self.effort],
            "tlx_per_participant": [{"participant": p, **scales} for p, scales in self.tlx_answers],
        }


def analyse_experiment1(data: StudyData, participants: Sequence[str]) -> Experiment1:
    """Experiment 1's measures over ``participants`` (those who finished it)."""
    members = tuple(participants)
    effort = tuple(_effort(data, p, s) for p in members for s in SCENARIOS)
    likert = tuple(a for p in members for s in SCENARIOS for a in _likert(data, p, s))
    tlx_answers = tuple(_tlx(data, p) for p in members)
    answered = [(p, scales) for p, scales in tlx_answers if scales]

    def by_scenario(field: str) -> dict[str, Summary]:
        return {
            s: describe(getattr(e, field) for e in effort if e.scenario == s and getattr(e, field) is not None)
            for s in SCENARIOS
        }

    def ratings(which: str) -> dict[str, dict[str, Summary]]:
        return {
            s: {
                st: describe(a.value for a in likert if a.scenario == s and a.plan == which and a.statement == st)
                for st in E1_STATEMENTS
            }
            for s in SCENARIOS
        }

    return Experiment1(
        participants=members,
        effort=effort,
        likert=likert,
        feedback=by_scenario("feedback"),
        corrections=by_scenario("corrections"),
        interaction_time_s=by_scenario("interaction_time_s"),
        wall_time_s=by_scenario("wall_time_s"),
        interaction_time_all_s=describe(e.interaction_time_s for e in effort),
        likert_first=ratings("first"),
        likert_last=ratings("last"),
        tlx={k: describe(scales[k] for _, scales in answered) for k in (*TLX_SCALES, "raw_tlx")},
        tlx_answers=tuple(answered),
    )


def _effort(data: StudyData, participant: str, scenario: str) -> Effort:
    demos = [
        d
        for d in data.demonstrations
        if d.participant == participant and d.experiment == EXPERIMENT and d.scenario == scenario
    ]
    path = [d for d in demos if d.kind != "velocity"]
    walls = [f.wall_time_s for f in data.feedback if f.participant == participant and f.scenario == scenario]
    return Effort(
        participant=participant,
        scenario=scenario,
        feedback=len(path),
        corrections=sum(d.purpose == "correction" for d in path),
        interaction_time_s=float(sum(d.duration_s for d in path)),
        wall_time_s=walls[-1] if walls else None,
        velocity_time_s=float(sum(d.duration_s for d in demos if d.kind == "velocity")),
    )


def _likert(data: StudyData, participant: str, scenario: str) -> list[LikertAnswer]:
    """Ratings of the step's first trajectory (none if the arm refused it) and of its last rated one."""
    step = f"e1-{scenario}-review"
    plans = sorted(p.id for p in data.plans if p.participant == participant and p.step == step)
    rated = [
        r for r in data.ratings if r.participant == participant and r.step == step and r.statement in E1_STATEMENTS
    ]
    if not plans or not rated:
        return []
    last = max(r.plan_id for r in rated)
    out = []
    for which, plan_id in (("first", plans[0]), ("last", last)):
        answers: dict[str, int] = {}
        for r in rated:
            if r.plan_id == plan_id:
                answers[r.statement] = r.value  # a repeated answer replaces the earlier one
        out += [LikertAnswer(participant, scenario, which, plan_id, st, v) for st, v in answers.items()]
    return out


def _tlx(data: StudyData, participant: str) -> tuple[str, dict[str, float]]:
    answers = [t for t in data.tlx if t.participant == participant and t.step == "e1-tlx"]
    if not answers:
        return participant, {}
    last = answers[-1]
    return participant, {**last.scales, "raw_tlx": last.raw_tlx}
