"""replan(): from the arm's moving state to rest at the goal, continuous at the hand-over, within plan()'s limits."""

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from planner import (
    InvalidContextError,
    InvalidInputError,
    UnreachableContextError,
    VelocityLimits,
    Weights,
    learn,
    load_scenario,
    plan,
    replan,
)
from planner._ops import NumpyOps
from planner.model.path_model import sample_path, sample_path_multi, time_fraction
from planner.model.reach import GRIPPER_DOWN_REACH
from planner.model.scene import numeric_scene
from planner.model.tool import TOOL
from planner.reward.objective import evaluate_candidates
from planner.synthetic.demonstrators import PRESETS

LIMITS = VelocityLimits()
SCENARIOS = [load_scenario(f"scenario-{i}") for i in (1, 2, 3)]


@pytest.fixture(scope="module")
def weight_sets():
    c1 = SCENARIOS[0]
    taught = learn(c1, PRESETS["far-low-near"].demonstrate(c1, np.random.default_rng(0)))
    return {"untrained": Weights(), "far-low-near": taught}


def states(trajectory, context):
    """Mid-motion states of a real plan: three phases, the point nearest the obstacle, at ½×, 1× and 2.5× its speed."""
    d = np.linalg.norm(trajectory.x - context.obstacle_center, axis=1)
    for k in (15, 40, 65, int(np.argmin(d))):
        for factor in (0.5, 1.0, 2.5):
            v = trajectory.v[k] * factor
            speed = np.linalg.norm(v)
            yield k, trajectory.x[k], v * min(1.0, LIMITS.v_max / speed)


def test_start_tangent_spline_is_the_clamped_cubic_spline():
    ctx = SCENARIOS[0].replace(start_velocity=[0.05, 0.1, 0.02])
    w = np.array([0.4, 0.1, 0.3])
    scene = numeric_scene(ctx)
    tau = float(time_fraction(NumpyOps, scene, (w[0], w[1], w[2])))
    m0 = ctx.start_velocity * scene.span / max(np.linalg.norm(ctx.start_velocity), 0.15)
    s = np.linspace(0, 1, 501)
    ref = CubicSpline([0, tau, 1], np.vstack([ctx.start, w, ctx.goal]), bc_type=((1, m0), (1, np.zeros(3))))
    assert np.abs(ref(s) - sample_path(ctx, w, 501)).max() < 1e-12
    pts = np.vstack([ctx.start, w, [0.45, -0.2, 0.3], ctx.goal])
    chords = np.linalg.norm(np.diff(pts, axis=0), axis=1) + 0.01
    knots = np.concatenate([[0], np.cumsum(chords) / chords.sum()])
    ref = CubicSpline(knots, pts, bc_type=((1, m0), (1, np.zeros(3))))
    assert np.abs(ref(s) - sample_path_multi(ctx, pts[1:3], 501)).max() < 1e-12


