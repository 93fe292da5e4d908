"""The experimenter's view of a study database: every participant's progress, and IDs made in advance.

IDs the experimenter creates go into the ``roster`` table (optionally with the scenario experiment 2
trains on); the participant's session itself starts at their first sign-in, as any other.

Example (``db_path``: a study database file):
    >>> store = Store.open(db_path)
    >>> create_ids(store, 2, prefix="R", training_scenario="scenario-3")
    ['R01', 'R02']
    >>> [(s.participant, s.started, s.training_scenario) for s in list_participants(store) if s.participant[0] == "R"]
    [('R01', False, 'scenario-3'), ('R02', False, 'scenario-3')]
    >>> store.close()
"""

from __future__ import annotations

import re
import time
from dataclasses import asdict, dataclass
from typing import Any

from app.domain.exceptions import InvalidSessionInputError
from app.domain.participant_steps import step_in, steps_of
from app.domain.protocol import SCENARIOS, Step, steps_for
from app.domain.snapshot import load_participant
from app.domain.store import Store, insert
from app.domain.stored_study import stored_study
from app.domain.validation import check_participant_id

MAX_NEW_IDS = 100  # per press of the button: a typo of 1000 must not fill the list
_PREFIX = re.compile(r"^[A-Za-z][A-Za-z0-9_.-]{0,20}$")


def position(mode: str, step_id: str, steps: tuple[Step, ...] | None = None) -> tuple[int, int]:
    """``(n, m)``: the step is the n-th of the m steps a participant works through (1-based).

    The final "done" step counts as n = m + 1, so "step n of m" reads as finished there. ``steps``
    are the participant's own (default: the mode's steps of the paper's study).

    Example:
        >>> position("study", "familiarisation"), position("study", "done"), position("free", "free-play")
        ((1, 13), (14, 13), (1, 1))
    """
    steps = steps_for(mode) if steps is None else steps
    ids = [s.id for s in steps]
    count = len(ids) - (1 if steps[-1].kind == "done" else 0)
    return ids.index(step_id) + 1, count


@dataclass(frozen=True)
class ParticipantSummary:
    """One line of the experimenter's list: where a participant is, and when they last did something.

    ``mode`` and ``step`` are ``None`` for an ID created but never signed in with; times are Unix
    seconds; ``last_activity`` is the latest event the session logged (``None`` before sign-in).

    Example:
        >>> s = ParticipantSummary("P01", "study", "e1-tlx", "tlx", "experiment-1", None, "scenario-1", 100.0, 160.0)
        >>> s.started, s.finished, s.position
        (True, False, (7, 13))
    """

    participant: str
    mode: str | None
    step: str | None
    step_kind: str | None
    experiment: str | None
    scenario: str | None
    training_scenario: str | None
    created_at: float
    last_activity: float | None
    condition: str | None = None  # between subjects: the participant's condition
    order: str | None = None  # the conditions they meet, in order, comma-separated (None before sign-in)
    steps: tuple[Step, ...] | None = None  # their own steps (None: the mode's steps of the paper's study)

    @property
    def started(self) -> bool:
        return self.mode is not None

    @property
    def finished(self) -> bool:
        return self.step_kind == "done"

    @property
    def position(self) -> tuple[int, int] | None:
        """``(n, m)`` as :func:`position` gives it; ``None`` before the first sign-in."""
        return position(self.mode, self.step, self.steps) if self.mode is not None and self.step is not None else None

    def to_dict(self) -> dict[str, Any]:
        n_m = self.position
        doc = asdict(self)
        doc.pop("steps")
        return {**doc, "step_number": n_m[0] if n_m else None, "step_count": n_m[1] if n_m else None}


