"""``prefteach learn --learner``: the update rule is a choice of its own, beside ``--feature-set``."""

import json

import numpy as np
import pytest

from app.cli.main import main
from planner import Weights, learn, load_scenario
from planner.synthetic.demonstrators import PEOPLE


@pytest.fixture()
def demo_file(tmp_path):
    ctx = load_scenario("scenario-1")
    demo = PEOPLE["tight-close-mid"].demonstrate(ctx, np.random.default_rng(0))
    path = tmp_path / "demo.json"
    path.write_text(json.dumps(demo.to_dict()))
    return path, demo


@pytest.mark.parametrize("learner", ["paper", "projected", None])
def test_each_learner_gives_what_the_planner_gives(capsys, demo_file, learner):
    path, demo = demo_file
    argv = ["learn", "--context", "scenario-1", "--demo", str(path), "--feature-set", "paper", "--json"]
    assert main(argv + (["--learner", learner] if learner else [])) == 0
    got = json.loads(capsys.readouterr().out)
    want = learn(load_scenario("scenario-1"), demo, Weights("paper"), learner=learner or "projected")
    assert got == want.to_dict() and set(got["path"]) == {"height", "obstacle_distance", "obstacle_side"}


def test_an_unknown_learner_is_one_line_naming_the_field(capsys, demo_file):
    with pytest.raises(SystemExit) as info:
        main(["learn", "--context", "scenario-1", "--demo", str(demo_file[0]), "--learner", "perceptron"])
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["prefteach: error: learner: must be one of projected, paper, belief, got 'perceptron'"]
