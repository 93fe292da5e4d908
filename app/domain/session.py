"""The teaching session: one participant's way through the study, persisted in SQLite.

The browser app, the questionnaire pages and the headless client all drive this one object; it
has no UI import and calls :mod:`planner` (learn, plan) and :mod:`robot` (execute).
"""

from __future__ import annotations

import os
import sqlite3
import threading
import time
from collections.abc import Mapping
from typing import Any

import planner
from app.domain import evaluation, records
from app.domain.conditions import learner_for
from app.domain.exceptions import (
    DemonstrationRejectedError,
    ExecutionFailedError,
    InvalidSessionInputError,
    LearningFailedError,
    PlanningFailedError,
    ProtocolError,
)
from app.domain.execution import Executor, simulated_executor
from app.domain.participant_steps import step_after
from app.domain.protocol import (
    GROUND_TRUTH_PER_SCENARIO,
    PRESENTED,
    SCENARIOS,
    Progress,
    allowed_actions,
    demo_purpose,
)
from app.domain.pushes import PushesMixin
from app.domain.questions import QuestionsMixin
from app.domain.recording_limits import check_recording_size
from app.domain.snapshot import (
    ParticipantRecord,
    demonstration_document,
    load_participant,
    plan_document,
    progress,
    state_dict,
)
from app.domain.store import Store
from app.domain.stored_study import stored_study
from app.domain.validation import (
    as_context,
    check_demonstration_kind,
    check_open_arguments,
    check_participant_id,
    check_rating_target,
    check_ratings,
    check_scene,
    check_tlx,
    check_trajectory_id,
)
from planner import Context, PlannerError, Trajectory, Weights
from robot.exceptions import RobotError


