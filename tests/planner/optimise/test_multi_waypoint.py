"""The richer path model with m middle waypoints."""

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from planner import InvalidInputError, Weights, learn, load_scenario, metrics, plan
from planner.model.path_model import KNOT_FLOOR, sample_path_multi
from planner.model.scene import scene_vector
from planner.reward.features import path_size
from planner.reward.objective import casadi_functions_multi, evaluate_multi
from planner.synthetic.demonstrators import PRESETS, mean_demonstration

CTX = load_scenario("scenario-1")


def test_model_is_the_clamped_spline_with_chord_length_knots():
    w = np.array([[0.3, 0.3, 0.2], [0.35, 0.0, 0.3], [0.4, -0.3, 0.3]])
    pts = np.vstack([CTX.start, w, CTX.goal])
    chords = np.linalg.norm(np.diff(pts, axis=0), axis=1) + KNOT_FLOOR
    knots = np.concatenate([[0], np.cumsum(chords)]) / chords.sum()
    ref = CubicSpline(knots, pts, bc_type="clamped")(np.linspace(0, 1, 80))
    assert np.allclose(sample_path_multi(CTX, w), ref, atol=1e-10)


def test_multi_gradient_matches_finite_differences():
    w = Weights(path=np.random.default_rng(4).normal(0, 1, path_size("rbf")))
    f, _ = casadi_functions_multi("rbf", 2)
    p = np.array([0.4, 0.3, 0.25, 0.5, -0.3, 0.3])
    value, grad = f(p, scene_vector(CTX), w.path)
    assert float(value) == pytest.approx(evaluate_multi(CTX, w, p.reshape(2, 3))[0], abs=1e-12)
    fd = [
        (evaluate_multi(CTX, w, (p + e).reshape(2, 3))[0] - evaluate_multi(CTX, w, (p - e).reshape(2, 3))[0]) / 2e-6
        for e in np.eye(6) * 1e-6
    ]
    assert np.allclose(np.asarray(grad).ravel(), fd, rtol=1e-5, atol=1e-6)


@pytest.mark.slow  # plans two waypoints in every scenario: half a minute on 2 cores
def test_two_waypoint_plans_are_feasible_and_keep_the_preference():
    person = PRESETS["far-high"]
    rng = np.random.default_rng(0)
    w = learn(CTX, mean_demonstration(person.ground_truth(CTX, 4, rng)), n_waypoints=2)
    for name in ("scenario-2", "scenario-3"):
        ctx = load_scenario(name)
        p = plan(ctx, w, n_waypoints=2)
        assert p.waypoints.shape == (4, 3)
        dense = sample_path_multi(ctx, p.waypoints[1:-1], 3000)
        assert np.min(np.linalg.norm(dense - ctx.obstacle_center, axis=1)) > ctx.obstacle_radius
        gt = mean_demonstration(person.ground_truth(ctx, 4, rng))
        assert metrics.obstacle_side(ctx, p.trajectory) == "far"
        assert metrics.distance_error(ctx, p.trajectory, gt) <= 0.12


@pytest.mark.parametrize("m", [0, 7, 1.5, True])
def test_bad_waypoint_counts_are_named(m):
    with pytest.raises(InvalidInputError) as info:
        plan(CTX, n_waypoints=m)
    assert info.value.field == "n_waypoints"
