"""Pushes in a teaching session: a push during Execute is learned from, re-planned and stored.

In free play the participant may push the arm while it executes (a drag of the arrows). When a push
ends the arm waits; :meth:`PushesMixin.add_push` reads it on the executing plan
(:func:`planner.learn_from_push`, the paper's rule: see its module for why not the projected
learner), plans from the arm's position and velocity (:func:`planner.replan`) and commits, in one
transaction, a row of ``pushes`` (force trace, deformed segment, time in the motion, weights and
plans before and after), the new weights and the new plan, before it returns what was understood.
"Undo last push" keeps the row, marks it undone and brings the weights before it back.

Example:
    >>> noted({"path": "higher", "speed_near": "slower"})
    'Noted: higher, and slower near the bag.'
    >>> noted({})
    'Noted nothing: the push was too light to read. Push a little harder or longer.'
"""

from __future__ import annotations

import json
import sqlite3
import time
from collections.abc import Mapping
from typing import Any

import numpy as np

import planner
from app.domain import evaluation, records
from app.domain.exceptions import InvalidSessionInputError, PlanningFailedError, ProtocolError
from app.domain.questions import STEP_KINDS  # pushes teach where questions are asked: free play
from app.domain.session_parts import SessionParts
from app.domain.snapshot import ParticipantRecord
from app.domain.store import Store, insert
from planner import Plan, PlannerError, Trajectory, Weights
from planner.learning import PushLesson

PUSH_LEARNER = "paper"  # the rule that reads a push's local bump (planner.learning.pushes says why)
# the plain words of what a push taught, in the order the page says them
WORDS = {"path": "{}", "speed_near": "{} near the bag", "speed_far": "{} away from the bag"}


def noted(understood: Mapping[str, str]) -> str:
    """What the page says a push taught, e.g. ``Noted: higher, and slower near the bag.``"""
    said = [WORDS[k].format(understood[k]) for k in WORDS if k in understood]
    if not said:
        return "Noted nothing: the push was too light to read. Push a little harder or longer."
    return "Noted: " + (said[0] if len(said) == 1 else ", ".join(said[:-1]) + ", and " + said[-1]) + "."


def executed_plan(trajectory: Trajectory, feature_set: str) -> Plan:
    """The executing trajectory as the :class:`planner.Plan` a push is read on (only its trajectory counts)."""
    ends = np.stack([trajectory.x[0], trajectory.x[-1]])
    return Plan(trajectory, ends, np.array([0.0, trajectory.duration]), np.zeros(1), 0.0, feature_set, {})


def as_push(push: Mapping[str, Any]) -> tuple[planner.Push, float, np.ndarray, np.ndarray]:
    """The push, its time in the whole motion (s) and the arm's position (m) and velocity (m/s) at its end."""
    try:
        read = planner.Push(push["time_s"], push["force_n"], push.get("dt_s", 0.01))
        motion_s = float(push.get("motion_s", read.time_s))
        position = np.asarray(push["position"], dtype=float).reshape(3)
        velocity = np.asarray(push["velocity"], dtype=float).reshape(3)
    except planner.InvalidInputError as exc:
        raise InvalidSessionInputError(exc.field, exc.problem) from None
    except (KeyError, TypeError, ValueError) as exc:
        raise InvalidSessionInputError(
            "push", f"needs time_s, force_n (K×3 N), dt_s, position and velocity: {exc}"
        ) from None
    if not (np.all(np.isfinite(position)) and np.all(np.isfinite(velocity)) and np.isfinite(motion_s)):
        raise InvalidSessionInputError("push", "position, velocity and motion_s must be finite numbers")
    return read, motion_s, position, velocity


