"""What a participant's session looks like now, read back from the study store.

Nothing is cached between calls: every session action starts from a fresh :class:`ParticipantRecord`
so two windows (or processes) on one participant never act on stale state.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

from app.domain.exceptions import StoreError
from app.domain.participant_steps import step_in, steps_of
from app.domain.protocol import (
    GROUND_TRUTH_PER_SCENARIO,
    PRESENTED,
    REVIEW_TIME_LIMIT_S,
    Progress,
    Step,
    allowed_actions,
    demo_kinds,
)
from app.domain.protocol import statements as step_statements
from app.domain.store import Store
from app.domain.stored_study import stored_study
from planner import Context, InvalidWeightsError, Trajectory, Weights


@dataclass(frozen=True)
class ParticipantRecord:
    """One row of ``participants``, decoded: the protocol position and the learned weights.

    ``step_started_at`` is a Unix time (s); ``revision`` grows with every change to the session,
    so a reader can tell that what it read is out of date.

    Example (``db_path``: a study database file):
        >>> from app.domain.session import TeachingSession
        >>> session = TeachingSession.open(db_path, "PR01")   # a new study participant
        >>> store = Store.open(db_path)
        >>> before = load_participant(store, "PR01")
        >>> _ = session.set_scenario("scenario-2")
        >>> after = load_participant(store, "PR01")   # read afresh: the record itself never changes
        >>> before.step.id, (before.scenario, before.revision), (after.scenario, after.revision)
        ('familiarisation', ('scenario-1', 1), ('scenario-2', 2))
        >>> store.close(); session.close()
    """

    participant: str
    number: int
    study_index: int  # how many study participants signed in before (counterbalancing skips free play)
    mode: str
    training_scenario: str | None
    step: Step
    scenario: str | None
    context: Context
    weights: Weights
    plan_id: int | None
    step_started_at: float
    revision: int
    steps: tuple[Step, ...]  # every step of this participant, in their order

    @classmethod
    def from_row(cls, row: dict[str, Any], steps: tuple[Step, ...]) -> ParticipantRecord:
        try:
            weights = Weights.from_dict(json.loads(row["weights_json"]))
        except InvalidWeightsError as exc:  # a database written by a planner with other features
            raise StoreError(
                f"participant {row['participant']!r}: the stored weights do not fit this planner ({exc}); "
                "export the database (prefteach export) and continue in a new one"
            ) from None
        return cls(
            participant=row["participant"],
            number=int(row["number"]),
            study_index=int(row["study_index"]),
            mode=row["mode"],
            training_scenario=row["training_scenario"],
            step=step_in(steps, row["step"]),
            scenario=row["scenario"],
            context=Context.from_dict(json.loads(row["context_json"])),
            weights=weights,
            plan_id=row["plan_id"],
            step_started_at=float(row["step_started_at"]),
            revision=int(row["revision"]),
            steps=steps,
        )


def load_participant(store: Store, participant: str) -> ParticipantRecord | None:
    """The participant's current row, or ``None`` if they never signed in."""
    rows = store.rows(
        "SELECT p.*, (SELECT COUNT(*) FROM participants q WHERE q.mode = 'study' AND q.number < p.number) "
        "AS study_index FROM participants p WHERE p.participant = ?",
        (participant,),
    )
    if not rows:
        return None
    row = rows[0]
    return ParticipantRecord.from_row(row, steps_of(stored_study(store), row["mode"], row["condition_order"]))


def progress(store: Store, p: ParticipantRecord) -> Progress:
    """What has happened in the current step: plan shown, executed, rated, demonstrations given."""
    says = step_statements(p.step)
    executed, unexecutable = False, False
    rated: frozenset[str] = frozenset()
    if p.plan_id is not None:
        executed = bool(
            store.rows("SELECT 1 FROM executions WHERE plan_id = ? AND participant = ?", (p.plan_id, p.participant))
        )
        unexecutable = bool(
            store.rows(
                "SELECT 1 FROM events WHERE participant = ? AND kind = 'execution_failed' AND "
                "json_extract(detail_json, '$.plan_id') = ?",
                (p.participant, p.plan_id),
            )
        )
        rows = store.rows(
            "SELECT statement FROM likert WHERE plan_id = ? AND participant = ?", (p.plan_id, p.participant)
        )
        rated = frozenset(r["statement"] for r in rows)
    gt = store.rows(
        "SELECT COUNT(*) AS n FROM demonstrations WHERE participant = ? AND step = ? AND purpose = 'ground_truth'",
        (p.participant, p.step.id),
    )[0]["n"]
    shown = store.rows(
        "SELECT COUNT(*) AS n FROM plans WHERE participant = ? AND step = ?", (p.participant, p.step.id)
    )[0]["n"]
    return Progress(
        has_plan=p.plan_id is not None,
        executed=executed,
        unexecutable=unexecutable,
        rated=rated,
        statements=says,
        ground_truth=gt,
        shown=shown,
    )