def list_participants(store: Store) -> list[ParticipantSummary]:
    """Everyone who signed in (in sign-in order), then the created IDs nobody used yet (in creation order)."""
    with store.snapshot():
        active = store.rows(
            "SELECT p.participant, p.mode, p.step, p.scenario, p.training_scenario, p.created_at, p.condition, "
            "p.condition_order, "
            "(SELECT MAX(e.created_at) FROM events e WHERE e.participant = p.participant) AS last_activity "
            "FROM participants p ORDER BY p.number"
        )
        waiting = store.rows(
            "SELECT participant, training_scenario, created_at FROM roster "
            "WHERE participant NOT IN (SELECT participant FROM participants) ORDER BY created_at, participant"
        )
    study = stored_study(store)
    out = []
    for r in active:
        steps = steps_of(study, r["mode"], r["condition_order"])
        step = step_in(steps, r["step"])
        out.append(
            ParticipantSummary(
                r["participant"],
                r["mode"],
                step.id,
                step.kind,
                step.experiment,
                r["scenario"],
                r["training_scenario"],
                float(r["created_at"]),
                None if r["last_activity"] is None else float(r["last_activity"]),
                r["condition"],
                r["condition_order"],
                steps,
            )
        )
    for r in waiting:
        out.append(
            ParticipantSummary(
                r["participant"], None, None, None, None, None, r["training_scenario"], float(r["created_at"]), None
            )
        )
    return out


def create_ids(
    store: Store, count: int, *, prefix: str = "P", training_scenario: str | None = None, now: float | None = None
) -> list[str]:
    """Create ``count`` new IDs ``<prefix>01``, ``<prefix>02``, … after the highest one in use; the IDs.

    ``training_scenario`` (one of the study scenarios) fixes the scenario experiment 2 trains on for
    these participants; ``None`` keeps the alternation by sign-in order.
    """
    if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= MAX_NEW_IDS:
        raise InvalidSessionInputError("count", f"must be a whole number from 1 to {MAX_NEW_IDS}, got {count!r}")
    prefix = prefix.strip() if isinstance(prefix, str) else prefix
    if not isinstance(prefix, str) or not _PREFIX.match(prefix):
        raise InvalidSessionInputError(
            "prefix", f"must start with a letter and hold letters, digits, '-', '_' or '.' only, got {prefix!r}"
        )
    if training_scenario is not None and training_scenario not in SCENARIOS:
        raise InvalidSessionInputError(
            "training_scenario", f"must be one of {', '.join(SCENARIOS)} (or none), got {training_scenario!r}"
        )
    stamp = time.time() if now is None else now
    with store.transaction() as conn:
        in_use = conn.execute("SELECT participant FROM participants UNION SELECT participant FROM roster")
        taken = {r[0] for r in in_use}
        numbers = [int(m.group(1)) for t in taken if (m := re.fullmatch(re.escape(prefix) + r"(\d+)", t))]
        start = max(numbers, default=0) + 1
        ids = [check_participant_id(f"{prefix}{n:02d}") for n in range(start, start + count)]
        for pid in ids:
            insert(conn, "roster", {"participant": pid, "created_at": stamp, "training_scenario": training_scenario})
    return ids


def is_known(store: Store, participant: str) -> bool:
    """Whether the ID was created by the experimenter or already has a session."""
    return bool(
        store.rows(
            "SELECT 1 FROM roster WHERE participant = ? UNION SELECT 1 FROM participants WHERE participant = ?",
            (participant, participant),
        )
    )


def skip_step(db_path: str, participant: str) -> dict[str, Any]:
    """The experimenter's skip of a participant's current step (``TeachingSession.advance(force=True)``).

    Only steps that end by the participant's choice can be skipped (familiarisation, a review, a
    rating step, the TLX); a step that ends with a demonstration raises ``ProtocolError``. Returns
    the participant's new state.
    """
    from app.domain.session import TeachingSession

    store = Store.open(db_path)
    try:
        exists = load_participant(store, check_participant_id(participant)) is not None
    finally:
        store.close()
    if not exists:
        raise InvalidSessionInputError("participant", f"{participant!r} has not signed in yet: no step to skip")
    session = TeachingSession.open(db_path, participant)
    try:
        return session.advance(force=True)
    finally:
        session.close()
