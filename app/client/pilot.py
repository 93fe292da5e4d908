"""Simulated participants taking the whole study through the browser protocol, concurrently.

Each participant is a :class:`HeadlessClient` plus a synthetic demonstrator from
``planner.synthetic.demonstrators`` (a different preset each, so the server sees different preferences).
The driver reads the published session state and does what the step asks: familiarisation →
Continue; path and velocity demonstrations; plan → execute → Likert ratings, corrections until
satisfied; NASA-TLX; experiment 2's ground-truth demonstrations (the predefined preferences:
close side, far from the obstacle, high above the table) and ratings of the three trajectories.

A simulated rating is ``7 − 20·e`` rounded into 1..7, with ``e`` the paper's normalised distance
error of the shown trajectory against the person's own ground-truth mean: 0.12 (the largest
error the study accepts for the optimised plan) maps to a middling 5, a perfect match to 7.

Example (``server_url``: a running ``prefteach serve``; two participants through familiarisation):
    >>> report = run_pilot(server_url, 2, seed=1, last_step="e1-scenario-1-path")
    >>> report["errors"]
    []
"""

from __future__ import annotations

import time
from collections import defaultdict
from collections.abc import Callable
from typing import Any

import numpy as np

from app import ui_labels
from app.client.exceptions import ActionRefusedError, ClientError, ConnectionLostError
from app.client.headless import HeadlessClient
from app.client.pilot_questions import FreePlayAnswers
from app.client.pilot_run import ParticipantRun, position, stats, stored, timed
from app.client.side_by_side import side_by_side
from app.domain.snapshot import trajectory_of
from app.domain.speed_sliders import SPEED_RANGE, slider_demonstration
from app.exceptions import AppError
from app.progress import move, progress_bar
from planner import Context, metrics
from planner.synthetic import PRESETS, Demonstrator, mean_demonstration

# experiment 2's predefined preferences: close side, far from the obstacle, high above the table
E2_PERSON = Demonstrator(side="close", height_m=0.30, clearance_m=0.15, speed_near=0.15, speed_far=0.2)
SATISFIED_ERROR = 0.12  # a person is satisfied once the plan is this close to what they showed
MAX_CORRECTIONS = 2  # ... or after this many corrections in one scenario (people give up)
MAX_ACTIONS = 200  # a full study takes ~60 actions; more means the protocol is stuck
MAX_REDOS = 2  # a rejected demonstration is redone at half, then a quarter of the speed
MAX_RECONNECTS = 3  # a server that keeps dying fails the participant instead of looping


