"""plan(): collision-free, global, smooth and timed; the velocity optimiser; the learner's update."""

import json

import numpy as np
import pytest

from planner import (
    Context,
    OptimizationError,
    SearchRegion,
    VelocityLimits,
    Weights,
    coactive_update,
    feature_counts,
    learn,
    load_scenario,
    metrics,
    optimize_velocity,
    plan,
    validate_demonstration,
)
from planner.model.path_model import sample_path
from planner.model.reach import GRIPPER_DOWN_REACH, REFUSAL_BAND
from planner.model.tool import TOOL
from planner.optimise.path_optimizer import optimize_path
from planner.optimise.region import DEFAULT_REGION
from planner.optimise.velocity_optimizer import ramp_caps
from planner.reward.features import path_size
from planner.reward.objective import evaluate_candidates
from planner.synthetic.demonstrators import PRESETS, Demonstrator, mean_demonstration

SCENARIOS = [load_scenario(f"scenario-{i}") for i in (1, 2, 3)]


@pytest.mark.parametrize("ctx", SCENARIOS, ids=lambda c: c.name)
def test_untrained_plan_is_timed_smooth_at_rest_and_collision_free(ctx):
    p = plan(ctx)
    tr = p.trajectory
    assert tr.x.shape == (80, 3) and np.allclose(tr.v[[0, -1]], 0)
    assert np.allclose(tr.x[0], ctx.start) and np.allclose(tr.x[-1], ctx.goal, atol=1e-6)
    fd = np.gradient(tr.x, tr.t, axis=0)
    assert np.max(np.abs(fd[2:-2] - tr.v[2:-2])) < 0.02  # v is the derivative of x
    dense = sample_path(ctx, p.waypoints[1], 2000)
    assert np.min(np.linalg.norm(dense - ctx.obstacle_center, axis=1)) > ctx.obstacle_radius
    assert dense[:, 2].min() >= ctx.table_height
    lim = VelocityLimits()
    assert np.all((p.segment_speeds >= lim.v_min) & (p.segment_speeds <= lim.v_max))
    caps = ramp_caps(16, tr.length / 16, lim)
    assert p.segment_speeds == pytest.approx(np.minimum(lim.robot_speed, caps), abs=0.01)  # the robot's own default
    accel = np.linalg.norm(np.gradient(tr.v, tr.t, axis=0), axis=1)
    assert accel.max() < 1.5 * lim.max_acceleration  # gentle start and stop
    assert set(p.timings) == {"path", "velocity"}
    doc = json.loads(json.dumps(p.to_dict()))
    assert {"trajectory", "waypoints", "timings"} <= set(doc) and len(doc["trajectory"]["t"]) == 80


def test_global_search_finds_an_attraction_outside_the_features_reach():
    # the straight line passes 45 cm from the obstacle centre, where ∂φ_d is ≈ 0
    ctx = Context.from_dict(
        {
            "start": [0.3, 0.4, 0.1],
            "goal": [0.3, -0.4, 0.1],
            "obstacle": {"center": [0.75, 0.0, 0.12], "radius": 0.1},
            "table_height": 0.0,
            "robot_base": [0, 0, 0],
        }
    )
    before = metrics.closest_approach(ctx, plan(ctx, Weights("paper")).trajectory)["clearance"]
    attract = Weights("paper", path=[0.0, 4.0, 0.0])
    after = metrics.closest_approach(ctx, plan(ctx, attract).trajectory)["clearance"]
    assert before > 0.3 and after < 0.1


def test_global_search_finds_an_optimum_in_a_corridor_narrower_than_its_grid():
    # Close side of a bag 28 cm from the base: between the bag and the gripper-down reach's inner
    # limit lies a corridor no 9 cm screening point falls in; the optimiser once settled 6 % below
    # the 2 cm grid's best there, swinging 29 cm wide instead of passing close as taught.
    train = Context.from_dict(
        {
            "start": [0.45, 0.5, 0.1],
            "goal": [0.45, -0.56, 0.32],
            "obstacle": {"center": [0.4, -0.02, 0.12], "radius": 0.12},
            "table_height": 0.0,
            "robot_base": [0, 0, 0],
        }
    )
    ctx = train.replace(start=np.array([0.40, 0.62, 0.28]))
    taught = Demonstrator(side="close", height_m=0.20, clearance_m=0.04, speed_near=0.07, speed_far=0.22, noise_m=0.002)
    demo = validate_demonstration(train, taught.demonstrate(train, np.random.default_rng([0, 7919])))
    weights = learn(train, demo, Weights(), part="both")
    solution = optimize_path(ctx, weights)
    grid = DEFAULT_REGION.grid(ctx.table_height, ctx.robot_base, 0.02)
    exact, feasible = zip(
        *(evaluate_candidates(ctx, weights, chunk) for chunk in np.array_split(grid, 30)), strict=True
    )
    best = np.max(np.where(np.concatenate(feasible), np.concatenate(exact), -np.inf))
    assert solution.value >= best - 0.005 * abs(best)
    assert metrics.closest_approach(ctx, plan(ctx, weights).trajectory)["clearance"] < 0.08


