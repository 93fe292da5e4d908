"""`prefteach check-study`: each participant's steps in their order, and a bad study file as one
line naming the key path with exit status 2 (a catalogue of mistakes, each from a valid file)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from app.cli.main import main

ROOT = Path(__file__).resolve().parents[3]
# a valid within-subject study; each catalogue case below changes one thing in it
VALID = """
title = "Two learners"
[scenes]
home = { builtin = "scenario-1" }
desk = { start = [0.45, 0.45, 0.1], goal = [0.5, -0.4, 0.15], obstacle = { center = [0.55, 0.0, 0.1], radius = 0.1 } }
[conditions.paper]
learner = "paper"
[conditions.projected]
learner = "projected"
[design]
kind = "within"
[items.liked]
statement = "I liked how the robot moved"
scale = 5
[[parts]]
kind = "familiarisation"
id = "intro"
[[parts]]
kind = "teaching"
id = "{condition}-{scene}-{mode}"
scenes = ["home"]
[[parts]]
kind = "generalisation"
id = "{condition}-{scene}-review"
scenes = ["home", "desk"]
items = ["liked"]
[[parts]]
kind = "sus"
id = "{condition}-sus"
"""


def _run(capsys, *argv: str) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as exc:
        main(list(argv))
    captured = capsys.readouterr()
    return int(exc.value.code or 0), captured.out, captured.err


def _write(tmp_path: Path, text: str) -> str:
    path = tmp_path / "study.toml"
    path.write_text(text, encoding="utf-8")
    return str(path)


def test_the_paper_study_lists_every_participants_steps_as_json(capsys) -> None:
    assert main(["check-study", str(ROOT / "studies" / "paper.toml"), "--participants", "2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["study"].startswith("Teaching a robot")
    assert [p["id"] for p in doc["participants"]] == ["P01", "P02"]
    steps = doc["participants"][0]["steps"]
    assert steps[1] == {
        **steps[1],
        "id": "e1-scenario-1-path",
        "title": "Experiment 1 · scenario 1 of 3 · show the path you like",
    }
    assert len(steps) == 14 and steps[-1]["id"] == "done"


def test_a_within_study_gives_each_participant_every_condition_in_a_balanced_order(tmp_path, capsys) -> None:
    assert main(["check-study", _write(tmp_path, VALID), "--json", "--participants", "4"]) == 0
    people = json.loads(capsys.readouterr().out)["participants"]
    assert [p["conditions"] for p in people] == [["paper", "projected"], ["projected", "paper"]] * 2
    ids = [s["id"] for s in people[1]["steps"]]
    # the condition's parts repeat together, in the participant's order
    assert ids == ["intro", "projected-home-path", "projected-home-velocity", "projected-home-review",
                   "projected-desk-review", "projected-sus", "paper-home-path", "paper-home-velocity",
                   "paper-home-review", "paper-desk-review", "paper-sus", "done"]  # fmt: skip


def test_the_text_listing_names_every_participant(tmp_path, capsys) -> None:
    assert main(["check-study", _write(tmp_path, VALID), "--participants", "3"]) == 0
    out = capsys.readouterr().out
    assert "P03 (paper, projected):" in out and "projected-sus" in out


CATALOGUE = {
    "unknown key": (('kind = "within"', 'kind = "within"\ncolour = "red"'), "design.colour: unknown key"),
    "wrong type": (("scale = 5", 'scale = "five"'), "items.liked.scale: expected an integer, got a string"),
    "unknown scene": (
        ('scenes = ["home", "desk"]', 'scenes = ["home", "attic"]'),
        "parts[2].scenes: 'attic' is unknown",
    ),
    "unknown condition": (('id = "{condition}-sus"', 'id = "sus"\ncondition = "dmp"'), "parts[3].condition: 'dmp'"),
    "unknown builtin scenario": (('builtin = "scenario-1"', 'builtin = "scenario-9"'), "scenes.home.builtin"),
    "empty part list": (('scenes = ["home"]\n', "scenes = []\n"), "parts[1].scenes: is empty"),
    "Likert scale of 1": (
        ("scale = 5", "scale = 1"),
        "items.liked.scale: a Likert scale needs at least 2 points, got 1",
    ),
    "unreachable scene": (
        ("goal = [0.5, -0.4, 0.15]", "goal = [1.5, -0.4, 0.15]"),
        "scenes.desk.goal: (1.500, -0.400, 0.150) m is out of the Panda's gripper-down reach",
    ),
    "within design with one condition": (
        ('kind = "within"', 'kind = "within"\nconditions = ["paper"]'),
        "a within design needs at least 2 conditions, got 1",
    ),
    "duplicate step ids": (('id = "{condition}-sus"', 'id = "intro"'), "parts[3].id: gives step id 'intro' twice"),
    "duplicate names in a list": (
        ('items = ["liked"]', 'items = ["liked", "liked"]'),
        "parts[2].items: names 'liked' twice",
    ),
    "duplicate table names": (("[conditions.projected]", "[conditions.paper]"), "is not valid TOML"),
    "no parts": (("[[parts]]", "[[nothing]]"), "nothing: unknown key"),
    "missing key": (('title = "Two learners"', ""), "title: is required but missing"),
    "not TOML": (("[design]", "[design"), "is not valid TOML"),
}


@pytest.mark.parametrize("case", sorted(CATALOGUE))
def test_a_bad_study_file_is_one_line_naming_the_key_and_exit_2(tmp_path, capsys, case: str) -> None:
    (old, new), expected = CATALOGUE[case]
    assert VALID.count(old) >= 1, "the catalogue's change must apply to the valid file"
    path = _write(tmp_path, VALID.replace(old, new, 1))
    code, out, err = _run(capsys, "check-study", path, "--json")
    lines = err.strip().splitlines()
    assert code == 2 and out == "" and len(lines) == 1, err
    assert lines[0].startswith(f"prefteach: error: study file {path}: ") and expected in lines[0], lines[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["study.toml"]  # nothing written beside it


def test_the_valid_file_of_the_catalogue_is_valid(tmp_path, capsys) -> None:
    assert main(["check-study", _write(tmp_path, VALID)]) == 0


def test_a_missing_file_and_a_bad_count_are_one_line_each(tmp_path, capsys) -> None:
    code, _, err = _run(capsys, "check-study", str(tmp_path / "none.toml"))
    assert code == 2 and "does not exist" in err
    code, _, err = _run(capsys, "check-study", _write(tmp_path, VALID), "--participants", "0")
    assert code == 2 and "--participants needs at least 1, got 0" in err


@pytest.mark.parametrize("name", ["paper", "within-learners", "between-example"])
def test_every_shipped_study_is_valid(capsys, name: str) -> None:
    assert main(["check-study", str(ROOT / "studies" / f"{name}.toml"), "--json"]) == 0
    people = json.loads(capsys.readouterr().out)["participants"]
    assert len(people) == 6 and all(p["steps"][-1]["id"] == "done" for p in people)


def test_the_between_example_alternates_its_conditions_over_the_roster(capsys) -> None:
    assert main(["check-study", str(ROOT / "studies" / "between-example.toml"), "--json"]) == 0
    people = json.loads(capsys.readouterr().out)["participants"]
    assert [p["conditions"] for p in people] == [["path-only"], ["path-and-speed"]] * 3
    assert "scenario-1-velocity" not in [s["id"] for s in people[0]["steps"]]


@pytest.mark.parametrize("study", ["bad", "within-learners"])
def test_serve_refuses_a_bad_or_unservable_study_before_the_database_opens(tmp_path, capsys, study: str) -> None:
    path = (
        _write(tmp_path, VALID.replace("scale = 5", "scale = 1"))
        if study == "bad"
        else str(ROOT / "studies" / f"{study}.toml")
    )
    db = tmp_path / "s.sqlite"
    code, out, err = _run(capsys, "serve", "--study", path, "--db", str(db), "--port", "0")
    assert code == 2 and len(err.strip().splitlines()) == 1 and not db.exists(), err
    assert ("items.liked.scale" if study == "bad" else "cannot show parts[1] (kind 'instructions') yet") in err


def test_serve_accepts_the_paper_study_by_default_and_by_path() -> None:
    from app.cli.commands.serve import _check_study

    _check_study(None)  # refusing raises CommandError
    _check_study(str(ROOT / "studies" / "paper.toml"))


SERVED = """
title = "t"
[scenes.scenario-1]
builtin = "scenario-1"
[conditions.a]
[conditions.b]
[design]
kind = "within"
[items.liked]
statement = "I liked it"
[[parts]]
kind = "teaching"
id = "{condition}-{mode}"
group = "e"
scenes = ["scenario-1"]
[[parts]]
kind = "generalisation"
id = "{condition}-review"
group = "e"
scenes = ["scenario-1"]
items = ["liked"]
"""


@pytest.mark.parametrize(
    ("change", "refusal"),
    [
        ((), None),
        (('[scenes.scenario-1]\nbuiltin = "scenario-1"', "[scenes.scenario-1]\nstart = [0.45, 0.45, 0.1]\n"
          "goal = [0.5, -0.4, 0.15]\nobstacle = { center = [0.55, 0.0, 0.1], radius = 0.1 }"),
         "scenes.scenario-1: the web app shows only the built-in scenarios"),
        (('statement = "I liked it"', 'statement = "I liked it"\nscale = 5'), "items.liked.scale"),
        (("[conditions.b]", '[conditions.b]\nfeatures = "paper"'), "conditions.b.features"),
        (('kind = "generalisation"\nid = "{condition}-review"\ngroup = "e"\nscenes = ["scenario-1"]\nitems = ["liked"]',
          'kind = "sus"\nid = "{condition}-sus"'), "cannot show parts[1] (kind 'sus')"),
    ],
)  # fmt: skip
def test_serve_runs_a_study_of_the_kinds_the_web_shows_and_names_what_it_cannot(tmp_path, change, refusal) -> None:
    from app.cli.commands.serve import _check_study
    from app.cli.exceptions import CommandError

    text = SERVED.replace(*change) if change else SERVED
    path = _write(tmp_path, text)
    if refusal is None:
        assert _check_study(path) == (path, text)
        return
    with pytest.raises(CommandError, match=re.escape(refusal)):
        _check_study(path)