class StudyDriver:
    """Drives one signed-in client through the protocol, one action per :meth:`step`.

    Example:
        >>> with HeadlessClient(server_url, "S01") as client:
        ...     run = ParticipantRun("S01", "slow-near")
        ...     StudyDriver(client, PRESETS["slow-near"], np.random.default_rng(0), run).run_to("e1-scenario-1-path")
        ...     client.state()["step"]
        'e1-scenario-1-path'
    """

    def __init__(
        self,
        client: HeadlessClient,
        person: Demonstrator,
        rng: np.random.Generator,
        run: ParticipantRun,
        slider_velocity: bool = False,
        max_corrections: int = MAX_CORRECTIONS,
        execution_speed: float | None = None,
        on_state: Callable[[dict[str, Any]], None] | None = None,
    ) -> None:
        self.client, self.person, self.rng, self.run = client, person, rng, run
        self.on_state = on_state  # hears every state the driver acts on (pilot's progress)
        self.slider_velocity = slider_velocity
        self.max_corrections = max_corrections
        self.execution_speed = execution_speed  # None: the app's default (real time)
        self._truth: dict[str, Any] = {}

    def run_to(self, last_step: str = "done", reconnect_within: float = 60.0) -> None:
        """Act until the protocol reaches ``last_step`` (raises if it gets stuck).

        A lost connection (server restarted, network drop) is a reload: the driver reconnects
        within ``reconnect_within`` s, checks it resumed where the server had confirmed, and
        goes on; an unconfirmed action (a demonstration in progress) is simply done again.
        """
        for _ in range(MAX_ACTIONS):
            state = self.client.state()
            if self.on_state is not None:
                self.on_state(state)
            if state.get("step") == last_step or state.get("step_kind") == "done":
                return
            try:
                self.step(state)
            except ConnectionLostError:
                if len(self.run.resumes) >= MAX_RECONNECTS:
                    raise
                after = self.client.reconnect(within=reconnect_within)
                self.run.resumes.append({"before": position(state), "after": position(after)})
        raise ClientError(
            f"the protocol did not reach {last_step!r} after {MAX_ACTIONS} actions "
            f"(stuck at {self.client.state().get('step')!r})"
        )

    def step(self, state: dict[str, Any]) -> None:
        """Do the one action the step asks for now."""
        kind, allowed = state.get("step_kind"), set(state.get("allowed", ()))
        context = Context.from_dict(state["context"])
        if kind == "familiarisation":
            self._timed("continue", self.client.continue_)
        elif kind == "path":
            self._demonstrate(self.person, context, "path")
        elif kind == "velocity":
            self._velocity(context)
        elif kind == "ground-truth":
            self._demonstrate(E2_PERSON, context, "path")
        elif kind == "tlx":
            self.run.tlx = {k: int(self.rng.integers(0, 21)) * 5 for k in ui_labels.TLX_SCALES}
            self._timed("tlx", self.client.submit_tlx, self.run.tlx)
        elif state.get("statements"):
            self._rate(state, context)
        elif "execute" in allowed and not state.get("executed"):
            self._timed("execute", self.client.execute, self.execution_speed)
        elif kind == "review" and "advance" in allowed:
            self._review_done(state, context)
        elif "plan" in allowed:
            self._timed("plan", self.client.plan)
        else:
            raise ClientError(f"no action fits step {state.get('step')!r} (allowed: {sorted(allowed)})")

    def _demonstrate(self, person: Demonstrator, context: Context, part: str) -> None:
        self._record(lambda: person.demonstrate(context, self.rng), part)
        self._timed("learn", self.client.learn, part)
        self.run.demos.append(part)

    def _velocity(self, context: Context) -> None:
        lo, hi = SPEED_RANGE
        near, far = (float(np.clip(v, lo, hi)) for v in (self.person.speed_near, self.person.speed_far))
        if self.slider_velocity:
            self._timed("speeds", self.client.set_speeds, near, far)
        else:  # dragged along the straight line at the person's speeds; the sliders if the drag keeps failing
            try:
                self._record(lambda: slider_demonstration(context, near, far), "velocity")
            except ActionRefusedError:
                self.run.retries += 1
                self._timed("speeds", self.client.set_speeds, near, far)
        self._timed("learn", self.client.learn, "velocity")
        self.run.demos.append("velocity")

    def _record(self, make: Any, kind: str) -> None:
        """Record one demonstration; a rejected one is redone slower (as a person would), at most twice."""
        speed = self.client.speed
        try:
            for attempt in range(MAX_REDOS + 1):
                try:
                    self._timed("demonstrate", self.client.demonstrate, make(), kind)
                    return
                except ActionRefusedError:
                    if attempt == MAX_REDOS:
                        raise
                    self.run.retries += 1
                    self.client.speed /= 2  # the arm lagged behind the hand: go slower
        finally:
            self.client.speed = speed

    def _rate(self, state: dict[str, Any], context: Context) -> None:
        error = self._error(state, context)
        value = int(np.clip(round(7 - 20 * error), 1, 7))
        for statement in state["statements"]:
            self._timed("rate", self.client.rate, statement, value)
            self.run.ratings.append(
                {"step": state.get("step"), "plan_id": state["plan"].get("id"), "statement": statement, "value": value}
            )

    def _review_done(self, state: dict[str, Any], context: Context) -> None:
        step = state["step"]
        done = self.run.corrections.get(step, 0)
        if self._error(state, context) <= SATISFIED_ERROR or done >= self.max_corrections:
            self._timed("continue", self.client.continue_)
            return
        self.run.corrections[step] = done + 1
        self._demonstrate(self.person, context, "path")

    def _error(self, state: dict[str, Any], context: Context) -> float:
        """Normalised distance error of the shown plan against this person's ground-truth mean."""
        person = E2_PERSON if state.get("experiment") == "experiment-2" else self.person
        key = f"{state.get('scenario')}:{person}"
        if key not in self._truth:
            self._truth[key] = mean_demonstration(person.ground_truth(context, 4, self.rng))
        return float(metrics.distance_error(context, trajectory_of(state["plan"]), self._truth[key]))

    def _timed(self, name: str, fn: Any, *args: Any) -> Any:
        return timed(self.run, name, fn, *args)


