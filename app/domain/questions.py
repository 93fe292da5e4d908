"""Comparison questions in a teaching session: ask, answer, undo, and what the robot is unsure of.

In free play the robot may ask "which of these two motions do you prefer?" in the current scene.
The question comes from the participant's belief (:mod:`app.domain.comparisons`); an answer is
committed before the call returns, and then the session's weights are the belief's
(:meth:`planner.Belief.weights`: ``learner="belief"``) and a new plan is shown. "Undo last answer"
marks the answer undone and plans again from the belief rebuilt without it.

Example:
    >>> uncertainty_line({"height": 0.2, "side": 0.95, "clearance": 0.5, "speed_near": 0.9, "speed_far": 0.9})
    "I'm sure which side you like, how fast near it and how fast away from it; I have a rough idea how far \
from the obstacle; I'm unsure how high. Answer a question or show me again."
"""

from __future__ import annotations

import sqlite3
import time
from collections.abc import Callable
from typing import Any

from app.domain import comparisons, evaluation, next_scene, records
from app.domain.exceptions import InvalidSessionInputError, PlanningFailedError, ProtocolError
from app.domain.session_parts import SessionParts
from app.domain.snapshot import ParticipantRecord
from planner import Belief, PlannerError, Question, Weights

ANSWERS = ("a", "b", "same")
PARTS = ("path", "velocity")
# how sure the robot says it is, by the share of belief samples that agree: four in five is sure,
# two in five a rough idea (uniform samples agree on about one in five heights or speeds)
LEVELS = ((0.8, "I'm sure"), (0.4, "I have a rough idea"), (0.0, "I'm unsure"))
STEP_KINDS = ("free",)  # where questions may be asked
# the plain words of each preference, as the participant reads them
PREFERENCE_WORDS = {
    "side": "which side you like",
    "height": "how high",
    "clearance": "how far from the obstacle",
    "speed_near": "how fast near it",
    "speed_far": "how fast away from it",
}


def uncertainty_line(confidence: dict[str, float]) -> str:
    """What the robot is sure and unsure of, in plain words (``confidence`` as :meth:`planner.Belief.uncertainty`)."""
    said = []
    for i, (floor, words) in enumerate(LEVELS):
        ceiling = LEVELS[i - 1][0] if i else float("inf")
        these = [PREFERENCE_WORDS[k] for k in PREFERENCE_WORDS if floor <= confidence[k] < ceiling]
        if these:
            said.append(f"{words} {_listed(these)}")
    unsure = any(c < LEVELS[0][0] for c in confidence.values())
    ending = " Answer a question or show me again." if unsure else " Show me again if I get it wrong."
    return "; ".join(said) + "." + ending


def _listed(words: list[str]) -> str:
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " and " + words[-1]


def question_document(row: dict[str, Any]) -> dict[str, Any]:
    """A stored question as the page draws it: ``id``, ``part``, ``a``, ``b``, ``information_gain``, ``scenario``."""
    q = comparisons.question_of(row)
    return {
        "id": int(row["id"]),
        "scenario": row["scenario"],
        "part": q.part,
        "a": q.a.to_dict(),
        "b": q.b.to_dict(),
        "information_gain": q.information_gain,
    }


