"""CLI round trip: features → learn → plan with the learned weights, JSON in and out."""

import json

import numpy as np
import pytest

from app.cli.main import main
from planner import Weights, load_scenario
from planner.synthetic.demonstrators import PRESETS


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_learn_then_plan_round_trip(tmp_path, capsys):
    ctx = load_scenario("scenario-2")
    ctx_file = tmp_path / "c.json"
    ctx_file.write_text(json.dumps(ctx.to_dict()))
    demo = PRESETS["far-high"].demonstrate(ctx, np.random.default_rng(0))
    (tmp_path / "d.json").write_text(json.dumps(demo.to_dict()))

    untrained = _json(capsys, ["plan", "--context", str(ctx_file), "--json"])
    assert len(untrained["trajectory"]["x"]) == 80 and untrained["metrics"]["side"] == "close"

    counts = _json(
        capsys, ["features", "--context", str(ctx_file), "--traj", str(tmp_path / "d.json"), "--demo", "--json"]
    )
    assert counts["path"]["obstacle_side"] < 0 and len(counts["velocity"]["near"]) == 9

    w_file = tmp_path / "w.json"
    learned = _json(
        capsys,
        ["learn", "--context", str(ctx_file), "--demo", str(tmp_path / "d.json"), "--json", "--out", str(w_file)],
    )
    assert Weights.from_dict(json.loads(w_file.read_text())).to_dict() == learned

    trained = _json(capsys, ["plan", "--context", "scenario-2", "--weights", str(w_file), "--json"])
    assert trained["metrics"]["side"] == "far"
    again = _json(
        capsys,
        ["features", "--context", "scenario-2", "--traj", str(tmp_path / "d.json"), "--feature-set", "paper", "--json"],
    )
    assert set(again["path"]) == {"height", "obstacle_distance", "obstacle_side"}


@pytest.mark.parametrize(
    "argv, words",
    [
        (["learn", "--context", "scenario-1", "--demo", "{demo}"], "t: needs at least 5 samples"),
        (["plan", "--context", "scenario-1", "--weights", "{weights}"], "velocity.near"),
        (["plan", "--context", "{missing}"], "does not exist"),
        (["features", "--context", "scenario-1", "--traj", "{garbage}"], "not valid JSON"),
    ],
)
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, argv, words):
    files = {
        "demo": ({"t": [0, 1], "x": [[0.45, 0.5, 0.1], [0.45, -0.56, 0.32]]}),
        "weights": {
            "path": {"height": 0, "obstacle_distance": 0, "obstacle_side": 0},
            "velocity": {"near": [0], "far": [0] * 9},
        },
    }
    paths = {}
    for key, doc in files.items():
        paths[key] = tmp_path / f"{key}.json"
        paths[key].write_text(json.dumps(doc))
    (tmp_path / "garbage.json").write_text("{not json")
    paths["garbage"] = tmp_path / "garbage.json"
    paths["missing"] = tmp_path / "missing.json"
    with pytest.raises(SystemExit) as info:
        main([a.format(**{k: str(v) for k, v in paths.items()}) for a in argv])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
