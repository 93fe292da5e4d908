"""Client scripts are checked whole before connecting; bad steps are named by their field."""

from __future__ import annotations

import json

import pytest

from app.cli.main import main
from app.client.exceptions import ScriptError
from app.client.script import parse_script

LINE = {"t": [0.0, 1.0, 2.0], "x": [[0.45, 0.5, 0.1], [0.45, 0.0, 0.3], [0.45, -0.56, 0.32]]}


def test_every_contract_kind_parses():
    steps = parse_script(
        [
            {"scenario": "scenario-1"},
            {"demonstrate": "path", "trajectory": LINE},
            {"learn": "path"},
            {"plan": True},
            {"execute": True},
            {"rate": {"statement": "The robot accomplished the task well", "value": 6}},
            {"tlx": {"mental": 10, "physical": 20, "temporal": 30, "performance": 40, "effort": 50, "frustration": 60}},
            {"continue": True},
            {"speeds": {"near": 0.05, "far": 0.2}},
            {"execute": {"speed": 4}},
        ]
    )
    assert [s.index for s in steps] == list(range(1, 11))
    assert steps[1].trajectory.duration == 2.0


@pytest.mark.parametrize(
    "doc, field",
    [
        ({}, "steps"),
        ([{"plan": True, "execute": True}], "steps[0]"),
        ([{"fly": True}], "steps[0]"),
        ([{"plan": True}, {"demonstrate": "sideways", "trajectory": LINE}], "steps[1].demonstrate"),
        ([{"demonstrate": "path"}], "steps[0].trajectory"),
        ([{"demonstrate": "path", "trajectory": {"t": [0, 0], "x": [[0, 0, 0], [1, 1, 1]]}}], "steps[0].trajectory"),
        ([{"rate": {"statement": "s", "value": 8}}], "steps[0].rate.value"),
        ([{"rate": {"statement": "s", "value": True}}], "steps[0].rate.value"),
        ([{"tlx": {"mental": 10}}], "steps[0].tlx"),
        (
            [
                {
                    "tlx": {
                        "mental": 10,
                        "physical": 20,
                        "temporal": 30,
                        "performance": 40,
                        "effort": 500,
                        "frustration": 60,
                    }
                }
            ],
            "steps[0].tlx.effort",
        ),
        ([{"speeds": {"near": -1, "far": 0.2}}], "steps[0].speeds.near"),
        ([{"plan": "yes"}], "steps[0].plan"),
        ([{"execute": {"speed": 0}}], "steps[0].execute.speed"),
    ],
)
def test_bad_steps_name_their_field(doc, field):
    with pytest.raises(ScriptError) as info:
        parse_script(doc)
    assert info.value.field == field


def test_cli_rejects_a_bad_script_before_connecting(tmp_path, capsys):
    script = tmp_path / "s.json"
    script.write_text(json.dumps([{"learn": "everything"}]))
    with pytest.raises(SystemExit) as info:
        main(["client", "--url", "http://127.0.0.1:9", "--participant", "P1", "--script", str(script)])
    assert info.value.code == 2
    assert "steps[0].learn" in capsys.readouterr().err


def test_cli_reports_an_unreachable_server_in_one_line(tmp_path, capsys):
    script = tmp_path / "s.json"
    script.write_text(json.dumps([{"plan": True}]))
    with pytest.raises(SystemExit) as info:
        main(
            ["client", "--url", "http://127.0.0.1:9", "--participant", "P1", "--script", str(script), "--timeout", "3"]
        )
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot connect" in err[0]


def test_a_compare_step_takes_an_answer_or_undo_and_refuses_anything_else():
    steps = parse_script([{"compare": "a"}, {"compare": "same"}, {"compare": "undo"}])
    assert [(s.kind, s.arg) for s in steps] == [("compare", "a"), ("compare", "same"), ("compare", "undo")]
    with pytest.raises(ScriptError, match=r"steps\[0\]\.compare"):
        parse_script([{"compare": "left"}])
