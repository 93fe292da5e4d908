"""`prefteach export`: tidy CSV files (one row per observation, a participant column) and --json."""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from app.cli.main import main
from app.domain.protocol import TLX_SCALES
from app.domain.session import TeachingSession
from tests.app.domain.session_driver import TLX, ideal_arm, run_until

CONTRACT = ("participants", "demonstrations", "plans", "weights", "likert", "tlx", "events")


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """Two participants: one through experiment 1 and the first rating of experiment 2, one in free play."""
    db = str(tmp_path_factory.mktemp("export") / "study.db")
    a = TeachingSession.open(db, "A", executor=ideal_arm)
    run_until(a, "e2-scenario-1-rate", np.random.default_rng(0))
    plan = a.plan()
    a.execute()
    a.rate(plan["id"], "The robot adhered to the demonstrated preferences", 2)
    b = TeachingSession.open(db, "B", mode="free", executor=ideal_arm)
    b.submit_tlx({**TLX, "mental": 95})
    return db, a, b


def _read(path):
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def exported(study, tmp_path_factory):
    db = study[0]
    out = tmp_path_factory.mktemp("csv")
    assert main(["export", "--db", db, "--out", str(out)]) == 0
    return {p.stem: _read(p) for p in out.glob("*.csv")}


def test_every_contract_table_is_written_with_a_participant_column(exported):
    assert set(CONTRACT) <= set(exported)
    for name in CONTRACT:
        assert exported[name], name
        assert all(row["participant"] in ("A", "B") for row in exported[name])


def test_one_row_per_observation_matching_the_database(study, exported):
    db, a, _ = study
    for table in ("demonstrations", "plans", "weights", "likert", "tlx", "events"):
        n = a._store.rows(f"SELECT COUNT(*) AS n FROM {table}")[0]["n"]
        assert len(exported[table]) == n, table
    assert [r["participant"] for r in exported["participants"]] == ["A", "B"]
    assert {r["participant"]: r["step"] for r in exported["participants"]} == {
        "A": "e2-scenario-1-rate",
        "B": "free-play",
    }
    assert [(r["study_index"], r["training_scenario"]) for r in exported["participants"]] == [
        ("0", "scenario-1"),
        ("", ""),
    ]


def test_values_round_trip_as_typed_cells(exported):
    e1 = [r for r in exported["likert"] if r["experiment"] == "experiment-1"]
    assert e1 and {r["plan_attempt"] for r in e1} == {"1"}  # the driver was satisfied with every first plan
    rating = [r for r in exported["likert"] if r["plan_source"]][-1]
    assert rating["value"] == "2" and rating["experiment"] == "experiment-2" and rating["plan_position"] == "0"
    tlx = {r["participant"]: r for r in exported["tlx"]}
    assert float(tlx["B"]["mental"]) == 95 and float(tlx["A"]["effort"]) == TLX["effort"]
    assert float(tlx["B"]["raw_tlx"]) == pytest.approx((sum(TLX.values()) - TLX["mental"] + 95) / len(TLX_SCALES))
    for row in exported["weights"]:  # flattened: one number per cell, no JSON
        numbers = [float(v) for k, v in row.items() if k.startswith(("path_", "velocity_"))]
        assert numbers and all(math.isfinite(x) for x in numbers)
    demo = exported["demonstrations"][0]
    traj = json.loads(demo["trajectory"])
    assert len(traj["t"]) == int(demo["n_samples"]) and float(demo["duration_s"]) > 0
    shown = [p for p in exported["plans"] if p["experiment"] == "experiment-2"]
    assert shown and all(float(p["distance_error"]) >= 0 and p["feature_error_height"] for p in shown)
    assert {r["scenario"] for r in exported["feedback"]} == {"scenario-1", "scenario-2", "scenario-3"}


def test_participant_filter_and_json_output_match_the_csv(study, tmp_path):
    db = study[0]
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "app.cli.main",
            "export",
            "--db",
            db,
            "--out",
            str(tmp_path),
            "--json",
            "--participant",
            "B",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    tables = json.loads(proc.stdout)  # stdout holds the JSON alone
    assert all(r["participant"] == "B" for name, rows in tables.items() if name != "meta" for r in rows)
    meta_csv = {r["key"]: r["value"] for r in _read(tmp_path / "meta.csv")}
    assert {r["key"]: r["value"] or "" for r in tables["meta"]} == meta_csv  # JSON's null is CSV's empty cell
    assert len(tables["tlx"]) == 1 and tables["likert"] == []
    assert len(_read(tmp_path / "events.csv")) == len(tables["events"])
    assert _read(tmp_path / "likert.csv") == []  # header only, still readable


def test_missing_database_is_one_clear_error(tmp_path, capsys):
    with pytest.raises(SystemExit) as info:
        main(["export", "--db", str(tmp_path / "nope.db"), "--out", str(tmp_path / "out")])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("prefteach: error: study database") and "does not exist" in err
    assert not (tmp_path / "nope.db").exists()  # exporting never creates an empty database


def test_meta_csv_names_the_exporting_and_the_recording_prefteach(study, exported):
    from app.domain.store import SCHEMA_VERSION
    from app.provenance import provenance

    meta = {row["key"]: row["value"] for row in exported["meta"]}
    assert meta["prefteach_version"] == provenance()["prefteach_version"]
    assert meta["git_commit"] == (provenance()["git_commit"] or "")  # a null commit is an empty cell
    assert meta["database_prefteach_version"] == provenance()["prefteach_version"]  # this code made the file
    assert meta["schema_version"] == str(SCHEMA_VERSION)
    # each session names the code that ran it
    assert {row["prefteach_version"] for row in exported["participants"]} == {provenance()["prefteach_version"]}


def test_rows_carry_the_condition_and_order_where_they_apply(exported):
    people = {r["participant"]: r for r in exported["participants"]}
    assert (people["A"]["condition"], people["A"]["order"]) == ("paper", "paper")
    assert (people["B"]["condition"], people["B"]["order"]) == ("", "")  # free play meets no condition
    assert {r["condition"] for r in exported["likert"]} == {"paper"}
    assert {(r["participant"], r["condition"]) for r in exported["tlx"]} == {("A", "paper"), ("B", "")}