def simulate_participant(
    url: str,
    participant: str,
    preset: str,
    seed: int,
    *,
    speed: float = 1.0,
    timeout: float = 120.0,
    last_step: str = "done",
    max_corrections: int = MAX_CORRECTIONS,
    execution_speed: float | None = None,
    on_state: Callable[[dict[str, Any]], None] | None = None,
    questions: int = 0,
) -> ParticipantRun:
    """One participant from sign-in to ``last_step``; errors are recorded, never raised.

    ``on_state`` hears each session state the participant acts on (``step_index`` of ``steps``).
    ``questions`` > 0: the participant signs in to free play instead (``url`` the experimenter
    link), demonstrates once and answers that many comparison questions (:mod:`app.client.pilot_questions`).
    """
    run = ParticipantRun(participant, preset)
    t0 = time.perf_counter()
    try:
        with HeadlessClient(url, participant, timeout=timeout, speed=speed, free_play=questions > 0) as client:
            try:
                if questions > 0:
                    FreePlayAnswers(client, PRESETS[preset], seed, run).run_questions(questions)
                else:
                    StudyDriver(
                        client,
                        PRESETS[preset],
                        np.random.default_rng(seed),
                        run,
                        slider_velocity=seed % 2 == 1,
                        max_corrections=max_corrections,
                        execution_speed=execution_speed,
                        on_state=on_state,
                    ).run_to(last_step)
            finally:
                state = client.state() if client.conn is not None and client.conn.connected else {}
                run.final_step = state.get("step")
                run.stored = stored(state)
    except AppError as exc:
        run.error = f"{type(exc).__name__}: {exc}"
    run.elapsed_s = time.perf_counter() - t0
    return run


def run_pilot(
    url: str,
    participants: int,
    *,
    seed: int = 0,
    speed: float = 1.0,
    timeout: float = 120.0,
    prefix: str = "pilot",
    last_step: str = "done",
    execution_speed: float | None = None,
    questions: int = 0,
) -> dict[str, Any]:
    """Run ``participants`` simulated participants at once (one thread each); returns the summary.

    On a terminal each participant has a bar on stderr (its step of the protocol's, the time left)
    moved as its session advances. ``questions`` > 0: free-play participants each answer that many
    comparison questions instead of taking the study (``url``: the experimenter link).
    """
    if participants < 1:
        raise ClientError(f"participants: must be at least 1, got {participants}")
    if questions < 0:
        raise ClientError(f"questions: must be 0 or more, got {questions}")
    if questions and ui_labels.EXPERIMENTER_PATH not in url:
        raise ClientError("questions: free play opens from the experimenter link only (prefteach serve prints it)")
    presets = sorted(PRESETS)
    runs: list[ParticipantRun | None] = [None] * participants
    ids = [f"{prefix}-{seed}-{i + 1}" for i in range(participants)]
    bars = [progress_bar(None, pid, unit="step", position=i) for i, pid in enumerate(ids)]

    def one(i: int) -> None:
        runs[i] = simulate_participant(
            url,
            ids[i],
            presets[i % len(presets)],
            seed * 1000 + i,
            speed=speed,
            timeout=timeout,
            last_step=last_step,
            execution_speed=execution_speed,
            questions=questions,
            # the last step is "done": reaching it is the whole protocol
            on_state=lambda s: move(bars[i], s["step_index"], len(s["steps"]) - 1, s["step"]),
        )

    try:
        elapsed = side_by_side(participants, one, "pilot")
    finally:
        for bar in bars:
            bar.close()
    done = [r for r in runs if r is not None]
    timings: dict[str, list[float]] = defaultdict(list)
    for r in done:
        for name, values in r.timings.items():
            timings[name].extend(values)
    return {
        "participants": [r.to_dict() for r in done],
        "errors": [{"participant": r.participant, "error": r.error} for r in done if r.error],
        "completed": sum(r.error is None for r in done),
        "elapsed_s": round(elapsed, 2),
        "timings": {name: stats(values) for name, values in sorted(timings.items())},
        "seed": seed,
    }
