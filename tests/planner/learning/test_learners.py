"""The two learners: the paper's rule kept exact and selectable, the projected rule's pieces one by one.

Projection (the nearest feasible plan to a demonstration), the residual counted once, the side held
by a margin, the safeguarded step, the learner choice and its errors. Each check is on real plans in
the study scenarios; none depends on timing.
"""

import numpy as np
import pytest

from planner import (
    InvalidInputError,
    Trajectory,
    Weights,
    coactive_update,
    feature_counts,
    learn,
    load_scenario,
    metrics,
    plan,
)
from planner import validate_demonstration as validate
from planner._ops import NumpyOps
from planner.learning.incremental import LEARNERS
from planner.learning.projection import attainable_counts, project_demonstration
from planner.learning.update_rules import SIDE_MARGIN, hold_side, projected_update
from planner.model.path_model import sample_path
from planner.model.scene import numeric_scene
from planner.optimise.plan_memory import remembered_plan
from planner.optimise.velocity_optimizer import LIMITS
from planner.reward.metrics import distance_error, obstacle_side
from planner.reward.objective import FEASIBILITY_TOL, feasible_samples
from planner.synthetic.demonstrators import PEOPLE

CTX = load_scenario("scenario-1")


def _demo(name, seed=0, ctx=CTX):
    return validate(ctx, PEOPLE[name].demonstrate(ctx, np.random.default_rng(seed)))


def _feasible(ctx, x):
    points = (x[None, :, 0], x[None, :, 1], x[None, :, 2])
    return bool(feasible_samples(NumpyOps, numeric_scene(ctx), points, FEASIBILITY_TOL)[0])


@pytest.mark.parametrize("name", ["tight-close-low", "high-far-wide"])
def test_the_projection_is_a_feasible_plan_path_nearer_the_demonstration_than_the_plan(name):
    demo = _demo(name)
    fit = project_demonstration(CTX, demo)
    assert _feasible(CTX, sample_path(CTX, fit.waypoints[0]))
    assert distance_error(CTX, fit.trajectory, demo) < distance_error(CTX, plan(CTX).trajectory, demo)
    assert obstacle_side(CTX, fit.trajectory) == PEOPLE[name].side
    assert np.array_equal(fit.trajectory.t, demo.t)  # timed by the person's clock


def test_a_plan_the_robot_can_fly_projects_onto_itself():
    flown = plan(load_scenario("scenario-2"), learn(CTX, _demo("tight-far-mid"))).trajectory
    fit = project_demonstration(load_scenario("scenario-2"), validate(load_scenario("scenario-2"), flown))
    assert fit.residual_m < 0.005


def test_people_the_robot_cannot_follow_leave_a_residual_the_paper_rule_keeps_adding():
    demo = _demo("tight-close-mid")
    fit = project_demonstration(CTX, demo)
    assert fit.residual_m > 0.01  # minimum-jerk strokes, tighter than the hand allows: not a plan
    h, star = feature_counts(CTX, demo), attainable_counts(CTX, demo, "rbf")
    u = Weights.from_dict(h).path - Weights.from_dict(star).path
    paper, projected = Weights(), Weights()
    for _ in range(4):  # the robot already flies the projection: only the residual is left
        paper = coactive_update(paper, h, star)
        projected = projected_update(projected, h, star, star)
    assert np.allclose(paper.path, 4 * u) and np.allclose(projected.path, u)


def test_the_first_projected_step_from_untrained_weights_is_the_papers():
    demo = _demo("high-close-wide")
    h, star, r = (
        feature_counts(CTX, demo),
        attainable_counts(CTX, demo, "rbf"),
        feature_counts(CTX, plan(CTX).trajectory),
    )
    assert np.allclose(projected_update(Weights(), h, star, r).path, coactive_update(Weights(), h, r).path)


def test_attainable_speeds_are_clipped_to_what_a_plan_may_fly():
    demo = _demo("tight-far-mid")
    fast = Trajectory(t=demo.t / 20.0, x=demo.x)  # twenty times the person's speed: far beyond v_max
    shown, flown = feature_counts(CTX, fast)["velocity"]["far"], attainable_counts(CTX, fast, "rbf")["velocity"]["far"]
    assert max(shown) < 0.01  # every speed RBF (centres ≤ 0.45 m/s) is silent at ≈ 3 m/s
    assert flown[-1] > 0.2 and LIMITS.v_max == 0.5  # clipped to 0.5 m/s: the 0.45 m/s RBF answers


