"""Analytic feature values, normalisation, and the weights' JSON contract."""

import math

import numpy as np
import pytest

from planner import (
    FeatureParams,
    InvalidWeightsError,
    Trajectory,
    Weights,
    feature_counts,
    load_scenario,
    path_features,
)
from planner.reward.features import path_layout, path_size, segments, speed_rbf, velocity_features

CTX = load_scenario("scenario-2")  # obstacle centre (0.55, 0.15, 0.12), r = 0.12
P = FeatureParams()


def _point(dx=0.0, dy=0.0, z=0.12):
    return np.array([[0.55 + dx, 0.15 + dy, z]])


def test_paper_features_have_their_analytic_values():
    n = np.array([0.72, 0.17]) / np.hypot(0.72, 0.17)  # start→goal of scenario 2 is (0.17, −0.72)
    phi = path_features(CTX, _point(*(0.2 * n), z=0.3), "paper")[0]
    d = math.hypot(0.2, 0.18)
    assert phi[0] == pytest.approx(1 / (1 + math.exp(-P.height_slope * (0.3 - P.height_center))))
    assert phi[1] == pytest.approx(math.exp(-P.distance_shape * d * d))
    assert phi[2] == pytest.approx(2 / (1 + math.exp(P.side_shape * 0.2)) - 1)  # far side: negative
    assert phi[2] < 0
    close = path_features(CTX, _point(*(-0.2 * n), z=0.3), "paper")[0]
    assert close[2] == pytest.approx(-phi[2])  # symmetric about the plane


def test_rbf_features_peak_at_their_centres():
    phi = path_features(CTX, _point(dx=0.0, dy=0.2, z=0.25), "rbf")[0]
    layout = dict(path_layout("rbf"))
    heights = phi[3 : 3 + layout["height_rbf"]]
    clear = phi[3 + layout["height_rbf"] : -1]
    assert P.height_centers[int(np.argmax(heights))] == pytest.approx(0.25)
    q = math.hypot(0.2, 0.13) - 0.12
    assert clear.max() == pytest.approx(
        max(math.exp(-(((q - c) / P.clearance_width) ** 2)) for c in P.clearance_centers)
    )
    assert path_size("rbf") == 3 + len(P.height_centers) + len(P.clearance_centers) + 1


def test_counts_are_arc_length_means_independent_of_sampling():
    x_sparse = np.linspace(CTX.start, CTX.goal, 20)
    # the same line, sampled densely in its first half: an unweighted mean would shift
    u = np.concatenate([np.linspace(0, 0.5, 200, endpoint=False), np.linspace(0.5, 1, 20)])
    x_dense = CTX.start + u[:, None] * (CTX.goal - CTX.start)
    a = feature_counts(CTX, Trajectory(t=np.arange(20.0), x=x_sparse))["path"]
    b = feature_counts(CTX, Trajectory(t=np.arange(220.0), x=x_dense))["path"]
    assert a["height"] == pytest.approx(b["height"], abs=1e-3)
    assert np.allclose(a["height_rbf"], b["height_rbf"], atol=2e-3)
    assert 0 <= a["obstacle_distance"] <= 1 and -1 <= a["obstacle_side"] <= 1


def test_velocity_features_bins_and_imputation():
    speeds = np.array([0.1, 0.1, 0.3, 0.3])
    phi = velocity_features(speeds, np.array([True, True, False, False]))
    assert int(np.argmax(phi[0])) == 1 and int(np.argmax(phi[1])) == 5  # centres 0.05 + 0.05 j
    only_far = velocity_features(speeds, np.zeros(4, bool))
    assert np.allclose(only_far[0], speed_rbf(speeds).mean(axis=0))  # empty bin: mean over all segments


def test_segment_speeds_follow_the_timing():
    x = np.linspace(CTX.start, CTX.goal, 161)
    t = np.concatenate([np.linspace(0, 4, 81), np.linspace(4, 6, 81)[1:]])  # second half twice as fast
    speeds, near = segments(CTX, Trajectory(t=t, x=x))
    half = CTX.start_goal_distance / 2
    assert speeds[:8] == pytest.approx(half / 4, rel=1e-6) and speeds[8:] == pytest.approx(half / 2, rel=1e-6)
    assert near.dtype == bool and near.shape == (16,)


