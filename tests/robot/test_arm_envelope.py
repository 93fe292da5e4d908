"""The planner's forearm and wrist boxes (planner.model.arm.ARM) contain the simulated links, so the two
cannot drift apart; the plan that once grazed the forearm now keeps it clear.

The planner may not import the robot; here its closed-form elbow and wrist are held against MuJoCo's
joints, and its boxes against panda_link5 / panda_link6's collision meshes, on IK poses that it
did not calibrate on (another seed), with the assumption it rests on: joints 3 and 5 stay at zero.
"""

from __future__ import annotations

import mujoco
import numpy as np

from planner import Weights, learn, load_scenario, plan
from planner._ops import NumpyOps
from planner.model.arm import ARM, elbow_and_wrist
from planner.model.reach import GRIPPER_DOWN_REACH
from planner.synthetic.demonstrators import PRESETS, mean_demonstration
from robot import execute_plan
from robot.ik import PandaIK
from robot.model import FINGER_OPENING_M
from robot.scene import build_scene
from tests.robot.helpers import geom_vertices

SCENARIOS = [load_scenario(f"scenario-{i}") for i in (1, 2, 3)]


def _ik_poses(n: int, seed: int):
    scene = build_scene(SCENARIOS[0])
    ik, data = PandaIK(scene), mujoco.MjData(scene.model)
    rng = np.random.default_rng(seed)
    points = rng.uniform([0.2, -0.7, 0.02], [0.8, 0.7, 0.5], (6 * n, 3))
    for x in points[GRIPPER_DOWN_REACH.contains(points)][:n]:
        result = ik.solve(x)
        assert result.reached, x  # the reach model's promise (tests/robot/test_reach.py)
        data.qpos[scene.arm_qpos] = result.q
        data.qpos[scene.finger_qpos] = FINGER_OPENING_M
        mujoco.mj_kinematics(scene.model, data)
        yield scene, data, x, result.q


def test_the_arm_stays_planar_and_the_closed_form_elbow_matches_the_joints():
    for scene, data, x, q in _ik_poses(40, seed=11):
        assert abs(q[2]) < 1e-3 and abs(q[4]) < 1e-3, q  # joints 3 and 5 at zero: the arm is planar
        wrist, elbow = elbow_and_wrist(NumpyOps, tuple(np.array([v]) for v in x))
        assert np.linalg.norm(np.ravel(elbow) - data.xpos[scene.model.body("panda_link4").id]) < 0.002, x
        assert np.linalg.norm(np.ravel(wrist) - data.xpos[scene.model.body("panda_link6").id]) < 0.002, x


def test_the_forearm_and_wrist_meshes_lie_inside_their_boxes():
    for scene, data, x, _ in _ik_poses(40, seed=11):
        m = scene.model
        for link, index in (("panda_link5", 0), ("panda_link6", 1)):
            geoms = [g for g in range(m.ngeom) if m.body(int(m.geom_bodyid[g])).name == link and m.geom_contype[g]]
            v = np.vstack([geom_vertices(m, data, g) for g in geoms])
            # a vertex's distance to the box, computed as the planner does for the obstacle centre
            box, rel = ARM.frames(NumpyOps, tuple(np.full(len(v), c) for c in x), (v[:, 0], v[:, 1], v[:, 2]))[index]
            assert box.distance(NumpyOps, rel).max() <= 1.001e-6, (link, x)  # 0 inside, + safe_norm's 1 µm floor


def test_the_plan_that_grazed_the_forearm_keeps_it_clear():
    # a far, low, close demonstrator taught with the paper's features, planned in scenario 3: its plan
    # passed the far side 5 cm above the table and panda_link5 touched the bag (13–23 µm)
    truth = mean_demonstration(PRESETS["far-low-near"].ground_truth(SCENARIOS[0], 4, np.random.default_rng(3)))
    ctx = SCENARIOS[2]
    tr = plan(ctx, learn(SCENARIOS[0], truth, Weights("paper"))).trajectory
    assert ARM.clearance(tr.x, ctx.obstacle_center, ctx.obstacle_radius).min() > 0.005
    result = execute_plan(ctx, tr)
    assert result.contacts == [], [c.to_dict() for c in result.contacts]
