"""What a push means: PHI's deformation shape; a push up raises the path; held back, slower; pushed on, faster."""

import numpy as np
import pytest

from planner import InvalidInputError, Weights, load_scenario, plan
from planner.learning.pushes import FORCE_FLOOR, Push, deformation_shape, learn_from_push
from planner.model.path_model import sample_path
from planner.reward.features import segments

SCENARIOS = [load_scenario(f"scenario-{i}") for i in (1, 2)]


@pytest.mark.parametrize("n", [1, 2, 5, 12, 30])
def test_deformation_shape_is_the_smoothest_shape_with_a_given_first_displacement(n):
    # independently: fix h₁ = 1 and minimise the second differences of (0, h₁ … h_n, 0) by least squares
    diff = np.zeros((n + 2, n + 2))
    for j in range(n + 2):
        diff[j, j] = -2.0
        if j:
            diff[j, j - 1] = 1.0
        if j + 1 < n + 2:
            diff[j, j + 1] = 1.0
    cols = diff[:, 1 : n + 1]  # padded zeros at both ends drop out
    rest = np.linalg.lstsq(cols[:, 1:], -cols[:, 0], rcond=None)[0] if n > 1 else np.zeros(0)
    h = np.concatenate([[1.0], rest])
    h *= np.sqrt(n) / np.linalg.norm(h)
    assert deformation_shape(n) == pytest.approx(h, abs=1e-10)
    assert np.linalg.norm(deformation_shape(n)) == pytest.approx(np.sqrt(n))


def test_deformation_shape_of_three_by_hand():
    # R = AᵀA = [[6, −4, 1], [−4, 6, −4], [1, −4, 6]]; R⁻¹e₁ ∝ (2, 2, 1)
    assert deformation_shape(3) == pytest.approx(np.array([2.0, 2.0, 1.0]) * np.sqrt(3) / 3)


@pytest.mark.parametrize("ctx", SCENARIOS, ids=lambda c: c.name)
@pytest.mark.parametrize("learner", ["paper", "projected"])
def test_holding_back_near_the_bag_lowers_the_near_speed_and_pushing_on_raises_it(ctx, learner):
    before = plan(ctx)
    tr = before.trajectory
    k = int(np.argmin(np.linalg.norm(tr.x - ctx.obstacle_center, axis=1))) - 4
    along = tr.v[k] / np.linalg.norm(tr.v[k])

    def near_speed(p):
        speeds, near = segments(ctx, p.trajectory)
        return speeds[near].mean()

    for sign, word in ((-1, "slower"), (1, "faster")):
        lesson = learn_from_push(ctx, Weights(), before, Push(tr.t[k], [sign * 15.0 * along] * 300), learner=learner)
        assert lesson.understood == {"speed_near": word}
        after = near_speed(plan(ctx, lesson.weights))
        assert (after - near_speed(before)) * sign > 0.02
        assert np.array_equal(lesson.weights.path, Weights().path)  # a push along the motion leaves the path


@pytest.mark.parametrize("ctx", SCENARIOS, ids=lambda c: c.name)
@pytest.mark.parametrize("k", [30, 45])
def test_a_push_up_raises_the_path(ctx, k):
    before = plan(ctx)
    tr = before.trajectory
    up = np.array([0.0, 0.0, 20.0])
    up -= (up @ tr.v[k]) / (tr.v[k] @ tr.v[k]) * tr.v[k]  # across the motion only
    lesson = learn_from_push(ctx, Weights(), before, Push(tr.t[k], [up] * 300))
    assert lesson.understood == {"path": "higher"}
    first, last = lesson.segment
    assert np.all(lesson.deformed.x[first:last, 2] > tr.x[first:last, 2])
    after = plan(ctx, lesson.weights)
    mean_z = [sample_path(ctx, p.waypoints[1])[:, 2].mean() for p in (before, after)]
    assert mean_z[1] > mean_z[0] + 0.005


def test_a_resting_hand_teaches_nothing():
    ctx = SCENARIOS[0]
    before = plan(ctx)
    lesson = learn_from_push(ctx, Weights(), before, Push(1.0, [[0.0, 0.0, 0.5 * FORCE_FLOOR]] * 100))
    assert lesson.understood == {} and lesson.deformed is None
    assert not lesson.weights.path.any() and not lesson.weights.velocity.any()


@pytest.mark.parametrize(
    ("make", "field"),
    [
        (lambda: Push(1.0, [[np.nan, 0.0, 1.0]]), "push.force_n"),
        (lambda: Push(1.0, [0.0, 0.0, 1.0]), "push.force_n"),
        (lambda: Push(-1.0, [[0.0, 0.0, 1.0]]), "push.time_s"),
        (lambda: Push(1.0, [[0.0, 0.0, 1.0]], dt_s=0.0), "push.dt_s"),
        (lambda: Push(1.0, np.zeros((0, 3))), "push.force_n"),
    ],
)
def test_bad_pushes_are_refused_by_name(make, field):
    with pytest.raises(InvalidInputError) as caught:
        make()
    assert caught.value.field == field


def test_learn_from_push_refuses_a_late_push_and_an_unknown_learner():
    ctx = SCENARIOS[0]
    before = plan(ctx)
    late = Push(before.trajectory.duration + 1.0, [[0.0, 0.0, 10.0]])
    with pytest.raises(InvalidInputError, match="after the motion ended"):
        learn_from_push(ctx, Weights(), before, late)
    with pytest.raises(InvalidInputError, match="learner"):
        learn_from_push(ctx, Weights(), before, Push(1.0, [[0.0, 0.0, 10.0]]), learner="belief")
