"""Experiment 2 (given preferences): each shown trajectory's errors and rating, and the tests.

Per participant, scenario and trajectory (``optimized``, ``dummy-1``, ``dummy-2``, the source
names ``prefteach export`` writes in plans.csv):

- ``distance_error``: the paper's Table — mean distance of 80 arc-length samples to the mean of
  the participant's four ground-truth demonstrations, over the start–goal distance (unitless),
  as the store computed it when the trajectory was shown;
- ``feature_error_<preference>``: |Φ(ξ) − Φ(ξ_GT)| per path preference (the spider plot);
- ``rating``: "The robot adhered to the demonstrated preferences" (1-7).

Beyond the paper, per scenario: Friedman over the three trajectories' ratings and Wilcoxon
signed-rank tests optimised vs each dummy, Holm-corrected within the scenario, with the
matched-pairs rank-biserial r (see :mod:`app.domain.analysis.inference`).

Example:
    >>> from app.domain.analysis.source import StudyData
    >>> result = analyse_experiment2(StudyData.empty(), ())
    >>> result.to_dict()["tests"]["scenario-1"]["friedman"]
    {'statistic': None, 'p': None, 'n': 0, 'note': 'needs at least 3 participants'}
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from app.domain.analysis.describe import Summary, describe
from app.domain.analysis.inference import TestResult, friedman, holm, wilcoxon
from app.domain.analysis.source import StudyData
from app.domain.export import PATH_PREFERENCES
from app.domain.protocol import E2_STATEMENTS, PRESENTED, SCENARIOS

OPTIMIZED, DUMMIES = PRESENTED[0], PRESENTED[1:]
STATEMENT = E2_STATEMENTS[0]


def comparison(dummy: str) -> str:
    """The JSON key of one pairwise test, e.g. ``optimized vs dummy-1``.

    Example:
        >>> [comparison(d) for d in DUMMIES]
        ['optimized vs dummy-1', 'optimized vs dummy-2']
    """
    return f"{OPTIMIZED} vs {dummy}"


@dataclass(frozen=True)
class Shown:
    """One trajectory one participant was shown in one scenario, with its errors and rating.

    Example:
        >>> Shown("P01", "scenario-2", "dummy-2", 1, "scenario-3", 0.31, {"height": 0.1}, 3).rating
        3
    """

    participant: str
    scenario: str
    source: str
    position: int | None
    training_scenario: str | None
    distance_error: float | None
    feature_errors: dict[str, float]
    rating: int | None  # None: not rated (e.g. the experimenter skipped the step)

    def to_dict(self) -> dict[str, Any]:
        errors = {f"feature_error_{k}": self.feature_errors.get(k) for k in PATH_PREFERENCES}
        return {
            "participant": self.participant,
            "scenario": self.scenario,
            "source": self.source,
            "position": self.position,
            "training_scenario": self.training_scenario,
            "distance_error": self.distance_error,
            **errors,
            "rating": self.rating,
        }


@dataclass(frozen=True)
class Experiment2:
    """Experiment 2's rows and summaries, keyed by scenario then source (then preference).

    Example:
        >>> Experiment2((), (), {}, {}, {}, {}, {}).participants
        ()
    """

    participants: tuple[str, ...]
    shown: tuple[Shown, ...]
    distance_error: dict[str, dict[str, Summary]]
    feature_errors: dict[str, dict[str, dict[str, Summary]]]
    likert: dict[str, dict[str, Summary]]
    tests: dict[str, dict[str, Any]]
    training: dict[str, int]

    def to_dict(self) -> dict[str, Any]:
        def per(d: dict[str, Summary]) -> dict[str, Any]:
            return {k: v.to_dict() for k, v in d.items()}

        return {
            "n": len(self.participants),
            "statement": STATEMENT,
            "training_scenarios": dict(self.training),
            "distance_error": {s: per(v) for s, v in self.distance_error.items()},
            "feature_errors": {s: {src: per(v) for src, v in d.items()} for s, d in self.feature_errors.items()},
            "likert": {s: per(v) for s, v in self.likert.items()},
            "tests": {
                s: {
                    "friedman": t["friedman"].to_dict(),
                    "wilcoxon": {k: r.to_dict() for k, r in t["wilcoxon"].items()},
                    "holm_family": t["holm_family"],
                }
                for s, t in self.tests.items()
            },
            "per_trajectory": [s.to_dict() for s in self.shown],
        }


def analyse_experiment2(data: StudyData, participants: Sequence[str]) -> Experiment2:
    """Experiment 2's measures over ``participants`` (those who finished it)."""
    members = tuple(participants)
    trained = {p.participant: p.training_scenario for p in data.participants}
    shown = tuple(x for p in members for s in SCENARIOS for x in _shown(data, p, s, trained.get(p)))

    def of(s: str, src: str) -> list[Shown]:
        return [x for x in shown if x.scenario == s and x.source == src]

    training: dict[str, int] = {}
    for p in members:
        key = trained.get(p) or "unknown"
        training[key] = training.get(key, 0) + 1
    return Experiment2(
        participants=members,
        shown=shown,
        distance_error={
            s: {
                src: describe(x.distance_error for x in of(s, src) if x.distance_error is not None) for src in PRESENTED
            }
            for s in SCENARIOS
        },
        feature_errors={
            s: {
                src: {
                    k: describe(x.feature_errors[k] for x in of(s, src) if k in x.feature_errors)
                    for k in PATH_PREFERENCES
                }
                for src in PRESENTED
            }
            for s in SCENARIOS
        },
        likert={
            s: {src: describe(x.rating for x in of(s, src) if x.rating is not None) for src in PRESENTED}
            for s in SCENARIOS
        },
        tests={s: _tests(shown, members, s) for s in SCENARIOS},
        training=training,
    )


