"""The spline trajectory model and the exact gradients of the path objective."""

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from planner import Weights, load_scenario, path_objective
from planner._ops import NumpyOps
from planner.model.path_model import TAU_MAX, TAU_MIN, sample_path, time_fraction
from planner.model.scene import NumericScene, scene_vector
from planner.reward.features import path_size
from planner.reward.objective import casadi_functions

CTX = load_scenario("scenario-1")


def test_model_is_the_clamped_cubic_spline_with_the_papers_time_vector():
    p = np.array([0.35, 0.05, 0.3])
    tau = np.linalg.norm(p - CTX.start) / CTX.start_goal_distance
    ref = CubicSpline([0, tau, 1], np.stack([CTX.start, p, CTX.goal]), bc_type="clamped")
    s = np.linspace(0, 1, 80)
    assert np.allclose(sample_path(CTX, p), ref(s), atol=1e-10)
    assert np.allclose(ref(s[[0, -1]], 1), 0)  # at rest at both ends


def test_time_fraction_is_clipped_and_continuous():
    scene = NumericScene((0, 0, 0), (1, 0, 0), (0, 0, 0), 0.1, 0.0, (1.0, 0.0), 1.0)
    r = np.linspace(0, 1.5, 3001)
    tau = time_fraction(NumpyOps, scene, (r, 0 * r, 0 * r))
    assert tau.min() == pytest.approx(TAU_MIN) and tau.max() == pytest.approx(TAU_MAX)
    assert np.max(np.abs(np.diff(tau))) <= np.diff(r)[0] + 1e-12  # never jumps
    assert np.allclose(tau[(r > 0.2) & (r < 0.8)], r[(r > 0.2) & (r < 0.8)])  # the paper's fraction inside


@pytest.mark.parametrize("feature_set", ["rbf", "paper"])
def test_gradient_matches_finite_differences(feature_set):
    rng = np.random.default_rng(3)
    w = Weights(feature_set, path=rng.normal(0, 1, path_size(feature_set)))
    f, g = casadi_functions(feature_set)
    for p in ([0.35, 0.1, 0.3], [0.6, -0.3, 0.15], [0.7, 0.2, 0.5]):
        p = np.array(p)
        value, grad = f(p, scene_vector(CTX), w.path)
        assert float(value) == pytest.approx(path_objective(CTX, w, p), abs=1e-12)
        fd = [(path_objective(CTX, w, p + e) - path_objective(CTX, w, p - e)) / 2e-6 for e in np.eye(3) * 1e-6]
        assert np.allclose(np.asarray(grad).ravel(), fd, rtol=1e-5, atol=1e-6)
        cons, jac = g(p, scene_vector(CTX), w.path)
        e = np.eye(3)[1] * 1e-6
        fd_col = (
            np.asarray(g(p + e, scene_vector(CTX), w.path)[0]) - np.asarray(g(p - e, scene_vector(CTX), w.path)[0])
        ) / 2e-6
        assert np.allclose(np.asarray(jac)[:, 1:2], fd_col, atol=1e-6)


def test_objective_is_finite_everywhere_in_the_search_region():
    from planner.optimise.region import DEFAULT_REGION
    from planner.reward.objective import evaluate_candidates

    grid = DEFAULT_REGION.grid(CTX.table_height, CTX.robot_base, 0.05)
    rng = np.random.default_rng(0)
    for feature_set in ("rbf", "paper"):
        w = Weights(feature_set, path=rng.normal(0, 3, path_size(feature_set)))
        values, _ = evaluate_candidates(CTX, w, grid)
        assert np.all(np.isfinite(values))