class TeachingSession(QuestionsMixin, PushesMixin):
    """One participant's teaching session: protocol step, demonstrations, weights, plans, ratings.

    Every accepted demonstration, weight update, plan, execution, rating and TLX answer is
    committed to the study database before the call returns, so ``open`` after a crash resumes at
    the same step with the same weights. A call that raises an :class:`app.exceptions.AppError`
    has written nothing the participant would have to redo, and the session stays usable. Safe to
    call from several threads (calls are serialised); two objects on one participant detect each
    other's changes (:class:`app.exceptions.ConcurrentUpdateError`). In free play it also asks
    comparison questions (:mod:`app.domain.questions`) and learns from pushes (:mod:`app.domain.pushes`).

    Example:
        >>> s = TeachingSession.open(":memory:", "P01", mode="free")
        >>> s.state()["step"], s.state()["scenario"]
        ('free-play', 'scenario-1')
    """

    def __init__(self, store: Store, participant: str, executor: Executor | None = None) -> None:
        self._store = store
        self.participant = participant
        self._executor = executor
        self._lock = threading.RLock()  # serialises reads and writes of this session object
        self._arm_lock = threading.Lock()  # one arm run at a time, without blocking state()
        self._revision_after_push: int | None = None  # the revision this session's last push committed

    # ----------------------------------------------------------------- opening
    @classmethod
    def open(
        cls,
        db_path: str,
        participant: str,
        *,
        mode: str | None = None,
        executor: Executor | None = None,
        feature_set: str | None = None,
        create: bool = True,
    ) -> TeachingSession:
        """Create the participant's session or resume it; ``mode`` is ``"study"`` (default) or ``"free"``.

        ``executor(context, trajectory)`` runs plans (default: :func:`robot.execute_plan`, headless,
        faster than real time); the browser app passes one that animates its scene. ``create=False``
        (a server's sign-in) refuses a database file that is missing instead of starting a new one.
        """
        participant = check_participant_id(participant)
        check_open_arguments(db_path, mode, executor, feature_set)
        store = Store.open(os.fspath(db_path), create=create)
        session = cls(store, participant, executor)
        existing = load_participant(store, participant)
        if existing is None:
            weights = Weights.default(feature_set) if feature_set else Weights.default()
            with store.transaction() as conn:
                records.create_participant(conn, participant, mode or "study", weights, time.time())
        elif mode is not None and existing.mode != mode:
            store.close()
            raise InvalidSessionInputError(
                "mode", f"participant {participant!r} already runs the {existing.mode} protocol"
            )
        return session

    def close(self) -> None:
        """Close the database connection."""
        with self._lock:
            self._store.close()

    # ----------------------------------------------------------------- reading
    def state(self) -> dict[str, Any]:
        """What a UI draws: ``participant``, ``step``, ``scenario``, ``plan``, ``weights``, ``history``,
        ``instructions``, ``allowed`` (actions now), ``statements`` (to rate now), ``demonstrations``,
        ``revision`` (increases with every change), and more; JSON-able."""
        with self._lock, self._store.snapshot():  # one consistent read while other windows write
            p = self._participant()
            return state_dict(self._store, p, progress(self._store, p))

    def demonstration(self, demonstration_id: int) -> dict[str, Any]:
        """One of this participant's demonstrations, with its trajectory and context."""
        with self._lock:
            doc = demonstration_document(self._store, self.participant, demonstration_id)
            if doc is None:
                raise InvalidSessionInputError(
                    "demonstration_id", f"no demonstration {demonstration_id!r} of this participant"
                )
            return doc

    # ----------------------------------------------------------------- actions
    def set_scenario(self, name_or_context: str | Context | Mapping[str, Any]) -> dict[str, Any]:
        """Switch the scene (a scenario name, a :class:`Context` or its JSON); allowed in free play
        and familiarisation, elsewhere only to the step's own scenario. Returns the new state."""
        with self._lock:
            p = self._participant()
            context = check_scene(as_context(name_or_context))  # a far or buried scene is never stored
            if p.step.scenario is not None and context.to_dict() == planner.load_scenario(p.step.scenario).to_dict():
                return self.state()  # already there: nothing to do
            self._require(p, "set_scenario")
            self._commit(
                p,
                {"scenario": context.name, "context_json": context.to_dict(), "plan_id": None},
                ("set_scenario", {"scenario": context.name, "context": context.to_dict()}),
            )
            return self.state()

    def add_demonstration(self, trajectory: Mapping[str, Any] | Trajectory, kind: str = "path") -> int:
        """Validate, store and learn from one demonstration (``kind``: path, velocity or both); its id.

        Raises :class:`DemonstrationRejectedError` (nothing stored) if it fails validation and
        :class:`LearningFailedError` (stored, weights unchanged) if learning from it fails.
        """
        check_recording_size(trajectory)  # before the lock: an oversized one must not hold up this session
        with self._lock:
            p = self._participant()
            prog = self._require(p, "demonstrate")
            check_demonstration_kind(kind, p.step, prog)
            traj = self._validated(p, trajectory, kind)
            purpose = demo_purpose(p.step)
            learned: Weights | None = None
            failure: PlannerError | None = None
            if purpose not in ("practice", "ground_truth"):
                try:
                    learner = learner_for(stored_study(self._store), p.step.condition)  # the condition's learner
                    learned = planner.learn(p.context, traj, p.weights, part=kind, learner=learner)
                except PlannerError as exc:
                    failure = exc
            gt_done = purpose == "ground_truth" and prog.ground_truth + 1 >= GROUND_TRUTH_PER_SCENARIO
            training = self._experiment2_training(p, traj) if gt_done and p.step.id == _LAST_GT else None
            now = time.time()

            def work(conn: sqlite3.Connection) -> tuple[int, dict[str, Any]]:
                return records.store_demonstration(conn, p, traj, kind, purpose, learned, training, gt_done, now)

            demo_id = self._commit(
                p, work, ("demonstration", {"kind": kind, "purpose": purpose, "learned": learned is not None})
            )
            if failure is not None:
                raise LearningFailedError(f"demonstration {demo_id} was stored but learning from it failed: {failure}")
            return demo_id

    def plan(self) -> dict[str, Any]:
        """Plan with the current weights (experiment 2: the next of its three trajectories) and
        show it; the JSON-able plan document with an ``id`` for :meth:`rate` and :meth:`execute`."""
        with self._lock:
            p = self._participant()
            prog = self._require(p, "plan")
            try:
                if p.step.kind == "rate":
                    scenario = p.step.fixed_scenario
                    gt = records.ground_truth_mean(self._store, self.participant, scenario)
                    c = evaluation.compose_shown(p.study_index, scenario, prog.shown, p.context, p.weights, gt)
                else:
                    c = evaluation.compose_plan(p.context, p.weights, f"Plan {prog.shown + 1}")
            except PlannerError as exc:
                self._log(p, "plan_failed", {"error": str(exc)})
                raise PlanningFailedError(f"no plan in this scene: {exc}") from exc
            now = time.time()

            def work(conn: sqlite3.Connection) -> tuple[dict[str, Any], dict[str, Any]]:
                full = records.insert_plan(conn, p, c, now)
                return full, {"plan_id": full["id"]}

            return self._commit(p, work, ("plan", {"source": c.source, "position": c.position}))

    def execute(self) -> dict[str, Any]:
        """Run the current plan on the simulated arm; its metrics (as ``robot`` reports them).

        The arm runs outside the session lock (a real-time run takes seconds): ``state()`` stays
        answerable meanwhile, and one run at a time per session is enforced by its own lock.
        """
        with self._arm_lock:
            with self._lock:
                p = self._participant()
                self._require(p, "execute")
                plan_id, traj = self._current_plan(p)
                self._revision_after_push = None
            try:
                result = self._run(p.context, traj)
            except Exception as exc:  # robot errors are expected; name them for the participant
                if not isinstance(exc, (RobotError, PlannerError)):
                    raise
                with self._lock:
                    self._log(p, "execution_failed", {"plan_id": plan_id, "error": str(exc)})
                raise ExecutionFailedError(f"the arm could not execute plan {plan_id}: {exc}") from exc
            metrics = result.to_dict() if hasattr(result, "to_dict") else dict(result)
            now = time.time()

            def work(conn: sqlite3.Connection) -> tuple[dict[str, Any], dict[str, Any]]:
                eid = records.insert_execution(conn, p, plan_id, metrics, now)
                return {"id": eid, "plan_id": plan_id, **metrics}, {}

            summary = {k: v for k, v in metrics.items() if isinstance(v, (int, float, str, bool))}
            with self._lock:
                # a push during the run stored its lesson, a revision each: go on from the last one; any
                # other change meanwhile is another window's, and the commit refuses it
                fresh = self._participant()
                if self._revision_after_push is not None and fresh.revision == self._revision_after_push:
                    p = fresh
                return self._commit(p, work, ("execute", {"plan_id": plan_id, **summary}))

    def rate(self, trajectory_id: int, statement: str, value: int) -> None:
        """Store a 7-point Likert answer (1 = strongly disagree … 7 = strongly agree) about a plan."""
        self.rate_all(trajectory_id, {statement: value})

    def rate_all(self, trajectory_id: int, answers: Mapping[str, Any]) -> None:
        """Store a page of Likert answers ``{statement: 1–7}`` about one plan in one commit: every
        answer is checked first, so one bad answer stores none of them (the page can be sent again)."""
        with self._lock:
            p = self._participant()
            prog = self._require(p, "rate")
            plan_id = check_trajectory_id(
                trajectory_id, lambda i: plan_document(self._store, self.participant, i) is not None
            )
            values = check_ratings(answers)
            for statement in values:
                check_rating_target(p, prog, plan_id, statement)
            now = time.time()
            last = (
                p.step.kind == "rate"
                and prog.shown == len(PRESENTED)
                and len(prog.rated | set(values)) == len(prog.statements)
            )

            def work(conn: sqlite3.Connection) -> tuple[None, dict[str, Any]]:
                for statement, value in values.items():
                    records.insert_likert(conn, p, plan_id, statement, value, now)
                return None, records.enter_step(conn, p, step_after(p.steps, p.step.id), now) if last else {}

            detail: dict[str, Any] = {"plan_id": plan_id, "ratings": values}
            if len(values) == 1:  # one answer keeps the event's single-answer keys (statement, value)
                statement, value = next(iter(values.items()))
                detail |= {"statement": statement, "value": value}
            self._commit(p, work, ("rate", detail))

    def submit_tlx(self, answers: Mapping[str, Any]) -> None:
        """Store a NASA-TLX questionnaire: mental, physical, temporal, performance, effort, frustration (0–100)."""
        with self._lock:
            p = self._participant()
            self._require(p, "submit_tlx")
            scales = check_tlx(answers)
            now = time.time()

            def work(conn: sqlite3.Connection) -> tuple[None, dict[str, Any]]:
                records.insert_tlx(conn, p, scales, now)
                return None, records.enter_step(
                    conn, p, step_after(p.steps, p.step.id), now
                ) if p.mode == "study" else {}

            self._commit(p, work, ("submit_tlx", scales))

    def advance(self, force: bool = False) -> dict[str, Any]:
        """The participant's "Continue": end a step that ends by their choice; the new state.

        ``force=True`` is the experimenter's skip of an unfinished familiarisation, review, rating or
        TLX step (the paper capped corrections at 10 minutes per scenario); it is logged as such.
        """
        with self._lock:
            p = self._participant()
            if not force or p.step.kind not in ("familiarisation", "review", "rate", "tlx"):
                self._require(p, "advance")
            now = time.time()

            def work(conn: sqlite3.Connection) -> tuple[None, dict[str, Any]]:
                if p.step.kind == "review":
                    records.record_feedback(conn, p, now)
                return None, records.enter_step(conn, p, step_after(p.steps, p.step.id), now)

            self._commit(p, work, ("advance", {"from": p.step.id, "forced": bool(force)}))
            return self.state()

    # ----------------------------------------------------------------- internals
    def _participant(self) -> ParticipantRecord:
        p = load_participant(self._store, self.participant)
        if p is None:
            raise InvalidSessionInputError(
                "participant", f"{self.participant!r} has no session in {self._store.path!r}"
            )
        return p

    def _current_plan(self, p: ParticipantRecord) -> tuple[int, Trajectory]:
        """The plan shown now and its trajectory (the caller has checked that the step allows it)."""
        doc = plan_document(self._store, self.participant, p.plan_id) if p.plan_id is not None else None
        if p.plan_id is None or doc is None:
            raise ProtocolError(p.step.id, "there is no plan to execute: plan first", ["plan"])
        return p.plan_id, Trajectory.from_dict(doc["trajectory"])

    def _require(self, p: ParticipantRecord, action: str) -> Progress:
        prog = progress(self._store, p)
        allowed = allowed_actions(p.step, prog)
        if action not in allowed:
            raise ProtocolError(p.step.id, f"cannot {action.replace('_', ' ')} now", allowed)
        return prog

    def _validated(self, p: ParticipantRecord, trajectory: Mapping[str, Any] | Trajectory, kind: str) -> Trajectory:
        """The demonstration as given (raw samples are what we store), once the planner accepts it."""
        try:
            planner.validate_demonstration(p.context, trajectory)
            return trajectory if isinstance(trajectory, Trajectory) else Trajectory.from_dict(trajectory)
        except planner.InvalidInputError as exc:
            self._log(p, "demonstration_rejected", {"kind": kind, "field": exc.field, "problem": exc.problem})
            raise DemonstrationRejectedError(exc.field, exc.problem) from None

    def _commit(
        self, p: ParticipantRecord, work: records.Work | dict[str, Any], event: tuple[str, dict[str, Any]]
    ) -> Any:
        return records.commit_changes(self._store, p, work, event)

    def _log(self, p: ParticipantRecord, kind: str, detail: dict[str, Any]) -> None:
        """An event that changes no state (rejections, failures): no revision bump."""
        with self._store.transaction() as conn:
            records.log_event(conn, self.participant, p.step, p.scenario, kind, detail, time.time())

    def _experiment2_training(self, p: ParticipantRecord, last: Trajectory) -> dict[str, Any]:
        """Experiment 2's ground-truth means and trained model (computed here, stored by the caller)."""
        demos = {name: records.ground_truth(self._store, self.participant, name) for name in SCENARIOS}
        demos[p.step.fixed_scenario].append(last)
        return evaluation.experiment2_training(demos, p.training_scenario or SCENARIOS[0], p.weights.feature_set)

    def _run(self, context: Context, trajectory: Trajectory) -> Any:
        if self._executor is None:
            self._executor = simulated_executor(context)
        return self._executor(context, trajectory)


_LAST_GT = f"e2-{SCENARIOS[-1]}-ground-truth"
