"""``prefteach learn --belief-out``, ``ask`` and ``tell``: a belief's round trip on the command line, and refusals."""

import json

import numpy as np
import pytest

from app.cli.main import main
from planner import Belief, Question, load_scenario
from planner.synthetic.demonstrators import PRESETS


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("belief")
    ctx = load_scenario("scenario-1")
    demo = PRESETS["slow-near"].demonstrate(ctx, np.random.default_rng(0))
    (tmp / "demo.json").write_text(json.dumps(demo.to_dict()))
    argv = ["learn", "--context", "scenario-1", "--demo", str(tmp / "demo.json"), "--feature-set", "paper"]
    assert main([*argv, "--belief-out", str(tmp / "b.json"), "--out", str(tmp / "w.json")]) == 0
    return tmp, demo


def test_learn_ask_and_tell_hand_a_belief_on(files, capsys):
    tmp, demo = files
    belief = Belief.from_dict(json.loads((tmp / "b.json").read_text()))
    ctx = load_scenario("scenario-1")
    assert belief.to_dict() == Belief.from_demonstration(ctx, demo, feature_set="paper").to_dict()
    capsys.readouterr()
    assert (
        main(["ask", "--context", "scenario-1", "--belief", str(tmp / "b.json"), "--part", "velocity", "--json"]) == 0
    )
    doc = json.loads(capsys.readouterr().out)  # stdout is the JSON alone
    question = Question.from_dict(doc)
    assert question.part == "velocity" and doc == belief.ask(ctx, "velocity").to_dict()
    (tmp / "q.json").write_text(json.dumps(doc))
    argv = ["tell", "--belief", str(tmp / "b.json"), "--question", str(tmp / "q.json"), "--answer", "same"]
    assert main([*argv, "--out", str(tmp / "b2.json")]) == 0
    after = json.loads((tmp / "b2.json").read_text())
    assert after == belief.tell(question, "same").to_dict()


def _refusal(capsys, argv):
    capsys.readouterr()
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("prefteach: error: ")
    return lines[0]


def test_a_malformed_belief_question_or_answer_is_one_line_and_exit_2(files, capsys):
    tmp, _ = files
    bad = json.loads((tmp / "b.json").read_text())
    bad["path"]["samples"] = [[1.0, 0.0]]
    (tmp / "bad.json").write_text(json.dumps(bad))
    (tmp / "q.json").write_text(json.dumps({"part": "colour"}))
    line = _refusal(capsys, ["ask", "--context", "scenario-1", "--belief", str(tmp / "bad.json")])
    assert "path.samples" in line
    tell = ["tell", "--belief", str(tmp / "b.json"), "--question", str(tmp / "q.json"), "--out", str(tmp / "x.json")]
    assert "context: missing" in _refusal(capsys, [*tell, "--answer", "a"])
    assert main(["ask", "--context", "scenario-1", "--belief", str(tmp / "b.json"), "--out", str(tmp / "q.json")]) == 0
    assert "answer: must be one of a, b, same" in _refusal(capsys, [*tell, "--answer", "maybe"])
    assert not (tmp / "x.json").exists()  # nothing written for a refused answer
