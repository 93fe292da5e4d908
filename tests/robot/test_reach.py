"""The planner's gripper-down reach model (planner.model.reach) against the robot's own IK, and the plans
it shapes against the robot's execution checks.

The planner cannot import the simulator, so this is where the two meet: where the model says
reachable, the IK reaches the point gripper-down within its tolerance and the joint limits; where
the model says unreachable by more than BAND, the IK fails. Between the two lies the model's 1 cm
safety margin plus the raw boundary's scatter (planner.model.reach's module docstring).
"""

import numpy as np
import pytest

from planner import Weights, learn, load_scenario, plan
from planner.model.reach import GRIPPER_DOWN_REACH
from planner.reward.features import path_size
from planner.synthetic.demonstrators import PRESETS, mean_demonstration
from robot import PandaSim, execute_plan
from robot.ik import PandaIK
from robot.scene import build_scene

BAND = 0.025  # m outside the model beyond which the IK must fail (1 cm margin + ≤ 1.3 cm scatter)
SCENARIOS = [load_scenario(f"scenario-{i}") for i in (1, 2, 3)]

pytestmark = pytest.mark.slow  # executes dozens of learned plans on the simulated arm: minutes on 2 cores


def test_the_model_is_inside_what_the_ik_reaches_and_tight_around_it():
    ctx = SCENARIOS[0]
    scene = build_scene(ctx)
    ik = PandaIK(scene)
    joints = scene.model.dof_jntid[scene.arm_dof]
    low, high = scene.model.jnt_range[joints].T
    rng = np.random.default_rng(7)
    # the search region's x range and beyond it sideways and up; the base column (x < 0.2) is left
    # out: there the IK reaches folded poses the hand could not take beside the column
    points = rng.uniform([0.2, -0.85, 0.0], [0.85, 0.85, 0.75], (300, 3))
    margin = GRIPPER_DOWN_REACH.margin(points, ctx.robot_base)
    inside, far_out = margin >= 0, margin < -BAND
    assert inside.sum() > 80 and far_out.sum() > 80  # both sides are exercised
    for p, m in zip(points, margin, strict=True):
        result = ik.solve(p)
        if m >= 0:
            assert result.reached, (p, m, result.position_error_m)
            assert np.all((result.q >= low) & (result.q <= high)), p
        elif m < -BAND:
            assert not result.reached, (p, m)


def test_beside_and_behind_the_base_the_model_only_admits_what_the_ik_reaches():
    # plans overshooting the waypoint's box end up here; the bearing bound (joint 7's limit) matters
    scene = build_scene(SCENARIOS[0])
    ik = PandaIK(scene)
    points = np.random.default_rng(8).uniform([-0.85, -0.85, 0.0], [0.2, 0.85, 0.75], (400, 3))
    inside = points[GRIPPER_DOWN_REACH.contains(points)]
    assert len(inside) > 100
    assert all(ik.solve(p).reached for p in inside)


def test_the_near_low_point_the_arm_refused_is_outside_the_model():
    # a close, low demonstrator's plan once passed here; the robot's IK cannot put the gripper down there
    point = np.array([[0.289, 0.044, 0.093]])
    assert not GRIPPER_DOWN_REACH.contains(point)[0]
    assert not PandaIK(build_scene(SCENARIOS[0])).solve(point[0]).reached


def _strong(seed):
    rng = np.random.default_rng(seed)
    fs = "rbf" if seed % 2 == 0 else "paper"
    return Weights(fs, path=rng.normal(0.0, 3.0, path_size(fs)), velocity=rng.normal(0.0, 3.0, (2, 9)))


def test_plans_for_random_strong_weights_are_accepted_by_the_arm():
    sims = {}
    for seed in range(30):
        ctx = SCENARIOS[seed % 3]
        p = plan(ctx, _strong(seed))
        # the constraint holds at the optimiser's samples; between them the path bulges < 1 mm out,
        # well inside the model's 1 cm margin
        assert GRIPPER_DOWN_REACH.margin(p.trajectory.x, ctx.robot_base).min() >= -0.001, seed
        sim = sims.setdefault(ctx.name, PandaSim(ctx))
        sim.check_trajectory(p.trajectory)  # raises WorkspaceError / UnreachableTargetError if refused


@pytest.mark.parametrize("feature_set", ["rbf", "paper"])
@pytest.mark.parametrize("name", sorted(PRESETS))
def test_learned_plans_execute_without_refusal_or_contact(name, feature_set):
    rng = np.random.default_rng(0)
    truth = mean_demonstration(PRESETS[name].ground_truth(SCENARIOS[0], 4, rng))
    w = learn(SCENARIOS[0], truth, Weights(feature_set))
    for ctx in SCENARIOS:
        result = execute_plan(ctx, plan(ctx, w).trajectory)
        assert result.contacts == [], (ctx.name, [c.to_dict() for c in result.contacts])
        assert result.rms_error_m <= 0.005, ctx.name
