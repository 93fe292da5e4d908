"""Rows the session writes and reads back: demonstrations, weights, events, feedback, ground truth.

Writers take the open transaction's connection, so a session action commits all its rows or none.
"""

from __future__ import annotations

import json
import sqlite3
import time
from collections.abc import Callable
from typing import Any

import planner
from app.domain.conditions import conditions_for
from app.domain.evaluation import Composed
from app.domain.exceptions import ConcurrentUpdateError
from app.domain.participant_steps import step_after, steps_of
from app.domain.protocol import SCENARIOS, Step, training_scenario
from app.domain.snapshot import ParticipantRecord
from app.domain.store import Store, insert
from app.domain.stored_study import conn_study
from app.provenance import provenance
from planner import Context, Trajectory, Weights

# A session action's writes: given the open connection, its result and the participant columns it changes.
Work = Callable[[sqlite3.Connection], tuple[Any, dict[str, Any]]]


def commit_changes(
    store: Store, p: ParticipantRecord, work: Work | dict[str, Any], event: tuple[str, dict[str, Any]]
) -> Any:
    """One transaction: check nobody changed the participant since ``p`` was read (its
    ``revision``), do ``work``, apply its participant changes, bump ``revision``, log ``event``.

    ``work`` may be a plain dict of participant changes. Returns what ``work`` returned. Raises
    :class:`ConcurrentUpdateError` (nothing written) when another window changed the participant.
    """
    now = time.time()
    with store.transaction() as conn:
        rev = conn.execute("SELECT revision FROM participants WHERE participant = ?", (p.participant,)).fetchone()[0]
        if rev != p.revision:
            raise ConcurrentUpdateError(f"participant {p.participant!r} changed in another window; reload and retry")
        result, changes = work(conn) if callable(work) else (None, dict(work))
        changes = {k: json.dumps(v) if isinstance(v, dict) else v for k, v in changes.items()}
        sets = ", ".join(f"{k} = ?" for k in changes)
        conn.execute(
            f"UPDATE participants SET {sets + ', ' if sets else ''}revision = revision + 1, updated_at = ? "
            "WHERE participant = ?",
            (*changes.values(), now, p.participant),
        )
        step = p.step.id if "step" not in changes else changes["step"]
        log_event(conn, p.participant, step, p.scenario, event[0], event[1], now)
    return result


def log_event(
    conn: sqlite3.Connection,
    participant: str,
    step: Step | str,
    scenario: str | None,
    kind: str,
    detail: dict[str, Any],
    now: float,
) -> None:
    """One row of ``events``: what happened, in which step and scenario, with JSON details."""
    insert(
        conn,
        "events",
        {
            "participant": participant,
            "created_at": now,
            "step": step.id if isinstance(step, Step) else step,
            "scenario": scenario,
            "kind": kind,
            "detail_json": json.dumps(detail, default=str),
        },
    )


def create_participant(conn: sqlite3.Connection, participant: str, mode: str, weights: Weights, now: float) -> None:
    """Sign a new participant in at the mode's first step (no-op if another process just did).

    Participants are numbered 0, 1, … in sign-in order; counterbalancing (training scenario,
    presentation order) follows the order among study participants only, so free-play sessions of
    the experimenter do not unbalance it. A training scenario the experimenter assigned when
    creating the ID (the ``roster`` table) replaces the alternation.
    """
    if conn.execute("SELECT 1 FROM participants WHERE participant = ?", (participant,)).fetchone():
        return
    number = conn.execute("SELECT COALESCE(MAX(number) + 1, 0) FROM participants").fetchone()[0]
    study_index = conn.execute("SELECT COUNT(*) FROM participants WHERE mode = 'study'").fetchone()[0]
    planned = conn.execute("SELECT training_scenario FROM roster WHERE participant = ?", (participant,)).fetchone()
    training = (planned[0] if planned and planned[0] else training_scenario(study_index)) if mode == "study" else None
    study = conn_study(conn)
    condition, order = conditions_for(study, mode, study_index)  # balanced by sign-in order
    first, scenario = steps_of(study, mode, order)[0], SCENARIOS[0]
    insert(
        conn,
        "participants",
        {
            "participant": participant,
            "number": number,
            "created_at": now,
            "mode": mode,
            "training_scenario": training,
            "condition": condition,
            "condition_order": order,
            "step": first.id,
            "scenario": scenario,
            "context_json": planner.load_scenario(scenario).to_dict(),
            "weights_json": weights.to_dict(),
            "plan_id": None,
            "step_started_at": now,
            "revision": 1,
            "updated_at": now,
            **provenance(),  # which code ran this session: a resumed one keeps its first
        },
    )
    insert(
        conn,
        "weights",
        {
            "participant": participant,
            "created_at": now,
            "step": first.id,
            "scenario": scenario,
            "reason": "initial",
            "weights_json": weights.to_dict(),
        },
    )
    log_event(conn, participant, first, scenario, "step_started", {"step": first.id}, now)