class PushesMixin(SessionParts):
    """The push calls of :class:`app.domain.session.TeachingSession` (module doc).

    Each raises :class:`ProtocolError` outside free play and :class:`InvalidSessionInputError` for a
    malformed push; nothing is stored then.
    """

    def add_push(self, push: Mapping[str, Any], executing: Trajectory) -> dict[str, Any]:
        """Learn from ``push`` (``time_s`` into the ``executing`` trajectory, ``force_n``, ``dt_s``,
        ``motion_s``, the arm's ``position`` and ``velocity`` when it ended), re-plan from there and
        store it; ``{"id", "understood", "noted", "plan"}`` (``plan``: the new plan document, None
        when nothing was learned). Raises :class:`PlanningFailedError` after storing the push and
        its weights when no plan leaves the arm's state."""
        read, motion_s, position, velocity = as_push(push)
        with self._lock:
            p = self._free_play()
            try:
                lesson = planner.learn_from_push(
                    p.context, p.weights, executed_plan(executing, p.weights.feature_set), read, PUSH_LEARNER
                )
            except planner.InvalidInputError as exc:
                raise InvalidSessionInputError(exc.field, exc.problem) from None
            composed: evaluation.Composed | None = None
            failure: PlannerError | None = None
            if lesson.understood:
                try:
                    new = planner.replan(p.context, lesson.weights, position, velocity)
                    composed = evaluation.Composed("replanned", {"label": "Plan after your push", **new.to_dict()})
                except PlannerError as exc:
                    failure = exc
            now = time.time()
            row = _push_row(p, read, motion_s, lesson, executing, composed, now)

            def work(conn: sqlite3.Connection) -> tuple[tuple[int, Any], dict[str, Any]]:
                full = records.insert_plan(conn, p, composed, now) if composed is not None else None
                pid = insert(conn, "pushes", {**row, "plan_after_id": full["id"] if full else None})
                if not lesson.understood:
                    return (pid, None), {}
                records.insert_weights(conn, p, lesson.weights, "push", None, None, now)
                changes: dict[str, Any] = {"weights_json": lesson.weights.to_dict()}
                return (pid, full), {**changes, "plan_id": full["id"]} if full else changes

            detail = {"time_s": read.time_s, "duration_s": read.duration_s, "understood": lesson.understood}
            pid, full = self._commit(p, work, ("push", detail))
            self._revision_after_push = p.revision + 1  # the run that carries on commits after it
        if failure is not None:
            raise PlanningFailedError(f"your push was stored, but no plan leaves the arm's state: {failure}")
        return {"id": pid, "understood": dict(lesson.understood), "noted": noted(lesson.understood), "plan": full}

    def undo_push(self) -> dict[str, Any] | None:
        """Mark the last push undone, bring back the weights before it and plan with them; the plan
        document. Refused when the weights changed after that push (a demonstration or an answer)."""
        with self._lock:
            p = self._free_play()
            last = last_push(self._store, self.participant)
            if last is None:
                raise InvalidSessionInputError("push", "there is no push to undo")
            after = Weights.from_dict(json.loads(last["weights_after_json"]))
            if after.to_dict() != p.weights.to_dict():
                raise InvalidSessionInputError(
                    "push", "the weights changed after the last push; it can no longer be undone"
                )
            before = Weights.from_dict(json.loads(last["weights_before_json"]))
            try:
                composed = evaluation.compose_plan(p.context, before, "Plan before your push")
            except PlannerError as exc:
                raise PlanningFailedError(f"no plan in this scene without the push: {exc}") from exc
            now, push_id = time.time(), int(last["id"])

            def work(conn: sqlite3.Connection) -> tuple[dict[str, Any], dict[str, Any]]:
                conn.execute("UPDATE pushes SET undone = 1, undone_at = ? WHERE id = ?", (now, push_id))
                records.insert_weights(conn, p, before, "undo_push", None, None, now)
                full = records.insert_plan(conn, p, composed, now)
                return full, {"weights_json": before.to_dict(), "plan_id": full["id"]}

            return self._commit(p, work, ("undo_push", {"push_id": push_id}))

    def pushes_state(self) -> dict[str, Any]:
        """``count`` (pushes that count), ``can_undo`` and ``last`` (the last one's words, or None)."""
        with self._lock:
            last = last_push(self._store, self.participant)
            rows = self._store.rows(
                "SELECT COUNT(*) AS n FROM pushes WHERE participant = ? AND undone = 0", (self.participant,)
            )
            said = noted(json.loads(last["understood_json"])) if last else None
            return {"count": int(rows[0]["n"]), "can_undo": last is not None, "last": said}

    def _free_play(self) -> ParticipantRecord:
        p = self._participant()
        if p.step.kind not in STEP_KINDS:
            raise ProtocolError(p.step.id, "pushes teach in free play only")
        return p


def last_push(store: Store, participant: str) -> dict[str, Any] | None:
    """The participant's last push not undone, or None."""
    rows = store.rows(
        "SELECT * FROM pushes WHERE participant = ? AND undone = 0 ORDER BY id DESC LIMIT 1", (participant,)
    )
    return rows[0] if rows else None


def _push_row(
    p: ParticipantRecord,
    push: planner.Push,
    motion_s: float,
    lesson: PushLesson,
    executing: Trajectory,
    composed: evaluation.Composed | None,
    now: float,
) -> dict[str, Any]:
    k, end = lesson.segment
    deformed = lesson.deformed
    return {
        "participant": p.participant,
        "created_at": now,
        "step": p.step.id,
        "scenario": p.scenario,
        "plan_id": p.plan_id,
        "time_in_motion_s": motion_s,
        "time_in_plan_s": push.time_s,
        "duration_s": push.duration_s,
        "dt_s": push.dt_s,
        "force_json": json.dumps(push.force_n.tolist()),
        "force_across_n": lesson.force_across_n,
        "force_along_n": lesson.force_along_n,
        "understood_json": json.dumps(dict(lesson.understood)),
        "segment_json": json.dumps(
            None
            if deformed is None
            else {"first": k, "last": end, "t": deformed.t[k:end].tolist(), "x": deformed.x[k:end].tolist()}
        ),
        "weights_before_json": json.dumps(p.weights.to_dict()),
        "weights_after_json": json.dumps(lesson.weights.to_dict()),
        "plan_before_json": json.dumps(executing.to_dict()),
        "plan_after_json": json.dumps(composed.document["trajectory"] if composed is not None else None),
    }