def test_a_corridor_seed_may_violate_by_a_whole_grid_step():
    # Low and close past a bag 11 cm across: the grid points nearest the corridor violate the tool
    # constraint by 2–4 cm, more than half the 9 cm step; seeding only within half a step missed it by 13 %.
    train = Context.from_dict(
        {
            "start": [0.45, 0.5, 0.1],
            "goal": [0.45, -0.56, 0.32],
            "obstacle": {"center": [0.4, -0.02, 0.12], "radius": 0.12},
            "table_height": 0.0,
            "robot_base": [0, 0, 0],
        }
    )
    ctx = Context.from_dict(
        {
            "start": [0.357, 0.545, 0.127],
            "goal": [0.544, -0.261, 0.171],
            "obstacle": {"center": [0.4302, 0.0141, 0.1263], "radius": 0.1091},
            "table_height": 0.0,
            "robot_base": [0, 0, 0],
        }
    )
    weights = learn(train, PRESETS["close-low"].demonstrate(train, np.random.default_rng(1)), Weights())
    grid = DEFAULT_REGION.grid(ctx.table_height, ctx.robot_base, 0.025)
    exact, feasible = zip(
        *(evaluate_candidates(ctx, weights, chunk) for chunk in np.array_split(grid, 20)), strict=True
    )
    best = np.max(np.where(np.concatenate(feasible), np.concatenate(exact), -np.inf))
    assert optimize_path(ctx, weights).value >= best - 0.005 * abs(best)


def test_no_feasible_waypoint_raises_a_clear_error():
    inside = SearchRegion(x=(0.45, 0.55), y=(-0.07, 0.03), z_above_table=0.1, z_max=0.14)
    with pytest.raises(OptimizationError, match="no collision-free"):
        plan(SCENARIOS[0], region=inside)


def test_velocity_optimiser_follows_the_weights_and_the_duration_bound():
    ctx = SCENARIOS[2]
    path = sample_path(ctx, plan(ctx).waypoints[1], 801)
    fast_far = np.zeros((2, 9))
    fast_far[1, 5] = 2.0  # reward 0.30 m/s far from the obstacle
    sol = optimize_velocity(ctx, path, fast_far)
    cruise = ~sol.near & (ramp_caps(16, sol.trajectory.length / 16, VelocityLimits()) > 0.3)
    assert cruise.sum() >= 6 and np.allclose(sol.speeds[cruise], 0.30, atol=0.01)
    crawl = np.zeros((2, 9))
    crawl[:, 0] = 5.0  # reward 0.05 m/s everywhere: ≈ 18 s, too slow for a 10 s bound
    assert optimize_velocity(ctx, path, crawl).trajectory.duration > 15
    slow = optimize_velocity(ctx, path, crawl, VelocityLimits(max_duration=10.0))
    assert 9.0 <= slow.trajectory.duration <= 10.0  # at the bound, to one segment
    path_length = np.linalg.norm(np.diff(path, axis=0), axis=1).sum()
    assert slow.trajectory.length == pytest.approx(path_length, rel=0.01)  # the timing never backtracks


def test_far_side_demonstration_flips_a_close_side_plan():
    ctx = SCENARIOS[1]
    assert metrics.obstacle_side(ctx, plan(ctx).trajectory) == "close"
    demo = mean_demonstration(PRESETS["far-high"].ground_truth(ctx, 2, np.random.default_rng(5)))
    w = learn(ctx, demo)
    assert w.path[2] < 0  # the side weight moved towards the far side (φ_s < 0 there)
    assert metrics.obstacle_side(ctx, plan(ctx, w).trajectory) == "far"
    again = learn(ctx, demo, w)  # a second identical demonstration changes little
    assert np.linalg.norm(again.path - w.path) < np.linalg.norm(w.path)


