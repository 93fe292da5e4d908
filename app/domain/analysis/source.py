"""The study database, read-only: the rows the analysis needs, as typed records.

The file is opened with SQLite's ``mode=ro`` (never created, migrated or written; a server may
keep writing it meanwhile: every read happens in one transaction, so one consistent state is
read). Its ``PRAGMA user_version`` must be this prefteach's schema version.

Example:
    >>> import os, tempfile
    >>> from app.domain.store import Store
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = os.path.join(folder, "study.sqlite")
    ...     Store.open(path).close()   # what a server creates on its first start
    ...     data = load_study(path)
    >>> data.schema_version == SCHEMA_VERSION, data.participants
    (True, ())
"""

from __future__ import annotations

import json
import os
import sqlite3
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from app.domain.analysis.exceptions import (
    DatabaseMissingError,
    DatabaseUnreadableError,
    NewerDatabaseError,
    NotAStudyDatabaseError,
    OlderDatabaseError,
)
from app.domain.protocol import TLX_SCALES
from app.domain.store import SCHEMA_VERSION, TABLES

READ_TIMEOUT_S = 30.0  # how long a read waits for another process's exclusive lock, as the store's writers do


@dataclass(frozen=True)
class Participant:
    """One signed-in participant: ``mode`` is ``study`` or ``free``; ``step`` where they are now.

    Example:
        >>> Participant("P01", 0, "study", "done", "scenario-1").finished_study
        True
    """

    participant: str
    number: int
    mode: str
    step: str
    training_scenario: str | None

    @property
    def finished_study(self) -> bool:
        return self.step == "done"


@dataclass(frozen=True)
class Demonstration:
    """A stored demonstration's bookkeeping (its samples are not read): ``duration_s`` in s.

    Example:
        >>> Demonstration("P01", "experiment-1", "e1-scenario-1-path", "scenario-1", "path", "training", 12.5).kind
        'path'
    """

    participant: str
    experiment: str | None
    step: str
    scenario: str | None
    kind: str  # path | velocity | both
    purpose: str  # practice | training | correction | ground_truth | ground_truth_mean | free
    duration_s: float


@dataclass(frozen=True)
class Plan:
    """A trajectory shown to a participant; experiment 2's carry their errors (unitless).

    Example:
        >>> plan = Plan(7, "P01", "experiment-2", "e2-scenario-1-rate", "scenario-1", "dummy-1", 0, 0.2, {})
        >>> plan.source, plan.distance_error
        ('dummy-1', 0.2)
    """

    id: int
    participant: str
    experiment: str | None
    step: str
    scenario: str | None
    source: str  # optimized | dummy-1 | dummy-2 (experiment 2), or what planned it
    position: int | None
    distance_error: float | None
    feature_errors: dict[str, float]


@dataclass(frozen=True)
class Rating:
    """One 7-point Likert answer about plan ``plan_id``.

    Example:
        >>> Rating("P01", "experiment-1", "e1-scenario-1-review", "scenario-1", 3, "The robot ...", 6).value
        6
    """

    participant: str
    experiment: str | None
    step: str
    scenario: str | None
    plan_id: int
    statement: str
    value: int


@dataclass(frozen=True)
class TlxAnswer:
    """One NASA-TLX questionnaire: the six scales (0-100) by name.

    Example:
        >>> answer = TlxAnswer("P01", "e1-tlx", {k: 50.0 for k in TLX_SCALES})
        >>> answer.raw_tlx
        50.0
    """

    participant: str
    step: str
    scales: dict[str, float]

    @property
    def raw_tlx(self) -> float:
        """Raw TLX: the unweighted mean of the six scales."""
        return sum(self.scales[k] for k in TLX_SCALES) / len(TLX_SCALES)


@dataclass(frozen=True)
class Feedback:
    """Experiment 1's effort row the store writes at "Continue": ``wall_time_s`` runs from the
    scenario's first step to that moment.

    Example:
        >>> Feedback("P01", "scenario-2", 1, 40.2).wall_time_s
        40.2
    """

    participant: str
    scenario: str
    feedback_count: int
    wall_time_s: float


@dataclass(frozen=True)
class Comparison:
    """One comparison question: ``answer`` a, b or same (None: never answered), ``time_to_answer_s`` in s.

    Example:
        >>> Comparison("P01", "path", "a", 4.2, False).counts
        True
    """

    participant: str
    part: str
    answer: str | None
    time_to_answer_s: float | None
    undone: bool

    @property
    def counts(self) -> bool:
        """An answer the belief uses: given and not taken back."""
        return self.answer is not None and not self.undone


@dataclass(frozen=True)
class PushRow:
    """One push on the moving arm: who, how long it lasted (s), and whether it was taken back."""

    participant: str
    duration_s: float
    undone: bool


@dataclass(frozen=True)
class StudyData:
    """Everything the analysis reads from one database, in id order per table.

    ``forced`` lists the steps the experimenter skipped with a forced Continue, as
    (participant, step); ``meta`` is the file's own record of the prefteach that made it
    (``prefteach_version``, ``git_commit``, ...).

    Example:
        >>> StudyData.empty().participants
        ()
    """

    path: str
    schema_version: int
    participants: tuple[Participant, ...]
    demonstrations: tuple[Demonstration, ...]
    plans: tuple[Plan, ...]
    ratings: tuple[Rating, ...]
    tlx: tuple[TlxAnswer, ...]
    feedback: tuple[Feedback, ...]
    forced: tuple[tuple[str, str], ...]
    meta: Mapping[str, str | None] = field(default_factory=dict)
    comparisons: tuple[Comparison, ...] = ()
    pushes: tuple[PushRow, ...] = ()

    @classmethod
    def empty(cls, path: str = "study.sqlite", participants: tuple[Participant, ...] = ()) -> StudyData:
        """Data with ``participants`` and no rows in any other table (examples, tests)."""
        return cls(path, SCHEMA_VERSION, participants, (), (), (), (), (), ())


