"""Tidy tables of a study database, for pandas or R as they are: one row per observation.

Tables (names are a contract): ``participants``, ``demonstrations``, ``plans``, ``weights``,
``likert``, ``tlx``, ``events``; plus ``feedback`` (experiment 1's effort per scenario),
``executions`` and ``comparisons`` (each comparison question: ``part``, both motions ``a`` and ``b``,
``information_gain`` in bits, ``answer`` a/b/same or empty if unanswered, ``time_to_answer_s``,
``undone`` 1 for an answer taken back) and ``pushes`` (each push during an execution: its ``force``
trace, ``time_in_motion_s``, the deformed ``segment``, what was ``understood``, weights and plans
before and after, ``undone`` 1 for one taken back). Every table has a ``participant`` column; times are
``created_at`` (Unix seconds, for durations) and ``created_at_utc`` (ISO 8601); nested data
(trajectories, details) is one JSON-encoded cell. ``meta`` is ``key,value`` rows:
``prefteach_version`` and ``git_commit`` of the exporting prefteach, the schema version, and as
``database_*`` the file's own record of the prefteach that made it; each participant's row names
the prefteach that ran their session, their ``condition`` (between subjects) and ``order`` (the
conditions they meet, comma-separated); ``likert`` and ``tlx`` rows carry the ``condition`` of their step.

Example:
    >>> tables = export_tables(":memory:")
    >>> sorted(tables)[:3], tables["likert"]
    (['comparisons', 'demonstrations', 'events'], [])
"""

from __future__ import annotations

import csv
import io
import json
import os
import tempfile
import zipfile
from datetime import UTC, datetime
from typing import Any

from app.domain.conditions import step_conditions
from app.domain.exceptions import StoreError
from app.domain.protocol import TLX_SCALES
from app.domain.store import Store
from app.domain.stored_study import stored_study
from app.provenance import provenance

TABLE_NAMES = (
    "participants",
    "demonstrations",
    "plans",
    "weights",
    "likert",
    "tlx",
    "events",
    "feedback",
    "executions",
    "comparisons",
    "pushes",
)
PATH_PREFERENCES = ("height", "obstacle_distance", "obstacle_side")  # feature-count error columns


def export_tables(db_path: str, participant: str | None = None) -> dict[str, list[dict[str, Any]]]:
    """Every table as a list of flat rows (one consistent snapshot, even while a study runs)."""
    if db_path != ":memory:" and not os.path.isfile(db_path):
        raise StoreError(f"study database {db_path!r} does not exist")
    store = Store.open(db_path)
    try:
        with store.snapshot():
            tables = {name: _ROWS[name](store, participant) for name in TABLE_NAMES}
            _add_conditions(store, tables)
            return {**tables, "meta": _meta(store)}
    finally:
        store.close()


def write_csv(tables: dict[str, list[dict[str, Any]]], out_dir: str) -> dict[str, str]:
    """Write ``<name>.csv`` per table into ``out_dir`` (created if needed); name → path."""
    os.makedirs(out_dir, exist_ok=True)
    paths = {}
    for name, rows in tables.items():
        path = os.path.join(out_dir, f"{name}.csv")
        columns = _columns(rows) or _EMPTY_COLUMNS.get(name, ["participant"])
        with open(path, "w", newline="", encoding="utf-8") as fh:
            writer = csv.DictWriter(fh, fieldnames=columns, restval="")
            writer.writeheader()
            writer.writerows(rows)
        paths[name] = path
    return paths


def export_csv(db_path: str, out_dir: str, participant: str | None = None) -> dict[str, list[dict[str, Any]]]:
    """Export ``db_path`` into ``out_dir`` as CSV files; the tables written."""
    tables = export_tables(db_path, participant)
    write_csv(tables, out_dir)
    return tables


def export_zip(db_path: str, participant: str | None = None) -> bytes:
    """The CSV files of :func:`export_csv` (everyone's, or one participant's) as the bytes of a zip file."""
    with tempfile.TemporaryDirectory() as out:
        export_csv(db_path, out, participant)
        buffer = io.BytesIO()
        with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as zf:
            for name in sorted(os.listdir(out)):
                zf.write(os.path.join(out, name), name)
    return buffer.getvalue()


