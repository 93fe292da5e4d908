"""Synthetic people the arm cannot fully follow: minimum-jerk strokes, not the planner's splines.

They must (a) show their preference where they pass the obstacle, (b) ask for what the robot cannot
do (a hand that would be in the bag), and (c) move unlike the planner's model family: irregular
clock, tremor, hesitation, overshoot and a lift steeper than the lowering.
"""

import numpy as np
import pytest

from planner import InvalidInputError, load_scenario, metrics, validate_demonstration
from planner.learning.projection import project_demonstration
from planner.model.reach import GRIPPER_DOWN_REACH
from planner.model.tool import TOOL
from planner.synthetic.demonstrators import PEOPLE, PRESETS, HumanDemonstrator, mean_demonstration
from planner.synthetic.human_motion import hand_position, sensor_clock, submovements, tremor

SCENARIOS = [load_scenario(f"scenario-{i}") for i in (1, 2, 3)]


@pytest.mark.parametrize("ctx", SCENARIOS, ids=lambda c: c.name)
@pytest.mark.parametrize("name", sorted(PEOPLE))
def test_each_person_passes_where_they_like(name, ctx):
    person = PEOPLE[name]
    gt = mean_demonstration(person.ground_truth(ctx, 4, np.random.default_rng(2)))
    close = metrics.closest_approach(ctx, gt)
    assert metrics.obstacle_side(ctx, gt) == person.side
    assert close["height"] == pytest.approx(person.height_m, abs=0.01)
    assert close["clearance"] == pytest.approx(person.clearance_m, abs=0.01)


@pytest.mark.parametrize("name", ["tight-close-low", "tight-close-mid", "tight-far-mid"])
def test_the_tight_people_ask_for_a_hand_inside_the_bag(name):
    ctx = SCENARIOS[0]
    demo = validate_demonstration(ctx, PEOPLE[name].demonstrate(ctx, np.random.default_rng(0)))
    gap = TOOL.clearance(demo.x, ctx.obstacle_center, ctx.obstacle_radius)
    assert gap.min() < 0  # the carried tool would overlap the obstacle: no plan can follow


@pytest.mark.parametrize("ctx", SCENARIOS[1:], ids=lambda c: c.name)
def test_the_high_far_pass_is_at_the_edge_of_the_gripper_down_reach(ctx):
    gt = mean_demonstration(PEOPLE["high-far-wide"].ground_truth(ctx, 2, np.random.default_rng(0)))
    point = np.array([metrics.closest_approach(ctx, gt)["point"]])
    assert abs(GRIPPER_DOWN_REACH.margin(point, ctx.robot_base)[0]) < 0.01  # the stretched arm's limit
    assert GRIPPER_DOWN_REACH.margin(gt.x, ctx.robot_base).min() < 0  # and beyond it on the way


def test_people_move_unlike_the_planners_model_family():
    ctx = SCENARIOS[1]
    rng = np.random.default_rng(3)
    raw = PEOPLE["tight-close-mid"].demonstrate(ctx, rng)
    rate = 1 / np.diff(raw.t)
    assert rate.min() >= 19.9 and rate.max() <= 100.1 and rate.std() > 5
    demo = validate_demonstration(ctx, raw)
    assert project_demonstration(ctx, demo).residual_m > 0.01  # no one-waypoint spline is a person
    speed = np.linalg.norm(demo.v, axis=1)
    inner = speed[10:-10]
    assert inner.min() < 0.6 * np.median(inner)  # the hesitation beside the bag slows the hand
    z = demo.x[:, 2] - ctx.table_height
    rise = np.argmax(z >= 0.9 * z.max())
    fall = len(z) - 1 - np.argmax(z[::-1] >= 0.9 * z.max())
    assert rise < len(z) - 1 - fall  # lifts in a shorter stretch than it lowers


def test_strokes_superpose_to_minimum_jerk_and_the_clock_is_irregular():
    via = np.array([[0.0, 0.0, 0.0], [0.2, 0.0, 0.0]])
    (stroke,) = submovements(via, [0.1], overlap=0.5)
    t = np.linspace(0.0, stroke.duration, 201)
    x = hand_position([stroke], via[0], t)[:, 0]
    v = np.gradient(x, t)
    assert x[-1] == pytest.approx(0.2) and v[0] == pytest.approx(0, abs=1e-3)
    assert v.max() == pytest.approx(1.875 * 0.2 / stroke.duration, rel=1e-3)  # min-jerk peak speed
    rng = np.random.default_rng(0)
    shake = tremor(np.linspace(0, 2, 2001), 0.001, rng)
    assert np.abs(shake).max() <= 0.001 and 8 <= np.abs(np.fft.rfft(shake[:, 0])).argmax() / 2 <= 12
    clock = sensor_clock(3.0, rng)
    assert clock[0] == 0 and clock[-1] == 3.0 and np.all(np.diff(clock) > 0)


def test_bad_people_are_refused_naming_the_field():
    with pytest.raises(InvalidInputError, match="clearance_m"):
        HumanDemonstrator(clearance_m=0.0)
    with pytest.raises(InvalidInputError, match="tremor_m"):
        HumanDemonstrator(tremor_m=-1.0)
    with pytest.raises(InvalidInputError, match="side"):
        HumanDemonstrator(side="over")
    assert "far-high" in PRESETS  # the spline demonstrators stay


@pytest.mark.parametrize("ctx", SCENARIOS, ids=lambda c: c.name)
@pytest.mark.parametrize("name", sorted(PEOPLE))
def test_what_the_arm_cannot_follow_stays_within_the_studys_tolerances(name, ctx):
    # the nearest feasible plan to the person's ground truth: what no learner can improve on
    gt = validate_demonstration(ctx, mean_demonstration(PEOPLE[name].ground_truth(ctx, 4, np.random.default_rng(4))))
    fit = project_demonstration(ctx, gt)
    got, want = metrics.closest_approach(ctx, fit.trajectory), metrics.closest_approach(ctx, gt)
    assert abs(got["height"] - want["height"]) <= 0.04  # the tightest tolerance: 4 cm in the training scene
    assert abs(got["clearance"] - want["clearance"]) <= 0.04
    assert metrics.obstacle_side(ctx, fit.trajectory) == PEOPLE[name].side