def enter_step(conn: sqlite3.Connection, p: ParticipantRecord, step: Step, now: float) -> dict[str, Any]:
    """Log the start of ``step``; the participant changes that move there (its scenario loaded,
    no plan shown yet)."""
    changes: dict[str, Any] = {"step": step.id, "step_started_at": now, "plan_id": None}
    if step.scenario is not None:
        changes.update(scenario=step.scenario, context_json=planner.load_scenario(step.scenario).to_dict())
    log_event(conn, p.participant, step, step.scenario or p.scenario, "step_started", {"step": step.id}, now)
    return changes


def insert_demonstration(
    conn: sqlite3.Connection,
    p: ParticipantRecord,
    traj: Trajectory,
    kind: str,
    purpose: str,
    learned: bool,
    now: float,
    scenario: str | None = None,
    context: Context | None = None,
) -> int:
    """Store a demonstration as given (raw samples) with its summary numbers; its id."""
    return insert(
        conn,
        "demonstrations",
        {
            "participant": p.participant,
            "created_at": now,
            "experiment": p.step.experiment,
            "step": p.step.id,
            "scenario": scenario or p.scenario,
            "kind": kind,
            "purpose": purpose,
            "learned": int(learned),
            "n_samples": int(traj.t.shape[0]),
            "duration_s": traj.duration,
            "length_m": traj.length,
            "context_json": (context or p.context).to_dict(),
            "trajectory_json": traj.to_dict(),
        },
    )


def insert_weights(
    conn: sqlite3.Connection,
    p: ParticipantRecord,
    weights: Weights,
    reason: str,
    part: str | None,
    demonstration_id: int | None,
    now: float,
) -> int:
    """Store one weight update (``reason``: initial, demonstration, experiment-2-training); its id."""
    return insert(
        conn,
        "weights",
        {
            "participant": p.participant,
            "created_at": now,
            "step": p.step.id,
            "scenario": p.scenario,
            "reason": reason,
            "part": part,
            "demonstration_id": demonstration_id,
            "weights_json": weights.to_dict(),
        },
    )


def ground_truth(store: Store, participant: str, scenario: str) -> list[Trajectory]:
    """The participant's experiment-2 ground-truth demonstrations in one scenario, in order."""
    rows = store.rows(
        "SELECT trajectory_json FROM demonstrations WHERE participant = ? AND scenario = ? "
        "AND purpose = 'ground_truth' AND experiment = 'experiment-2' ORDER BY id",
        (participant, scenario),
    )
    return [Trajectory.from_dict(json.loads(r["trajectory_json"])) for r in rows]


def ground_truth_mean(store: Store, participant: str, scenario: str) -> Trajectory:
    """The stored mean of those demonstrations (written when experiment 2's training ran)."""
    rows = store.rows(
        "SELECT trajectory_json FROM demonstrations WHERE participant = ? AND scenario = ? "
        "AND purpose = 'ground_truth_mean' ORDER BY id DESC LIMIT 1",
        (participant, scenario),
    )
    return Trajectory.from_dict(json.loads(rows[0]["trajectory_json"]))


def store_training(
    conn: sqlite3.Connection,
    p: ParticipantRecord,
    means: dict[str, Trajectory],
    contexts: dict[str, Context],
    train_on: str,
    weights: Weights,
    now: float,
) -> dict[str, Any]:
    """Store the ground-truth means (the training one marked learned) and the trained weights;
    the participant changes that install those weights."""
    train_id = None
    for name, mean in means.items():
        did = insert_demonstration(
            conn, p, mean, "path", "ground_truth_mean", name == train_on, now, scenario=name, context=contexts[name]
        )
        train_id = did if name == train_on else train_id
    insert_weights(conn, p, weights, "experiment-2-training", "path", train_id, now)
    return {"weights_json": weights.to_dict(), "plan_id": None}