def plan_document(store: Store, participant: str, plan_id: int) -> dict[str, Any] | None:
    """The JSON the participant was shown for one of their plans (``None`` if not theirs)."""
    rows = store.rows("SELECT plan_json FROM plans WHERE id = ? AND participant = ?", (plan_id, participant))
    return json.loads(rows[0]["plan_json"]) if rows else None


def demonstration_document(store: Store, participant: str, demonstration_id: Any) -> dict[str, Any] | None:
    """One of the participant's demonstrations with its trajectory (``None`` if not theirs)."""
    rows = store.rows("SELECT * FROM demonstrations WHERE id = ? AND participant = ?", (demonstration_id, participant))
    if not rows:
        return None
    row = rows[0]
    return {
        **{k: v for k, v in row.items() if not k.endswith("_json")},
        "trajectory": json.loads(row["trajectory_json"]),
        "context": json.loads(row["context_json"]),
    }


def state_dict(store: Store, p: ParticipantRecord, prog: Progress) -> dict[str, Any]:
    """The JSON-able state a UI draws from (see :meth:`app.domain.session.TeachingSession.state`)."""
    steps = p.steps
    step_ids = [s.id for s in steps]
    demos = store.rows(
        "SELECT id, created_at, step, scenario, kind, purpose, learned, n_samples, duration_s, length_m "
        "FROM demonstrations WHERE participant = ? AND purpose != 'ground_truth_mean' ORDER BY id",
        (p.participant,),
    )
    history = [
        {
            **{k: r[k] for k in ("id", "created_at", "step", "scenario", "reason", "part", "demonstration_id")},
            "weights": json.loads(r["weights_json"]),
        }
        for r in store.rows("SELECT * FROM weights WHERE participant = ? ORDER BY id", (p.participant,))
    ]
    counts = {}
    if p.step.kind == "ground-truth":
        counts = {"ground_truth": prog.ground_truth, "ground_truth_needed": GROUND_TRUTH_PER_SCENARIO}
    if p.step.kind == "rate":
        counts = {"shown": prog.shown, "to_show": len(PRESENTED)}
    if p.step.kind == "review":
        corrections = sum(1 for d in demos if d["step"] == p.step.id and d["purpose"] == "correction")
        counts = {"plans": prog.shown, "corrections": corrections}
    allowed = allowed_actions(p.step, prog)
    return {
        "participant": p.participant,
        "mode": p.mode,
        "step": p.step.id,
        "step_kind": p.step.kind,
        "step_index": step_ids.index(p.step.id),
        "steps": step_ids,
        "experiment": p.step.experiment,
        "instructions": p.step.instructions,
        "allowed": allowed,
        "demo_kinds": list(demo_kinds(p.step)),
        "statements": [s for s in prog.statements if s not in prog.rated] if "rate" in allowed else [],
        "rated": sorted(prog.rated),
        "executed": prog.executed,
        "progress": counts,
        "step_started_at": p.step_started_at,
        "time_limit_s": REVIEW_TIME_LIMIT_S if p.step.kind == "review" else None,
        "scenario": p.scenario,
        "context": p.context.to_dict(),
        "plan": plan_document(store, p.participant, p.plan_id) if p.plan_id is not None else None,
        "weights": p.weights.to_dict(),
        "history": history,
        "demonstrations": demos,
        "revision": p.revision,
    }


def trajectory_of(doc: Any) -> Trajectory:
    """A :class:`Trajectory` from a bare ``{"t", "x", "v"?}`` dict or one nested under ``"trajectory"``."""
    if isinstance(doc, Trajectory):
        return doc
    if isinstance(doc, dict) and "trajectory" in doc:
        doc = doc["trajectory"]
    if not isinstance(doc, dict):
        raise TypeError(f"expected a trajectory dict, got {type(doc).__name__}")
    return Trajectory.from_dict({k: doc[k] for k in ("t", "x", "v") if k in doc})