def _select(store: Store, table: str, participant: str | None, order: str = "id") -> list[dict[str, Any]]:
    where, params = ("WHERE participant = ?", (participant,)) if participant is not None else ("", ())
    return store.rows(f"SELECT * FROM {table} {where} ORDER BY participant, {order}", params)


def _stamp(row: dict[str, Any]) -> dict[str, Any]:
    """``participant``, ``id``, both time columns first, then the rest (``*_json`` decoded to one cell)."""
    out: dict[str, Any] = {"participant": row["participant"]}
    if "id" in row:
        out["id"] = row["id"]
    out["created_at"] = row["created_at"]
    out["created_at_utc"] = datetime.fromtimestamp(row["created_at"], UTC).isoformat(timespec="milliseconds")
    for key, value in row.items():
        if key not in out:
            out[key[:-5] if key.endswith("_json") else key] = value
    return out


def _meta(store: Store) -> list[dict[str, Any]]:
    """``key,value`` rows: the exporting prefteach, the schema, and the database's own meta as ``database_*``."""
    rows: dict[str, Any] = {**provenance(), "schema_version": str(store.version)}
    rows.update({f"database_{key}": value for key, value in store.meta().items()})
    return [{"key": key, "value": value} for key, value in rows.items()]


def _add_conditions(store: Store, tables: dict[str, list[dict[str, Any]]]) -> None:
    """``order`` on each participant row; ``condition`` on each rating and TLX row (the condition of its step)."""
    study = stored_study(store)
    by_step: dict[str, dict[str, str | None]] = {}
    for r in tables["participants"]:
        r["order"] = r.pop("condition_order", None)
        by_step[r["participant"]] = step_conditions(study, r["order"])
    for name in ("likert", "tlx"):
        for r in tables[name]:
            r["condition"] = by_step.get(r["participant"], {}).get(r["step"])


def _participants(store: Store, participant: str | None) -> list[dict[str, Any]]:
    rows = [_stamp(r) for r in _select(store, "participants", participant, "number")]
    for r in rows:
        r.pop("context", None)
        r.pop("weights", None)  # the weights table holds their whole history
        r["finished"] = int(r["step"] == "done")
        # the counterbalancing index: this participant's rank among study participants
        r["study_index"] = (
            store.rows("SELECT COUNT(*) AS n FROM participants WHERE mode = 'study' AND number < ?", (r["number"],))[0][
                "n"
            ]
            if r["mode"] == "study"
            else None
        )
    return rows


def _demonstrations(store: Store, participant: str | None) -> list[dict[str, Any]]:
    return [_stamp(r) for r in _select(store, "demonstrations", participant)]


def _plans(store: Store, participant: str | None) -> list[dict[str, Any]]:
    runs: dict[int, list[dict[str, Any]]] = {}
    for e in _select(store, "executions", participant):
        runs.setdefault(e["plan_id"], []).append(json.loads(e["metrics_json"]))
    out = []
    for r in _select(store, "plans", participant):
        row = _stamp(r)
        errors = json.loads(row.pop("feature_errors") or "null") or {}
        for pref in PATH_PREFERENCES:
            row[f"feature_error_{pref}"] = errors.get(pref)
        doc = json.loads(row.pop("plan"))
        row["label"] = doc.get("label")
        last = runs.get(r["id"], [{}])[-1]
        row["executions"] = len(runs.get(r["id"], []))
        row["rms_error_m"], row["max_error_m"] = last.get("rms_error_m"), last.get("max_error_m")
        row["contacts"] = len(last.get("contacts", [])) if last else None
        row["trajectory"] = json.dumps(doc.get("trajectory"))
        out.append(row)
    return out


def _weights(store: Store, participant: str | None) -> list[dict[str, Any]]:
    out = []
    for r in _select(store, "weights", participant):
        row = _stamp(r)
        doc = json.loads(row.pop("weights"))
        row["feature_set"] = doc.get("feature_set")
        for name, value in doc["path"].items():
            _flatten(row, f"path_{name}", value)
        for name, value in doc["velocity"].items():
            _flatten(row, f"velocity_{name}", value)
        out.append(row)
    return out


def _flatten(row: dict[str, Any], key: str, value: Any) -> None:
    if isinstance(value, list):
        for i, v in enumerate(value):
            row[f"{key}_{i}"] = v
    else:
        row[key] = value


