"""Demonstration validation (the bad-input catalogue), preprocessing, demonstrators and metrics."""

import numpy as np
import pytest

from planner import InvalidTrajectoryError, Trajectory, load_scenario, metrics, validate_demonstration
from planner.synthetic.demonstrators import PRESETS, Demonstrator, mean_demonstration

CTX = load_scenario("scenario-3")
LINE = np.linspace(CTX.start, CTX.goal, 50)


def _doc(x=LINE, t=None):
    t = np.linspace(0, 5, len(x)) if t is None else t
    return {"t": np.asarray(t).tolist(), "x": np.asarray(x).tolist()}


@pytest.mark.parametrize(
    "doc, field, words",
    [
        (_doc(LINE[:4]), "t", "at least 5"),
        ({"t": [0, 1, 2, 3, 4, 5], "x": LINE[:6].tolist(), "colour": 1}, "colour", "unknown"),
        ({"t": [0, 1, 2, 3, 4, 5]}, "x", "missing"),
        ({"t": list(range(6)), "x": [[0.3, 0.5]] * 6}, "x", "shape"),
        (_doc(np.where(np.arange(50)[:, None] == 7, np.nan, LINE)), "x", "NaN"),
        (_doc(t=[0, 1, 2, 2, *range(3, 49)]), "t", "increasing"),
        (_doc(t=[0, 1, 2, np.inf, *range(4, 50)]), "t", "NaN"),
        (_doc(np.repeat(CTX.start[None], 50, axis=0)), "x", "does not move"),
        (_doc(LINE + [0, 0, 0.08]), "x", "start"),
        (_doc(np.linspace(CTX.start, CTX.goal + [0.1, 0, 0], 50)), "x", "goal"),
        ("not a trajectory", "demonstration", "expected"),
    ],
)
def test_bad_demonstrations_are_rejected_with_the_field(doc, field, words):
    with pytest.raises(InvalidTrajectoryError) as info:
        validate_demonstration(CTX, doc)
    assert info.value.field == field and words in str(info.value)


def test_preprocessing_filters_noise_and_resamples_in_arc_length():
    rng = np.random.default_rng(0)
    t = np.cumsum(rng.uniform(0.01, 0.05, 200))
    x = CTX.start + (CTX.goal - CTX.start) * ((t - t[0]) / (t[-1] - t[0]))[:, None]
    clean = validate_demonstration(CTX, Trajectory(t=t, x=x + rng.normal(0, 0.003, x.shape)))
    steps = np.linalg.norm(np.diff(clean.x, axis=0), axis=1)
    assert clean.x.shape == (80, 3) and steps.std() / steps.mean() < 0.03  # evenly spaced (up to residual wiggle)
    assert clean.length == pytest.approx(CTX.start_goal_distance, rel=0.03)  # noise did not inflate it
    speed = np.linalg.norm(clean.v[10:-10], axis=1)
    assert speed == pytest.approx(CTX.start_goal_distance / (t[-1] - t[0]), rel=0.15)


def test_demonstrators_are_irregular_noisy_and_honour_their_preferences():
    rng = np.random.default_rng(1)
    d = PRESETS["far-high"]
    demo = d.demonstrate(CTX, rng)
    rate = 1 / np.diff(demo.t)
    assert rate.min() >= 19.9 and rate.max() <= 100.1 and rate.std() > 5
    gt = mean_demonstration(d.ground_truth(CTX, 4, rng))
    close = metrics.closest_approach(CTX, gt)
    assert metrics.obstacle_side(CTX, gt) == "far"
    assert close["height"] == pytest.approx(d.height_m, abs=0.03)
    assert close["clearance"] == pytest.approx(d.clearance_m, abs=0.03)
    slow = mean_demonstration(PRESETS["slow-near"].ground_truth(CTX, 2, rng))
    assert metrics.speed_ratio(CTX, slow) < 0.7
    with pytest.raises(ValueError):
        Demonstrator(side="over")


def test_distance_error_and_closest_approach_by_hand():
    line = Trajectory(t=np.arange(50.0), x=LINE)
    shifted = Trajectory(t=np.arange(50.0), x=LINE + [0, 0, 0.05])
    assert metrics.distance_error(CTX, line, line) == 0
    assert metrics.distance_error(CTX, line, shifted) == pytest.approx(0.05 / CTX.start_goal_distance)
    up = metrics.closest_approach(CTX, shifted)
    assert up["height"] == pytest.approx(0.15, abs=1e-3)
    assert metrics.feature_count_error(CTX, line, line) == {"path": 0.0, "velocity": 0.0}