def test_weights_round_trip_and_inference():
    w = Weights(path=np.arange(path_size("rbf")) / 10.0, velocity=np.ones((2, 9)))
    assert Weights.from_dict(w.to_dict()).to_dict() == w.to_dict()
    paper = {
        "path": {"height": 1, "obstacle_distance": -2, "obstacle_side": 0.5},
        "velocity": {"near": [0] * 9, "far": [1] * 9},
    }
    assert Weights.from_dict(paper).feature_set == "paper"
    assert Weights().feature_set == "rbf" and not Weights().path.any()


@pytest.mark.parametrize(
    "doc, field",
    [
        (
            {"path": {"height": 1, "obstacle_distance": 0}, "velocity": {"near": [0] * 9, "far": [0] * 9}},
            "path.obstacle_side",
        ),
        (
            {
                "path": {"height": 1, "obstacle_distance": 0, "obstacle_side": 0, "tilt": 1},
                "velocity": {"near": [0] * 9, "far": [0] * 9},
            },
            "path.tilt",
        ),
        (
            {
                "path": {"height": "x", "obstacle_distance": 0, "obstacle_side": 0},
                "velocity": {"near": [0] * 9, "far": [0] * 9},
            },
            "path.height",
        ),
        (
            {
                "path": {"height": 1, "obstacle_distance": 0, "obstacle_side": 0},
                "velocity": {"near": [0] * 8, "far": [0] * 9},
            },
            "velocity.near",
        ),
        (
            {
                "path": {"height": 1, "obstacle_distance": 0, "obstacle_side": 0},
                "velocity": {"near": [0] * 9, "far": [float("nan")] * 9},
            },
            "velocity.far",
        ),
        (
            {
                "path": {"height": 1, "obstacle_distance": 0, "obstacle_side": 0},
                "velocity": {"near": [0] * 9, "far": [0] * 9},
                "x": 1,
            },
            "x",
        ),
        ({"feature_set": "fancy", "path": {}, "velocity": {}}, "feature_set"),
        (
            {
                "feature_set": "rbf",
                "path": {
                    "height": 1,
                    "obstacle_distance": 0,
                    "obstacle_side": 0,
                    "height_rbf": [0] * 3,
                    "clearance_rbf": [0] * 13,
                    "passing_side": 0,
                },
                "velocity": {"near": [0] * 9, "far": [0] * 9},
            },
            "path.height_rbf",
        ),
    ],
)
def test_bad_weights_name_the_field(doc, field):
    with pytest.raises(InvalidWeightsError) as info:
        Weights.from_dict(doc)
    assert info.value.field == field


def test_passing_side_counts_the_side_where_the_path_passes():
    from planner.synthetic.demonstrators import PRESETS, mean_demonstration

    ctx = load_scenario("scenario-1")  # start and goal lie on the close side of the obstacle's plane
    rng = np.random.default_rng(0)
    close, far = (mean_demonstration(PRESETS[k].ground_truth(ctx, 2, rng)) for k in ("close-low", "far-low-near"))
    a, b = (feature_counts(ctx, tr)["path"] for tr in (close, far))
    assert a["passing_side"] > 0.95 and b["passing_side"] < -0.95  # decisive at the pass
    assert abs(b["obstacle_side"] - a["obstacle_side"]) < 0.6 * abs(b["passing_side"] - a["passing_side"])


@pytest.mark.parametrize("obstacle", [[1e6, 0.0, 0.1], [0.5, 0.2, -10.0]], ids=["1e6-m-away", "10-m-below"])
def test_a_far_obstacle_gives_finite_features_and_plans(obstacle):
    import planner

    far = load_scenario("scenario-1").replace(obstacle_center=np.array(obstacle))
    counts = feature_counts(far, planner.plan(far, Weights()).trajectory)
    flat = [v for part in counts.values() for value in part.values() for v in np.ravel(value)]
    assert np.all(np.isfinite(flat)), counts  # the side at the pass was 0/0 when every weight underflowed
    assert -1.0 <= counts["path"]["passing_side"] <= 1.0