def ratings_table(shown: Sequence[Shown], participants: Sequence[str], scenario: str) -> dict[str, dict[str, int]]:
    """participant → source → rating in ``scenario`` (participants with no rating are absent).

    Example:
        >>> ratings_table([Shown("A", "scenario-1", "optimized", 0, None, 0.1, {}, 6)], ["A"], "scenario-1")
        {'A': {'optimized': 6}}
    """
    out: dict[str, dict[str, int]] = {}
    for x in shown:
        if x.scenario == scenario and x.participant in participants and x.rating is not None:
            out.setdefault(x.participant, {})[x.source] = x.rating
    return out


def _tests(shown: Sequence[Shown], participants: Sequence[str], scenario: str) -> dict[str, Any]:
    table = ratings_table(shown, participants, scenario)
    complete = [row for row in table.values() if all(src in row for src in PRESENTED)]
    pairs: dict[str, TestResult] = {}
    for dummy in DUMMIES:
        both = [row for row in table.values() if OPTIMIZED in row and dummy in row]
        pairs[comparison(dummy)] = wilcoxon([r[OPTIMIZED] for r in both], [r[dummy] for r in both])
    return {
        "friedman": friedman([[row[src] for src in PRESENTED] for row in complete]),
        "wilcoxon": holm(pairs),
        "holm_family": sorted(k for k, r in pairs.items() if r.p is not None),
    }


def _shown(data: StudyData, participant: str, scenario: str, training: str | None) -> list[Shown]:
    """The last plan of each source in the scenario's rate step, with its last rating."""
    step = f"e2-{scenario}-rate"
    plans = {p.source: p for p in data.plans if p.participant == participant and p.step == step}
    ratings = {
        r.plan_id: r.value
        for r in data.ratings
        if r.participant == participant and r.step == step and r.statement == STATEMENT
    }
    return [
        Shown(
            participant,
            scenario,
            src,
            plan.position,
            training,
            plan.distance_error,
            plan.feature_errors,
            ratings.get(plan.id),
        )
        for src, plan in ((s, plans[s]) for s in PRESENTED if s in plans)
    ]