def record_feedback(conn: sqlite3.Connection, p: ParticipantRecord, now: float) -> None:
    """Experiment 1's effort measures for the scenario being left.

    ``feedback_count`` counts path demonstrations (the paper counts scenario 1's training
    demonstration as feedback); the velocity demonstration is counted apart since speed is trained
    once. ``interaction_time_s`` runs from the scenario's first step to "satisfied";
    ``demonstration_time_s`` sums the demonstrations' own durations (time spent moving the arm).
    """
    rows = conn.execute(
        "SELECT kind, purpose, duration_s FROM demonstrations WHERE participant = ? AND "
        "experiment = 'experiment-1' AND scenario = ?",
        (p.participant, p.scenario),
    ).fetchall()
    path = [r for r in rows if r["kind"] != "velocity"]
    started = conn.execute(
        "SELECT MIN(created_at) FROM events WHERE participant = ? AND kind = 'step_started' AND step LIKE ?",
        (p.participant, f"e1-{p.scenario}-%"),
    ).fetchone()[0]
    plans = conn.execute(
        "SELECT COUNT(*) FROM plans WHERE participant = ? AND step = ?", (p.participant, p.step.id)
    ).fetchone()[0]
    insert(
        conn,
        "feedback",
        {
            "participant": p.participant,
            "created_at": now,
            "experiment": "experiment-1",
            "scenario": p.scenario,
            "feedback_count": len(path),
            "corrections": sum(r["purpose"] == "correction" for r in rows),
            "velocity_demonstrations": len(rows) - len(path),
            "plans": plans,
            "demonstration_time_s": float(sum(r["duration_s"] for r in rows)),
            "interaction_time_s": now - (started if started is not None else p.step_started_at),
        },
    )


def insert_execution(
    conn: sqlite3.Connection, p: ParticipantRecord, plan_id: int, metrics: dict[str, Any], now: float
) -> int:
    """One run of plan ``plan_id`` on the arm, with the metrics the arm reported; its id."""
    row = {"participant": p.participant, "created_at": now, "step": p.step.id, "scenario": p.scenario}
    return insert(conn, "executions", {**row, "plan_id": plan_id, "metrics_json": metrics})


def insert_likert(
    conn: sqlite3.Connection, p: ParticipantRecord, plan_id: int, statement: str, value: int, now: float
) -> None:
    """One 7-point answer about plan ``plan_id``."""
    row = {"participant": p.participant, "created_at": now, "experiment": p.step.experiment, "step": p.step.id}
    insert(conn, "likert", {**row, "scenario": p.scenario, "plan_id": plan_id, "statement": statement, "value": value})


def insert_tlx(conn: sqlite3.Connection, p: ParticipantRecord, scales: dict[str, float], now: float) -> None:
    """One NASA-TLX questionnaire (the six scales, 0-100)."""
    row = {"participant": p.participant, "created_at": now, "experiment": p.step.experiment, "step": p.step.id}
    insert(conn, "tlx", {**row, **scales})


def store_demonstration(
    conn: sqlite3.Connection,
    p: ParticipantRecord,
    traj: Trajectory,
    kind: str,
    purpose: str,
    learned: Weights | None,
    training: dict[str, Any] | None,
    ground_truth_done: bool,
    now: float,
) -> tuple[int, dict[str, Any]]:
    """A demonstration, the weights learned from it, experiment 2's training once its ground truth is
    complete, and the next step where this one ends; the demonstration's id and the participant changes."""
    demo_id = insert_demonstration(conn, p, traj, kind, purpose, learned is not None, now)
    changes: dict[str, Any] = {}
    if learned is not None:
        wid = insert_weights(conn, p, learned, "demonstration", kind, demo_id, now)
        conn.execute("UPDATE demonstrations SET weights_id = ? WHERE id = ?", (wid, demo_id))
        changes = {"weights_json": learned.to_dict(), "plan_id": None}
    if training is not None:
        changes = store_training(conn, p, **training, now=now)
    if (learned is not None and p.step.kind in ("path", "velocity")) or ground_truth_done:
        changes.update(enter_step(conn, p, step_after(p.steps, p.step.id), now))
    return demo_id, changes


def insert_plan(conn: sqlite3.Connection, p: ParticipantRecord, c: Composed, now: float) -> dict[str, Any]:
    """A plan shown to the participant, with the weights it was planned with; its JSON document (with ``id``)."""
    traj = Trajectory.from_dict(c.document["trajectory"])
    wid = conn.execute("SELECT MAX(id) FROM weights WHERE participant = ?", (p.participant,)).fetchone()[0]
    row = {"participant": p.participant, "created_at": now, "experiment": p.step.experiment, "step": p.step.id}
    plan_id = insert(
        conn,
        "plans",
        {
            **row,
            "scenario": p.scenario,
            "source": c.source,
            "position": c.position,
            "weights_id": wid,
            "duration_s": traj.duration,
            "length_m": traj.length,
            "distance_error": c.distance_error,
            "feature_errors_json": c.feature_errors,
            "context_json": p.context.to_dict(),
            "plan_json": "{}",
        },
    )
    full = {"id": plan_id, "scenario": p.scenario, **c.document}
    conn.execute("UPDATE plans SET plan_json = ? WHERE id = ?", (json.dumps(full), plan_id))
    return full
