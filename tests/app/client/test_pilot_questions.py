"""``prefteach pilot --questions N``: free-play participants answer from their own hidden preferences."""

from __future__ import annotations

import json
import sqlite3

import pytest

from app.cli.main import main
from app.client.pilot_questions import FreePlayAnswers
from app.client.pilot_run import ParticipantRun
from planner import Context
from planner.synthetic import PRESETS


def test_free_play_participants_answer_n_questions_by_their_own_preferences(server, capsys):
    code = main(
        ["pilot", "--url", server.experimenter_url, "--participants", "2", "--questions", "3", "--seed", "4"]
        + ["--speed", "5", "--prefix", "pq", "--json"]
    )
    report = json.loads(capsys.readouterr().out)
    assert code == 0 and report["errors"] == [], report["errors"]
    for person in report["participants"]:
        answers = person["answers"]
        assert len(answers) == 3 and person["stored"]["answers"] == 3
        with sqlite3.connect(server.db_path) as db:
            db.row_factory = sqlite3.Row
            rows = db.execute(
                "SELECT * FROM comparisons WHERE participant = ? ORDER BY id", (person["participant"],)
            ).fetchall()
        assert [(r["id"], r["answer"], r["undone"]) for r in rows] == [
            (a["question_id"], a["answer"], 0) for a in answers
        ]
        # each stored answer is the person's rule on the stored motions: their preset, their seed
        seed = report["participants"].index(person) + 4 * 1000
        driver = FreePlayAnswers(None, PRESETS[person["preset"]], seed, ParticipantRun(person["participant"], ""))  # type: ignore[arg-type]
        context = Context.from_dict(json.loads(rows[0]["context_json"]))
        preferred = driver.preferred(context)
        for k, r in enumerate(rows, start=1):
            question = {"a": json.loads(r["a_json"]), "b": json.loads(r["b_json"])}
            assert driver.answer_for(context, question, k, preferred) == r["answer"]
    assert len({p["preset"] for p in report["participants"]}) == 2
    assert report["timings"]["answer"]["n"] == 6


def test_questions_need_the_experimenter_link_and_a_count_of_zero_or_more(server, capsys):
    for argv, words in (
        (["--url", server.url, "--questions", "2"], "experimenter link"),
        (["--url", server.experimenter_url, "--questions", "-1"], "--questions: must be 0 or more"),
    ):
        with pytest.raises(SystemExit) as info:
            main(["pilot", "--participants", "1", *argv])
        assert info.value.code == 2
        assert words in capsys.readouterr().err.strip().splitlines()[-1]