@pytest.mark.parametrize("ctx", SCENARIOS, ids=lambda c: c.name)
@pytest.mark.parametrize("which", ["untrained", "far-low-near"])
def test_replan_is_continuous_at_the_hand_over_and_keeps_every_limit(ctx, which, weight_sets):
    weights = weight_sets[which]
    before = plan(ctx, weights)
    done = 0
    for k, x0, v0 in states(before.trajectory, ctx):
        if np.linalg.norm(v0) ** 2 / (2 * LIMITS.max_acceleration) > 0.9 * np.linalg.norm(ctx.goal - x0):
            continue  # too fast to stop before the goal: refused, tested below
        after = replan(ctx, weights, x0, v0, warm_start=before)
        tr = after.trajectory
        where = f"{ctx.name} k={k} |v0|={np.linalg.norm(v0):.3f}"
        assert np.linalg.norm(tr.x[0] - x0) <= 1e-3, where
        assert np.linalg.norm(tr.v[0] - v0) <= 0.05, where
        assert np.allclose(tr.x[-1], ctx.goal, atol=1e-6) and np.allclose(tr.v[-1], 0), where
        speed = np.linalg.norm(tr.v, axis=1)
        assert np.all((after.segment_speeds >= LIMITS.v_min - 1e-12) & (after.segment_speeds <= LIMITS.v_max)), where
        assert speed.max() <= LIMITS.v_max * 1.02 and tr.duration <= LIMITS.max_duration, where
        # speeding up or braking from the hand-over speed, and stopping at the goal, near max_acceleration:
        # the cubic time law through the segment means peaks above their mean rate (plan()'s start from rest
        # reaches 1.44 A on this measure; a moving start's fixed slope adds a few per cent)
        tangential = np.einsum("ij,ij->i", np.gradient(tr.v, tr.t, axis=0), tr.v) / np.maximum(speed, 1e-9)
        ramps = np.r_[0:10, 70:80]
        assert np.abs(tangential[ramps]).max() < 1.6 * LIMITS.max_acceleration, where
        moving = ctx.replace(start=x0, start_velocity=v0)
        _, feasible = evaluate_candidates(moving, weights, after.waypoints[1][None, :])
        assert feasible[0], where  # the exact constraints at every sample: obstacle, table, reach
        dense = sample_path(moving, after.waypoints[1], 2000)
        assert TOOL.clearance(dense, ctx.obstacle_center, ctx.obstacle_radius).min() > 0, where
        assert GRIPPER_DOWN_REACH.margin(dense, ctx.robot_base).min() > 0, where
        assert dense[:, 2].min() >= ctx.table_height, where
        done += 1
    assert done >= 9


def test_replan_at_rest_is_plan_from_there():
    ctx = SCENARIOS[1]
    x0 = [0.5, 0.1, 0.3]
    a = replan(ctx, None, x0, [0.0, 0.0, 0.0])
    b = plan(ctx.replace(start=x0))
    assert np.allclose(a.trajectory.x, b.trajectory.x) and np.allclose(a.trajectory.v[0], 0)


def test_start_velocity_round_trips_in_the_context_json():
    ctx = SCENARIOS[0].replace(start_velocity=[0.1, 0.0, 0.0])
    assert type(ctx).from_dict(ctx.to_dict()).start_velocity.tolist() == [0.1, 0.0, 0.0]
    assert "start_velocity" not in SCENARIOS[0].to_dict()  # at rest: the JSON shape unchanged


@pytest.mark.parametrize(
    ("position", "velocity", "error", "field"),
    [
        ([np.nan, 0.1, 0.3], [0.0, 0.1, 0.0], InvalidInputError, "position"),
        ([0.5, 0.1, 0.3], [0.0, np.inf, 0.0], InvalidInputError, "velocity"),
        ([0.5, 0.1], [0.0, 0.1, 0.0], InvalidInputError, "position"),
        ([0.5, 0.1, 0.3], [[0.0, 0.1, 0.0]], InvalidInputError, "velocity"),
        ([0.5, 0.1, 0.3], "fast", InvalidInputError, "velocity"),
        ([3.0, 0.0, 0.2], [0.0, 0.1, 0.0], UnreachableContextError, "start"),
        ([0.5, 0.1, 0.3], [0.0, 0.6, 0.0], InvalidInputError, "velocity"),
        ([0.6, -0.2, 0.12], [0.0, -0.45, 0.0], InvalidInputError, "velocity"),
        ([0.62, -0.22, 0.1], [0.0, 0.1, 0.0], InvalidInputError, "position"),
    ],
    ids=["nan", "inf", "short", "matrix", "text", "out-of-reach", "too-fast", "cannot-stop", "at-goal"],
)
def test_replan_refuses_bad_states_by_name(position, velocity, error, field):
    with pytest.raises(error) as caught:
        replan(SCENARIOS[1], None, position, velocity)
    assert caught.value.field == field and str(caught.value).startswith(field)


def test_replan_refuses_a_position_inside_the_obstacle():
    ctx = SCENARIOS[1]
    with pytest.raises(InvalidContextError, match="inside the obstacle"):
        replan(ctx, None, ctx.obstacle_center, [0.0, 0.1, 0.0])