class QuestionsMixin(SessionParts):
    """The comparison-question calls of :class:`app.domain.session.TeachingSession` (module doc).

    Each raises :class:`ProtocolError` outside free play and :class:`InvalidSessionInputError` for a
    bad answer or question id; nothing is stored then.
    """

    def belief(self) -> Belief:
        """The participant's belief now (their learned demonstrations and answers not undone)."""
        with self._lock:
            return comparisons.participant_belief(self._store, self._participant())

    def questions_state(self) -> dict[str, Any]:
        """``pending`` (the question waiting for an answer, or None), ``answered`` (answers that count),
        ``can_undo``, ``uncertainty`` (confidence per preference), ``uncertainty_line`` (plain words),
        ``next_scene`` (where the robot is least sure, :func:`app.domain.next_scene.next_scene`, once
        ranked) and ``next_scene_due`` (the ranking for this evidence is still to make: :meth:`rank_next_scene`)."""
        with self._lock:
            p = self._participant()
            confidence = comparisons.participant_belief(self._store, p).uncertainty()
            pending = comparisons.pending_question(self._store, self.participant)
            return {
                "pending": question_document(pending) if pending else None,
                "answered": comparisons.answered_count(self._store, self.participant),
                "can_undo": comparisons.last_answer(self._store, self.participant) is not None,
                "uncertainty": confidence,
                "uncertainty_line": uncertainty_line(confidence),
                "next_scene": next_scene.next_scene(self._store, p, rank=False),
                "next_scene_due": next_scene.is_due(self._store, p),
            }

    def rank_next_scene(self) -> dict[str, Any] | None:
        """Rank the candidate scenes for the participant's evidence now; ``questions_state()["next_scene"]``."""
        with self._lock:
            p = self._free_play()
        return next_scene.next_scene(self._store, p)  # outside the lock: the session's other calls go on

    def open_next_scene(self) -> dict[str, Any]:
        """Switch free play to the scene the robot is least sure of (``questions_state()["next_scene"]``);
        the new state. :class:`InvalidSessionInputError` while nothing has been taught yet."""
        with self._lock:
            p = self._free_play()
            suggestion = next_scene.next_scene(self._store, p)
            if suggestion is None:
                raise InvalidSessionInputError("scene", "teach me first: show me a motion, then I can say where")
            scene = next_scene.scene_named(suggestion["scenario"])
            return self.set_scenario(scene.name if scene.name in next_scene.STUDY_SCENES else scene)

    def ask_question(self, part: str | None = None) -> dict[str, Any] | None:
        """Store and return a question in the current scene about ``part`` (None: the path, else the
        speeds), or None when the robot has nothing more to ask in this scene."""
        if part is not None and part not in PARTS:
            raise InvalidSessionInputError("part", f"must be one of {', '.join(PARTS)} or None, got {part!r}")
        with self._lock:
            p = self._free_play()
            belief = comparisons.participant_belief(self._store, p)
            question: Question | None = None
            for name in [part] if part else PARTS:
                question = belief.ask(p.context, name)
                if question is not None:
                    break
            if question is None:
                return None
            now, asked = time.time(), question

            def work(conn: sqlite3.Connection) -> tuple[int, dict[str, Any]]:
                return comparisons.insert_question(conn, p, asked, now), {}

            qid = self._commit(p, work, ("ask", {"part": asked.part, "information_gain": asked.information_gain}))
            row = comparisons.question_row(self._store, self.participant, qid)
            assert row is not None  # just committed
            return question_document(row)

    def answer_question(self, question_id: int, answer: str) -> dict[str, Any] | None:
        """Store ``answer`` (a, b or same) to the pending question ``question_id``, then plan with the
        updated belief; the new plan document (None if no plan was found: the answer is kept)."""
        if answer not in ANSWERS:
            raise InvalidSessionInputError("answer", f"must be one of {', '.join(ANSWERS)}, got {answer!r}")
        with self._lock:
            p = self._free_play()
            row = comparisons.pending_question(self._store, self.participant)
            if row is None or isinstance(question_id, bool) or row["id"] != question_id:
                raise InvalidSessionInputError(
                    "question_id", f"{question_id!r} is not the question waiting for an answer"
                )
            belief = comparisons.participant_belief(self._store, p).tell(comparisons.question_of(row), answer)
            now = time.time()

            def record(conn: sqlite3.Connection) -> None:
                comparisons.record_answer(conn, int(row["id"]), answer, float(row["created_at"]), now)

            detail = {"question_id": question_id, "answer": answer, "part": row["part"]}
            return self._replan(p, belief, record, ("answer", detail), now)

    def undo_answer(self) -> dict[str, Any] | None:
        """Mark the last answer undone and plan from the belief rebuilt without it; the new plan document."""
        with self._lock:
            p = self._free_play()
            row = comparisons.last_answer(self._store, self.participant)
            if row is None:
                raise InvalidSessionInputError("answer", "there is no answer to undo")
            now, qid = time.time(), int(row["id"])
            belief = comparisons.participant_belief(self._store, p, without=qid)

            def record(conn: sqlite3.Connection) -> None:
                comparisons.mark_undone(conn, qid, now)

            return self._replan(p, belief, record, ("undo_answer", {"question_id": qid}), now)

    def _replan(
        self,
        p: ParticipantRecord,
        belief: Belief,
        record: Callable[[sqlite3.Connection], None],
        event: tuple[str, dict[str, Any]],
        now: float,
    ) -> Any:
        """Commit ``record`` with the belief's weights and their plan, in one transaction."""
        weights: Weights = belief.weights()
        composed: evaluation.Composed | None = None
        failure: PlannerError | None = None
        try:
            composed = evaluation.compose_plan(p.context, weights, "Plan after your answer")
        except PlannerError as exc:
            failure = exc

        def work(conn: sqlite3.Connection) -> tuple[dict[str, Any] | None, dict[str, Any]]:
            record(conn)
            records.insert_weights(conn, p, weights, "comparison", None, None, now)
            full = records.insert_plan(conn, p, composed, now) if composed is not None else None
            return full, {"weights_json": weights.to_dict(), "plan_id": full["id"] if full else None}

        full = self._commit(p, work, event)
        if failure is not None:
            raise PlanningFailedError(f"your answer was stored, but no plan was found in this scene: {failure}")
        return full

    def _free_play(self) -> ParticipantRecord:
        p = self._participant()
        if p.step.kind not in STEP_KINDS:
            raise ProtocolError(p.step.id, "questions are asked in free play only")
        return p