@pytest.mark.parametrize("side, sign", [("close", 1.0), ("far", -1.0)])
def test_the_demonstrated_side_is_held_by_the_margin_and_never_weakened(side, sign):
    held = hold_side(Weights(), side).to_dict()["path"]["passing_side"]
    assert held == sign * SIDE_MARGIN
    strong = Weights.from_dict(
        {**Weights().to_dict(), "path": {**Weights().to_dict()["path"], "passing_side": sign * 3}}
    )
    assert hold_side(strong, side).to_dict()["path"]["passing_side"] == sign * 3
    with pytest.raises(InvalidInputError, match="side"):
        hold_side(Weights(), "over")


@pytest.mark.parametrize("name", ["tight-close-low", "high-close-wide"])
def test_a_projected_correction_never_moves_the_plan_away_from_the_demonstration(name):
    rng = np.random.default_rng(5)
    w = Weights()
    for _ in range(3):
        demo = validate(CTX, PEOPLE[name].demonstrate(CTX, rng))
        before = distance_error(CTX, plan(CTX, w).trajectory, demo)
        w = learn(CTX, demo, w)
        assert distance_error(CTX, plan(CTX, w).trajectory, demo) <= before + 1e-3  # timing resampling only


def test_the_paper_learner_is_the_papers_update_rule_and_selectable():
    raw = PEOPLE["tight-close-low"].demonstrate(CTX, np.random.default_rng(0))
    start = Weights(path=np.full(Weights().path.size, 0.05))
    h, r = feature_counts(CTX, validate(CTX, raw)), feature_counts(CTX, plan(CTX, start).trajectory)
    got = learn(CTX, raw, start, learner="paper", alpha=0.5)
    assert np.allclose(got.path, coactive_update(start, h, r, alpha=0.5).path)
    assert got.to_dict().keys() == learn(CTX, raw).to_dict().keys()  # one JSON shape for both
    assert set(LEARNERS) == {"projected", "paper", "belief"}


@pytest.mark.parametrize("bad", ["coactive", "", None, 1])
def test_an_unknown_learner_is_refused_naming_the_field(bad):
    with pytest.raises(InvalidInputError) as info:
        learn(CTX, _demo("tight-close-low"), learner=bad)
    assert info.value.field == "learner" and "projected, paper" in str(info.value)


def test_path_and_velocity_parts_stay_separate_for_the_projected_learner():
    demo = _demo("tight-far-mid")
    path, velocity, both = (learn(CTX, demo, part=part) for part in ("path", "velocity", "both"))
    assert not path.velocity.any() and not velocity.path.any()
    assert np.allclose(both.path, path.path) and np.allclose(both.velocity, velocity.velocity)


def test_remembered_plans_are_the_plans():
    w = learn(CTX, _demo("high-far-wide"))
    assert np.allclose(remembered_plan(CTX, w).trajectory.x, plan(CTX, w).trajectory.x)


def test_the_pass_emphasis_puts_the_projection_where_the_person_passes(monkeypatch):
    import planner.learning.projection as projection

    demo = _demo("high-far-wide")
    want = metrics.closest_approach(CTX, demo)["height"]
    emphasised = metrics.closest_approach(CTX, project_demonstration(CTX, demo).trajectory)["height"]
    monkeypatch.setattr(projection, "PASS_EMPHASIS", 0.0)
    plain = metrics.closest_approach(CTX, project_demonstration(CTX, demo).trajectory)["height"]
    assert abs(emphasised - want) < abs(plain - want) - 0.01  # plain: the spline's bump overshoots a plateau


def test_more_than_one_step_per_demonstration_closes_what_one_paper_sized_step_leaves(monkeypatch):
    import planner.learning.projected_learner as learner

    demo = _demo("tight-far-mid", seed=1)
    full = distance_error(CTX, plan(CTX, learn(CTX, demo)).trajectory, demo)
    monkeypatch.setattr(learner, "INNER_STEPS", 1)
    one = distance_error(CTX, plan(CTX, learn(CTX, demo)).trajectory, demo)
    assert full < one  # never worse (the safeguard), and here better


def test_a_person_who_changes_sides_is_followed_at_once():
    rng = np.random.default_rng(8)
    w = Weights()
    for _ in range(2):
        w = learn(CTX, PEOPLE["tight-close-mid"].demonstrate(CTX, rng), w)
    assert obstacle_side(CTX, plan(CTX, w).trajectory) == "close"
    w = learn(CTX, PEOPLE["high-far-wide"].demonstrate(CTX, rng), w)  # the held margin moves with the side shown
    assert obstacle_side(CTX, plan(CTX, w).trajectory) == "far"
    assert w.to_dict()["path"]["passing_side"] <= -SIDE_MARGIN
