"""The gripper-down reach model's maths and its place among the path constraints (planner-only;
tests/robot/test_reach.py ties it to the robot's IK)."""

import numpy as np
import pytest

from planner import Context, Weights, load_scenario, plan
from planner._ops import NumpyOps
from planner.exceptions import UnreachableContextError
from planner.model.path_model import sample_path
from planner.model.reach import GRIPPER_DOWN_REACH, REFUSAL_BAND, ReachModel


def test_the_margin_is_the_nearest_of_the_three_bounds():
    m = ReachModel()
    # wrist 0.24 m above a TCP straight ahead at shoulder height − 0.24: r = ρ = 0.5
    x = np.array([[0.5, 0.0, 0.333 - 0.24], [0.85, 0.0, 0.093], [0.0, 0.05, 0.5], [0.3, 0.0, 0.8]])
    assert m.margin(x) == pytest.approx([0.5 - 0.31, 0.79 - 0.85, 0.05 - 0.12, 0.74 - 0.8], abs=1e-9)
    # a shifted base shifts the model with it
    assert m.margin(x + [0.1, -0.2, 0.05], [0.1, -0.2, 0.05]) == pytest.approx(m.margin(x), abs=1e-12)


def test_bearings_past_joint_sevens_limit_are_excluded():
    # at 0.5 m from the base, 0.2 m up: reachable to 117°, not from there to just past 180° (wrap)
    deg = np.array([60.0, 110.0, 118.0, 150.0, 179.0, 185.0, -170.0, -120.0])
    x = np.stack([0.5 * np.cos(np.radians(deg)), 0.5 * np.sin(np.radians(deg)), np.full(deg.shape, 0.2)], axis=-1)
    assert GRIPPER_DOWN_REACH.contains(x).tolist() == [True, True, False, False, False, False, True, True]


def test_the_smooth_margin_never_claims_more_reach_than_the_exact_one():
    rng = np.random.default_rng(4)
    x = rng.uniform([-0.2, -0.9, 0.0], [0.9, 0.9, 0.8], (4000, 3))
    exact = GRIPPER_DOWN_REACH.margin(x)
    smooth = GRIPPER_DOWN_REACH.smooth_margin(NumpyOps, (x[:, 0], x[:, 1], x[:, 2]))
    assert np.all(smooth <= exact + 1e-12)
    assert np.all(exact - smooth <= np.log(5) / GRIPPER_DOWN_REACH.softness + 1e-12)


@pytest.mark.parametrize("path", [[-3.0, 10.0, 0.0], [-6.0, 0.0, -6.0], [6.0, -4.0, 6.0]])
def test_strong_weights_keep_every_sample_where_the_arm_reaches(path):
    # strong height/side weights pull the path to the edges of the box; without the constraint the
    # last four left the reach by 2–40 cm
    for name in ("scenario-1", "scenario-3"):
        ctx = load_scenario(name)
        p = plan(ctx, Weights("paper", path=np.array(path)))
        dense = sample_path(ctx, p.waypoints[1], 2000)
        assert GRIPPER_DOWN_REACH.margin(dense).min() >= -0.001, name  # < 1 mm between the samples


def test_a_start_outside_the_model_may_still_leave_it():
    # 0.81 m from the shoulder stretched (0.023 m outside the model, inside the refusal band, where
    # the IK may still reach): the path may go no farther out than that
    ctx = Context.from_dict(
        {
            "start": [0.76, 0.29, 0.1],
            "goal": [0.45, -0.4, 0.2],
            "obstacle": {"center": [0.5, 0.0, 0.1], "radius": 0.08},
            "table_height": 0.0,
            "robot_base": [0.0, 0.0, 0.0],
        }
    )
    start_margin = float(GRIPPER_DOWN_REACH.margin(ctx.start[None, :])[0])
    assert -REFUSAL_BAND < start_margin < -0.02
    p = plan(ctx, Weights())
    assert GRIPPER_DOWN_REACH.margin(p.trajectory.x).min() >= start_margin - 0.003
    with pytest.raises(UnreachableContextError, match="start"):  # 4.6 cm out: the IK fails there
        plan(ctx.replace(start=np.array([0.78, 0.3, 0.1])))
