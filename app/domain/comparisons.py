"""Comparison questions in the store, and the participant's belief rebuilt from their evidence.

A row of ``comparisons`` is written when a question is asked (both motions, the part, the
information gain in bits) and completed when it is answered (``answer`` a, b or same,
``time_to_answer_s`` from the question being stored to the answer arriving). "Undo last answer"
keeps the row and sets ``undone``; the belief is rebuilt without it.

The belief (:class:`planner.Belief`) is the participant's evidence in time order: the first learned
demonstration starts it (:meth:`planner.Belief.from_demonstration`), each later one is a corrective
demonstration (:meth:`planner.Belief.correct`: the person's motion preferred to the robot's plan)
and each answer not undone is told (:meth:`planner.Belief.tell`). Every update re-samples, so beliefs
are cached per evidence list: a session extends the cached one instead of replaying all of it.

Example:
    >>> ev = [Evidence("demonstration", 1, 0.0), Evidence("comparison", 4, 2.0)]
    >>> evidence_key(ev)
    (('demonstration', 1), ('comparison', 4))
"""

from __future__ import annotations

import json
import sqlite3
import threading
from collections import OrderedDict
from dataclasses import dataclass
from typing import Any

from app.domain.snapshot import ParticipantRecord, load_participant
from app.domain.store import Store, insert
from planner import Belief, Context, Question, Trajectory

BELIEF_SEED = 0  # one seed for every participant: a belief rebuilt from the same evidence is the same
CACHED_BELIEFS = 64  # beliefs kept in memory (one per active participant is enough; each is ~100 kB)
_cache: OrderedDict[tuple[str, str], tuple[tuple[tuple[str, int], ...], Belief]] = OrderedDict()
_cache_lock = threading.Lock()


@dataclass(frozen=True)
class Evidence:
    """One piece of the participant's evidence: a learned demonstration or an answer (row ``id``, ``at`` s)."""

    kind: str
    id: int
    at: float


def evidence_key(evidence: list[Evidence]) -> tuple[tuple[str, int], ...]:
    """What a cached belief was built from: (kind, row id) in order."""
    return tuple((e.kind, e.id) for e in evidence)


def insert_question(conn: sqlite3.Connection, p: ParticipantRecord, question: Question, now: float) -> int:
    """Store an asked question (not yet answered); its id."""
    row = {"participant": p.participant, "created_at": now, "step": p.step.id, "scenario": p.scenario}
    return insert(
        conn,
        "comparisons",
        {
            **row,
            "context_json": question.context.to_dict(),
            "part": question.part,
            "feature_set": question.feature_set,
            "information_gain": question.information_gain,
            "a_json": question.a.to_dict(),
            "b_json": question.b.to_dict(),
        },
    )


def record_answer(conn: sqlite3.Connection, question_id: int, answer: str, asked_at: float, now: float) -> None:
    """Complete a question's row with its answer and the time it took."""
    conn.execute(
        "UPDATE comparisons SET answer = ?, answered_at = ?, time_to_answer_s = ? WHERE id = ?",
        (answer, now, now - asked_at, question_id),
    )


def mark_undone(conn: sqlite3.Connection, question_id: int, now: float) -> None:
    """Mark an answer undone; the row and its answer stay for the record."""
    conn.execute("UPDATE comparisons SET undone = 1, undone_at = ? WHERE id = ?", (now, question_id))


def question_row(store: Store, participant: str, question_id: int) -> dict[str, Any] | None:
    """One of the participant's comparison rows, or None."""
    rows = store.rows("SELECT * FROM comparisons WHERE id = ? AND participant = ?", (question_id, participant))
    return rows[0] if rows else None


def pending_question(store: Store, participant: str) -> dict[str, Any] | None:
    """The participant's latest question if it is still unanswered (an older unanswered one was skipped)."""
    rows = store.rows("SELECT * FROM comparisons WHERE participant = ? ORDER BY id DESC LIMIT 1", (participant,))
    return rows[0] if rows and rows[0]["answer"] is None else None


