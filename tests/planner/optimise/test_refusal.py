"""A start or goal the arm cannot reach gripper-down is refused by plan and learn, before any
optimisation, in the words the robot uses (planner.model.reach.require_reachable)."""

import json
import subprocess
import sys

import numpy as np
import pytest

from planner import InvalidContextError, PlannerError, Weights, learn, load_scenario, plan
from planner.exceptions import OUT_OF_REACH, UnreachableContextError
from planner.model.reach import GRIPPER_DOWN_REACH, REFUSAL_BAND
from planner.synthetic.demonstrators import PRESETS

TRAIN = load_scenario("scenario-1")
# one point per bound of the reach model, each well beyond the refusal band
OUT_OF_REACH_POINTS = {
    "beyond the stretched arm": [3.0, 0.0, 0.2],
    "too close to the shoulder for the folded arm": [0.2, 0.0, 0.02],
    "too close above the base, beside its column": [0.03, 0.02, 0.5],
    "behind the base, at a bearing joint 7's limit does not allow": [-0.4, 0.3, 0.2],
    "above the highest TCP the arm reaches": [0.3, 0.0, 0.85],
}


@pytest.mark.parametrize("why, point", OUT_OF_REACH_POINTS.items(), ids=lambda v: str(v)[:20])
def test_plan_refuses_a_start_out_of_reach_naming_the_point_and_the_bound(why, point):
    far, bound = GRIPPER_DOWN_REACH.shortfall(point)
    assert bound == why and far > REFUSAL_BAND
    with pytest.raises(UnreachableContextError) as info:
        plan(TRAIN.replace(start=np.array(point)))
    error = info.value
    assert isinstance(error, InvalidContextError) and isinstance(error, PlannerError)
    assert error.field == "start" and error.point == tuple(point)
    text = str(error)
    assert text.startswith(f"start: ({point[0]:.3f}, {point[1]:.3f}, {point[2]:.3f}) m {OUT_OF_REACH} (")
    assert why in text and "\n" not in text


def test_learn_refuses_a_goal_out_of_reach():
    far = TRAIN.replace(goal=np.array([0.45, -1.2, 0.3]))
    demo = PRESETS["close-low"].demonstrate(far, np.random.default_rng(0))  # a person's arm reaches there
    with pytest.raises(UnreachableContextError, match=r"goal: \(0\.450, -1\.200, 0\.300\) m is out of the Panda"):
        learn(far, demo, Weights())


def test_a_start_just_outside_the_model_still_plans_within_the_band():
    # the model keeps 1 cm inside the IK's boundary, whose scatter is ≤ 1.3 cm: a start 1.5 cm out
    # may still be reached by the arm, so it is planned (and the path may leave, see test_reach)
    start = np.array([0.78, 0.3, 0.1])
    start = start * (1 + np.linspace(-0.05, 0.0, 501))[:, None]
    margins = GRIPPER_DOWN_REACH.margin(start)
    inside_band = start[np.argmin(np.abs(margins + 0.015))]
    ctx = TRAIN.replace(start=inside_band)
    assert -REFUSAL_BAND < GRIPPER_DOWN_REACH.margin(ctx.start[None, :])[0] < -0.01
    assert plan(ctx).trajectory.x.shape == (80, 3)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "app.cli.main", *args], capture_output=True, text=True, timeout=300)


@pytest.mark.slow  # starts the CLI in subprocesses
def test_the_cli_plan_and_learn_refuse_with_one_line_and_exit_2(tmp_path):
    context = TRAIN.replace(start=np.array([3.0, 0.0, 0.2]))
    (tmp_path / "c.json").write_text(json.dumps(context.to_dict()))
    demo = PRESETS["far-high"].demonstrate(context, np.random.default_rng(1))
    (tmp_path / "d.json").write_text(json.dumps(demo.to_dict()))
    for args in (
        ["plan", "--context", str(tmp_path / "c.json")],
        ["learn", "--context", str(tmp_path / "c.json"), "--demo", str(tmp_path / "d.json")],
    ):
        proc = _cli(*args)
        assert proc.returncode == 2, (args, proc.stderr)
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and "Traceback" not in proc.stderr
        assert lines[0].startswith(f"prefteach: error: start: (3.000, 0.000, 0.200) m {OUT_OF_REACH} (2.21 m beyond")
        assert proc.stdout == ""
