import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from planner import N_SAMPLES, InvalidInputError, Trajectory, cumulative_arc_length, load_scenario
from planner.baselines.phi import PhiPlanner, _deformation_shape, phi_learn, phi_plan
from planner.baselines.phi_features import human_position, original_features, our_features

CTX = load_scenario("scenario-1")


def _demo(ctx, via_offset, duration=3.0, n=120):
    via = ctx.obstacle_center + np.asarray(via_offset)
    spline = CubicSpline([0.0, 0.5, 1.0], [ctx.start, via, ctx.goal], bc_type="clamped")
    tau = np.linspace(0.0, 1.0, n)
    return Trajectory(t=duration * tau, x=spline(10 * tau**3 - 15 * tau**4 + 6 * tau**5))


def _side(ctx, x):
    """Radial offset (m) of the closest approach from the obstacle centre: < 0 is the close side."""
    i = np.argmin(np.linalg.norm(x - ctx.obstacle_center, axis=1))
    return np.linalg.norm(x[i, :2] - ctx.robot_base[:2]) - np.linalg.norm(ctx.obstacle_center[:2] - ctx.robot_base[:2])


def test_cost_gradient_matches_finite_differences():
    planner = PhiPlanner(original_features())
    theta = np.array([0.7, -1.2, 2.0])
    rng = np.random.default_rng(0)
    x = planner.samples(CTX, planner.initial_guesses(CTX)[1]) + rng.normal(0, 0.01, (80, 3))
    _, grad = planner.cost(CTX, theta, x)
    for k, axis in [(10, 0), (40, 1), (55, 2)]:
        step = np.zeros_like(x)
        step[k, axis] = 1e-6
        numeric = (planner.cost(CTX, theta, x + step)[0] - planner.cost(CTX, theta, x - step)[0]) / 2e-6
        assert numeric == pytest.approx(grad[k, axis], rel=1e-3, abs=1e-6)


@pytest.mark.parametrize("features", [original_features(), our_features()], ids=["orig", "ours"])
def test_feature_jacobian_matches_finite_differences(features):
    rng = np.random.default_rng(1)
    x = CTX.obstacle_center + rng.normal(0, 0.15, (40, 3))
    jac = features.jacobian(CTX, x)
    eps = 1e-6
    for axis in range(3):
        step = np.zeros(3)
        step[axis] = eps
        numeric = (features.values(CTX, x + step) - features.values(CTX, x - step)) / (2 * eps)
        assert np.allclose(jac[..., axis], numeric, atol=1e-4)


def test_plan_is_equally_spaced_in_time_and_along_the_path_and_collision_free():
    planner = PhiPlanner(original_features())
    traj = planner.plan(load_scenario("scenario-2"), np.zeros(3), duration=4.0)
    ctx = load_scenario("scenario-2")
    assert np.allclose(np.diff(traj.t), traj.t[1] - traj.t[0])
    assert np.allclose(traj.x[0], ctx.start) and np.allclose(traj.x[-1], ctx.goal)
    steps = np.linalg.norm(np.diff(traj.x, axis=0), axis=1)
    assert steps.std() < 0.02 * steps.mean()
    clearance = np.linalg.norm(traj.x - ctx.obstacle_center, axis=1) - ctx.obstacle_radius
    assert clearance.min() > 0.0 and traj.x[:, 2].min() > ctx.table_height


def test_a_far_side_demonstration_flips_the_close_side_plan():
    planner = PhiPlanner(original_features())
    before = planner.plan(CTX, np.zeros(3), duration=3.0)
    learned = phi_learn(planner, CTX, _demo(CTX, [0.2, 0.0, 0.1]))
    after = phi_plan(planner, CTX, learned)
    assert _side(CTX, before.x) < 0 < _side(CTX, after.x)
    # passing near the person behind the obstacle earns a negative (attracting) human weight,
    # and the weights kept moving during the demonstration (online, per time step)
    assert learned.theta[2] < 0
    assert not np.allclose(learned.weights_at(0.45), learned.theta)
    assert np.allclose(learned.weights_at(0.0), 0.0)


def test_speed_is_uniform_whatever_the_demonstration_did():
    # PHI cannot express "slow near the obstacle": the plan's speed profile is the same shape
    planner = PhiPlanner(original_features())
    learned = phi_learn(planner, CTX, _demo(CTX, [-0.17, 0.0, 0.05]))
    traj = phi_plan(planner, CTX, learned)
    speed = np.linalg.norm(np.diff(traj.x, axis=0), axis=1) / np.diff(traj.t)
    assert speed.std() < 0.02 * speed.mean()
    assert traj.duration == pytest.approx(learned.duration)


def test_deformation_reaches_the_correction_and_keeps_the_ends():
    shape = _deformation_shape(80, 40, 21)
    assert shape[40] == pytest.approx(1.0)
    assert shape[0] == 0.0 and shape[-1] == 0.0 and shape[:29].max() == 0.0
    edge = _deformation_shape(80, 1, 21)
    assert edge[1] == pytest.approx(1.0) and edge[0] == 0.0


def test_person_stands_behind_the_obstacle():
    human = human_position(CTX)
    assert np.linalg.norm(human[:2]) > np.linalg.norm(CTX.obstacle_center[:2]) + 0.3


def test_bad_inputs_name_the_field():
    planner = PhiPlanner(original_features())
    with pytest.raises(InvalidInputError, match="theta"):
        planner.plan(CTX, np.zeros(2), duration=3.0)
    with pytest.raises(InvalidInputError, match="duration"):
        planner.plan(CTX, np.zeros(3), duration=float("nan"))
    learned = phi_learn(planner, CTX, _demo(CTX, [-0.17, 0.0, 0.05]))
    with pytest.raises(InvalidInputError, match="fraction"):
        learned.weights_at(1.5)


def _error(ctx, a, b):
    """Mean distance of N_SAMPLES arc-length samples, over the start-goal distance."""

    def arc(x):
        s = cumulative_arc_length(x)
        u = np.linspace(0.0, s[-1], N_SAMPLES)
        return np.column_stack([np.interp(u, s, x[:, i]) for i in range(3)])

    return np.linalg.norm(arc(a) - arc(b), axis=1).mean() / ctx.start_goal_distance


def test_with_our_features_a_high_demonstration_pulls_the_plan_towards_it():
    planner = PhiPlanner(our_features())
    assert planner.features.names == ("height", "obstacle_distance", "obstacle_side")
    demo = _demo(CTX, [0.0, 0.0, 0.2])
    learned = phi_learn(planner, CTX, demo)
    untrained = planner.plan(CTX, np.zeros(3), duration=3.0)
    trained = phi_plan(planner, CTX, learned)
    assert _error(CTX, trained.x, demo.x) < 0.7 * _error(CTX, untrained.x, demo.x)

    def height_at_obstacle(x):
        return x[np.argmin(np.linalg.norm(x - CTX.obstacle_center, axis=1)), 2]

    assert height_at_obstacle(trained.x) > height_at_obstacle(untrained.x) + 0.03