def last_answer(store: Store, participant: str) -> dict[str, Any] | None:
    """The latest answer not undone, or None."""
    rows = store.rows(
        "SELECT * FROM comparisons WHERE participant = ? AND answer IS NOT NULL AND undone = 0 "
        "ORDER BY id DESC LIMIT 1",
        (participant,),
    )
    return rows[0] if rows else None


def answered_count(store: Store, participant: str) -> int:
    """How many answers count (not undone)."""
    rows = store.rows(
        "SELECT COUNT(*) AS n FROM comparisons WHERE participant = ? AND answer IS NOT NULL AND undone = 0",
        (participant,),
    )
    return int(rows[0]["n"])


def question_of(row: dict[str, Any]) -> Question:
    """The :class:`planner.Question` a stored row holds."""
    return Question(
        Context.from_dict(json.loads(str(row["context_json"]))),
        str(row["part"]),
        Trajectory.from_dict(json.loads(str(row["a_json"]))),
        Trajectory.from_dict(json.loads(str(row["b_json"]))),
        float(row["information_gain"]),
        str(row["feature_set"]),
    )


def participant_belief(store: Store, p: ParticipantRecord, without: int | None = None) -> Belief:
    """The participant's belief from their evidence (module doc), extending a cached one when it can;
    ``without``: a comparison id left out (the answer about to be undone)."""
    evidence = [e for e in _evidence(store, p.participant) if (e.kind, e.id) != ("comparison", without)]
    key, where = evidence_key(evidence), (store.path, p.participant)
    with _cache_lock:
        cached = _cache.get(where)
    done, belief = 0, Belief.prior(p.weights.feature_set, BELIEF_SEED)
    if cached is not None and cached[0] == key[: len(cached[0])] and cached[1].feature_set == p.weights.feature_set:
        done, belief = len(cached[0]), cached[1]
    for item in evidence[done:]:
        belief = _told(store, belief, item)
    with _cache_lock:
        _cache[where] = (key, belief)
        _cache.move_to_end(where)
        while len(_cache) > CACHED_BELIEFS:
            _cache.popitem(last=False)
    return belief


def confidences(store: Store) -> dict[str, dict[str, float]]:
    """What the robot is unsure of, for the experimenter: per participant who was asked a question (in
    the order they were first asked), :meth:`planner.Belief.uncertainty` of their belief now."""
    rows = store.rows("SELECT participant FROM comparisons GROUP BY participant ORDER BY MIN(id)")
    out = {}
    for row in rows:
        p = load_participant(store, str(row["participant"]))
        if p is not None:
            out[p.participant] = participant_belief(store, p).uncertainty()
    return out


def _evidence(store: Store, participant: str) -> list[Evidence]:
    demos = store.rows(
        "SELECT id, created_at FROM demonstrations WHERE participant = ? AND learned = 1", (participant,)
    )
    answers = store.rows(
        "SELECT id, answered_at FROM comparisons WHERE participant = ? AND answer IS NOT NULL AND undone = 0",
        (participant,),
    )
    items = [Evidence("demonstration", int(r["id"]), float(r["created_at"])) for r in demos]
    items += [Evidence("comparison", int(r["id"]), float(r["answered_at"])) for r in answers]
    return sorted(items, key=lambda e: (e.at, e.kind, e.id))


def _told(store: Store, belief: Belief, item: Evidence) -> Belief:
    if item.kind == "comparison":
        row = store.rows("SELECT * FROM comparisons WHERE id = ?", (item.id,))[0]
        return belief.tell(question_of(row), str(row["answer"]))
    row = store.rows("SELECT kind, context_json, trajectory_json FROM demonstrations WHERE id = ?", (item.id,))[0]
    context = Context.from_dict(json.loads(row["context_json"]))
    demo = Trajectory.from_dict(json.loads(row["trajectory_json"]))
    has_evidence = bool(belief.path.observations or belief.velocity.observations)
    if not has_evidence:
        return Belief.from_demonstration(context, demo, row["kind"], belief.feature_set, BELIEF_SEED)
    return belief.correct(context, demo, row["kind"])