def test_parts_update_separately():
    ctx = SCENARIOS[0]
    demo = mean_demonstration(PRESETS["slow-near"].ground_truth(ctx, 2, np.random.default_rng(2)))
    path_only = learn(ctx, demo, part="path")
    vel_only = learn(ctx, demo, part="velocity")
    assert not path_only.velocity.any() and path_only.path.any()
    assert not vel_only.path.any() and vel_only.velocity.any()
    both = learn(ctx, demo)
    assert np.allclose(both.path, path_only.path) and np.allclose(both.velocity, vel_only.velocity)


def test_coactive_update_is_the_feature_difference():
    ctx = SCENARIOS[0]
    line = mean_demonstration([PRESETS["close-low"].demonstrate(ctx, np.random.default_rng(0))])
    robot = plan(ctx).trajectory
    h, r = feature_counts(ctx, line), feature_counts(ctx, robot)
    w0 = Weights(path=np.full(path_size("rbf"), 0.1))
    w1 = coactive_update(w0, h, r, alpha=0.5)
    expected = 0.1 + 0.5 * (Weights.from_dict(h).path - Weights.from_dict(r).path)
    assert np.allclose(w1.path, expected)
    with pytest.raises(ValueError, match="alpha"):
        coactive_update(w0, h, r, alpha=2.0)
    with pytest.raises(ValueError, match="part"):
        coactive_update(w0, h, r, part="speed")


def test_random_scenes_and_weights_always_give_a_feasible_plan():
    rng = np.random.default_rng(11)
    checked = 0
    while checked < 12:
        try:
            ctx = Context(
                start=rng.uniform([0.25, -0.6, 0.0], [0.75, 0.6, 0.5]),
                goal=rng.uniform([0.25, -0.6, 0.0], [0.75, 0.6, 0.5]),
                obstacle_center=rng.uniform([0.3, -0.4, 0.0], [0.7, 0.4, 0.3]),
                obstacle_radius=rng.uniform(0.03, 0.2),
            )
        except ValueError:
            continue  # start or goal inside the obstacle
        ends = TOOL.clearance(np.stack([ctx.start, ctx.goal]), ctx.obstacle_center, ctx.obstacle_radius)
        if ends.min() <= 0:
            continue  # the gripper at the start or goal is already in the obstacle (refused: see test_tool)
        if max(GRIPPER_DOWN_REACH.shortfall(end)[0] for end in (ctx.start, ctx.goal)) > REFUSAL_BAND:
            continue  # the arm cannot reach the start or goal (refused: see test_refusal)
        w = Weights(path=rng.normal(0, 2, path_size("rbf")), velocity=rng.normal(0, 1, (2, 9)))
        p = plan(ctx, w)
        dense = sample_path(ctx, p.waypoints[1], 3000)
        assert TOOL.clearance(dense, ctx.obstacle_center, ctx.obstacle_radius).min() > 0  # the whole gripper
        assert dense[:, 2].min() >= ctx.table_height
        assert np.all(np.isfinite(p.trajectory.x)) and np.allclose(p.trajectory.v[[0, -1]], 0)
        checked += 1


def test_a_start_that_grazes_the_obstacle_can_still_leave():
    base = SCENARIOS[1].to_dict()
    c, r = np.array(base["obstacle"]["center"]), base["obstacle"]["radius"]
    offsets = r + np.linspace(0.0, 0.1, 1001)  # TCP distances from the centre, towards the robot
    gaps = TOOL.clearance(c - offsets[:, None] * [1.0, 0.0, 0.0], c, r)
    start = c - offsets[np.argmax(gaps >= 0.003)] * np.array([1.0, 0.0, 0.0])  # the gripper 3 mm from the bag
    ctx = Context.from_dict({**base, "start": start.tolist()})
    dense = sample_path(ctx, plan(ctx).waypoints[1], 3000)
    assert TOOL.clearance(dense, c, r).min() > 0


def test_plan_and_learn_name_bad_arguments():
    from planner import InvalidContextError, InvalidInputError, InvalidWeightsError

    with pytest.raises(InvalidContextError) as info:
        plan("scenario-1")
    assert info.value.field == "context"
    with pytest.raises(InvalidWeightsError) as info:
        plan(SCENARIOS[0], {"path": {}, "velocity": {}, "extra": 1})
    assert info.value.field == "extra"
    assert plan(SCENARIOS[0].to_dict()).trajectory.x.shape == (80, 3)  # a context's JSON is accepted
    with pytest.raises(InvalidInputError) as info:
        learn(SCENARIOS[0], {"t": [0, 1, 2, 3, 4], "x": [[0, 0, 0]] * 5}, alpha=0)
    assert info.value.field == "alpha"