def load_study(path: str) -> StudyData:
    """Read ``path`` read-only; raises an :class:`~app.domain.analysis.exceptions.AnalysisError`
    subclass for a missing file, a file that is no study database, or another schema version."""
    if not os.path.isfile(path):
        raise DatabaseMissingError(path)
    try:
        conn = sqlite3.connect(f"{_uri(path)}?mode=ro", uri=True, isolation_level=None, timeout=READ_TIMEOUT_S)
    except sqlite3.Error as exc:
        raise DatabaseUnreadableError(path, str(exc)) from None
    conn.row_factory = sqlite3.Row
    try:
        conn.execute("BEGIN")  # one read snapshot of every table, even while a server writes
        version = _check_schema(conn, path)
        return StudyData(
            path=path,
            schema_version=version,
            participants=tuple(_participant(r) for r in _rows(conn, "participants", "number")),
            demonstrations=tuple(_demonstration(r) for r in _rows(conn, "demonstrations")),
            plans=tuple(_plan(r) for r in _rows(conn, "plans")),
            ratings=tuple(_rating(r) for r in _rows(conn, "likert")),
            tlx=tuple(_tlx(r) for r in _rows(conn, "tlx")),
            feedback=tuple(
                Feedback(r["participant"], r["scenario"], int(r["feedback_count"]), float(r["interaction_time_s"]))
                for r in _rows(conn, "feedback")
                if r["experiment"] == "experiment-1"
            ),
            forced=tuple(_forced(conn)),
            meta={r["key"]: r["value"] for r in _rows(conn, "meta", "key")},
            comparisons=tuple(_comparison(r) for r in _rows(conn, "comparisons")),
            pushes=tuple(
                PushRow(r["participant"], float(r["duration_s"]), bool(r["undone"])) for r in _rows(conn, "pushes")
            ),
        )
    except sqlite3.OperationalError as exc:  # SQLite could not read it: says nothing about what the file is
        raise DatabaseUnreadableError(path, str(exc)) from None
    except sqlite3.DatabaseError as exc:  # e.g. "file is not a database"
        raise NotAStudyDatabaseError(path, str(exc)) from None
    finally:
        conn.close()


def _uri(path: str) -> str:
    """A ``file:`` URI for any path (``?`` and ``#`` in a name must not start a query)."""
    return "file:" + os.path.abspath(path).replace("%", "%25").replace("?", "%3f").replace("#", "%23")


def _check_schema(conn: sqlite3.Connection, path: str) -> int:
    version = int(conn.execute("PRAGMA user_version").fetchone()[0])
    if version > SCHEMA_VERSION:
        raise NewerDatabaseError(path, version, SCHEMA_VERSION)
    tables = {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
    if version == 0 or not {"participants", "plans", "likert"} <= tables:
        raise NotAStudyDatabaseError(path, "it has no study tables (participants, plans, likert, ...)")
    if version < SCHEMA_VERSION:
        raise OlderDatabaseError(path, version, SCHEMA_VERSION)
    missing = sorted(set(TABLES) - tables)
    if missing:
        raise NotAStudyDatabaseError(path, f"table(s) {', '.join(missing)} missing")
    return version


def _rows(conn: sqlite3.Connection, table: str, order: str = "id") -> list[sqlite3.Row]:
    return conn.execute(f"SELECT * FROM {table} ORDER BY {order}").fetchall()


def _participant(r: sqlite3.Row) -> Participant:
    return Participant(r["participant"], int(r["number"]), r["mode"], r["step"], r["training_scenario"])


def _demonstration(r: sqlite3.Row) -> Demonstration:
    return Demonstration(
        r["participant"], r["experiment"], r["step"], r["scenario"], r["kind"], r["purpose"], float(r["duration_s"])
    )


def _plan(r: sqlite3.Row) -> Plan:
    errors: dict[str, Any] = json.loads(r["feature_errors_json"] or "null") or {}
    return Plan(
        int(r["id"]),
        r["participant"],
        r["experiment"],
        r["step"],
        r["scenario"],
        r["source"],
        r["position"],
        None if r["distance_error"] is None else float(r["distance_error"]),
        {k: float(v) for k, v in errors.items() if v is not None},
    )


def _rating(r: sqlite3.Row) -> Rating:
    return Rating(
        r["participant"], r["experiment"], r["step"], r["scenario"], int(r["plan_id"]), r["statement"], int(r["value"])
    )


def _comparison(r: sqlite3.Row) -> Comparison:
    seconds = r["time_to_answer_s"]
    return Comparison(
        r["participant"], r["part"], r["answer"], None if seconds is None else float(seconds), bool(r["undone"])
    )


def _tlx(r: sqlite3.Row) -> TlxAnswer:
    return TlxAnswer(r["participant"], r["step"], {k: float(r[k]) for k in TLX_SCALES})


def _forced(conn: sqlite3.Connection) -> list[tuple[str, str]]:
    out = []
    for r in conn.execute("SELECT participant, detail_json FROM events WHERE kind = 'advance' ORDER BY id"):
        detail = json.loads(r["detail_json"] or "{}")
        if detail.get("forced"):
            out.append((r["participant"], str(detail.get("from"))))
    return out