def _likert(store: Store, participant: str | None) -> list[dict[str, Any]]:
    plans = {r["id"]: r for r in _select(store, "plans", participant)}
    attempt: dict[int, int] = {}  # 1 = the first trajectory of its step (the paper's Fig. 5B)
    per_step: dict[tuple[str, str], int] = {}
    for pid, r in sorted(plans.items()):
        key = (r["participant"], r["step"])
        per_step[key] = attempt[pid] = per_step.get(key, 0) + 1
    out = []
    for r in _select(store, "likert", participant):
        row = _stamp(r)
        shown = plans.get(r["plan_id"], {})
        row["plan_source"], row["plan_position"] = shown.get("source"), shown.get("position")
        row["plan_attempt"] = attempt.get(r["plan_id"])
        out.append(row)
    return out


def _tlx(store: Store, participant: str | None) -> list[dict[str, Any]]:
    rows = [_stamp(r) for r in _select(store, "tlx", participant)]
    for r in rows:
        r["raw_tlx"] = sum(r[k] for k in TLX_SCALES) / len(TLX_SCALES)  # Raw TLX: the unweighted mean
    return rows


def _events(store: Store, participant: str | None) -> list[dict[str, Any]]:
    return [_stamp(r) for r in _select(store, "events", participant)]


def _feedback(store: Store, participant: str | None) -> list[dict[str, Any]]:
    return [_stamp(r) for r in _select(store, "feedback", participant)]


def _executions(store: Store, participant: str | None) -> list[dict[str, Any]]:
    out = []
    for r in _select(store, "executions", participant):
        row = _stamp(r)
        metrics = json.loads(row.pop("metrics"))
        for key, value in metrics.items():
            if isinstance(value, (int, float, str, bool)) or value is None:
                row[key] = value
        row["contacts"] = len(metrics.get("contacts", []))
        out.append(row)
    return out


def _comparisons(store: Store, participant: str | None) -> list[dict[str, Any]]:
    return [_stamp(r) for r in _select(store, "comparisons", participant)]


def _pushes(store: Store, participant: str | None) -> list[dict[str, Any]]:
    return [_stamp(r) for r in _select(store, "pushes", participant)]


_ROWS = {
    "participants": _participants,
    "demonstrations": _demonstrations,
    "plans": _plans,
    "weights": _weights,
    "likert": _likert,
    "tlx": _tlx,
    "events": _events,
    "feedback": _feedback,
    "executions": _executions,
    "comparisons": _comparisons,
    "pushes": _pushes,
}
_BASE = ["participant", "id", "created_at", "created_at_utc"]
# headers of empty tables, so an empty export still reads as typed, named columns
_EMPTY_COLUMNS = {
    "participants": [
        "participant",
        "created_at",
        "created_at_utc",
        "number",
        "mode",
        "training_scenario",
        "step",
        "condition",
        "order",
        "finished",
    ],
    "likert": _BASE
    + [
        "experiment",
        "step",
        "scenario",
        "plan_id",
        "statement",
        "value",
        "plan_source",
        "plan_position",
        "plan_attempt",
        "condition",
    ],
    "tlx": _BASE + ["experiment", "step", *TLX_SCALES, "raw_tlx", "condition"],
    "events": _BASE + ["step", "scenario", "kind", "detail"],
    "comparisons": _BASE
    + [
        "step",
        "scenario",
        "context",
        "part",
        "feature_set",
        "information_gain",
        "a",
        "b",
        "answer",
        "answered_at",
        "time_to_answer_s",
        "undone",
        "undone_at",
    ],
    "pushes": _BASE
    + [
        "step",
        "scenario",
        "plan_id",
        "time_in_motion_s",
        "time_in_plan_s",
        "duration_s",
        "dt_s",
        "force",
        "force_across_n",
        "force_along_n",
        "understood",
        "segment",
        "weights_before",
        "weights_after",
        "plan_before",
        "plan_after_id",
        "plan_after",
        "undone",
        "undone_at",
    ],
    "meta": ["key", "value"],
}


def _columns(rows: list[dict[str, Any]]) -> list[str]:
    """Union of the rows' keys in first-seen order (rows of one table may differ in feature set)."""
    seen: dict[str, None] = {}
    for r in rows:
        for k in r:
            seen.setdefault(k, None)
    return list(seen)
