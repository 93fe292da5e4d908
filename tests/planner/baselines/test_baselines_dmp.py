import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from planner import InvalidInputError, InvalidTrajectoryError, Trajectory, load_scenario
from planner.baselines.dmp import DMP, DynamicPotentialField, dmp_plan


def _demo(ctx, via_offset, duration=3.0, n=120):
    """A min-jerk timed spline through one via point (not a DMP: the fit must recover it)."""
    via = ctx.obstacle_center + np.asarray(via_offset)
    spline = CubicSpline([0.0, 0.5, 1.0], [ctx.start, via, ctx.goal], bc_type="clamped")
    tau = np.linspace(0.0, 1.0, n)
    u = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    return Trajectory(t=duration * tau, x=spline(u))


def _clearance(ctx, x):
    return float((np.linalg.norm(x - ctx.obstacle_center, axis=1) - ctx.obstacle_radius).min())


CTX = load_scenario("scenario-1")
DEMO = _demo(CTX, [-0.17, 0.0, 0.05])


def test_reproduces_demonstration_in_its_own_context():
    traj = DMP(potential=None).fit(DEMO).rollout(CTX, n=61)
    demo_at = np.column_stack([np.interp(traj.t, DEMO.t, DEMO.x[:, i]) for i in range(3)])
    inside = traj.t <= DEMO.duration
    assert np.abs(traj.x[inside] - demo_at[inside]).max() < 0.02
    assert np.linalg.norm(traj.x[-1] - CTX.goal) < 2e-3
    assert np.linalg.norm(traj.v[-1]) < 0.01


def test_generalises_to_new_start_and_goal_including_flat_axis():
    # x of start and goal coincide in scenario 1 (g − x0 = 0 on that axis): the Pastor form must cope
    ctx = CTX.replace(start=np.array([0.35, 0.45, 0.15]), goal=np.array([0.55, -0.5, 0.25]))
    traj = dmp_plan(ctx, DEMO)
    assert np.linalg.norm(traj.x[0] - ctx.start) < 1e-9
    assert np.linalg.norm(traj.x[-1] - ctx.goal) < 5e-3


def test_potential_field_prevents_a_collision_the_plain_dmp_makes():
    ctx = CTX.replace(obstacle_center=np.array([0.4, 0.0, 0.12]), start=np.array([0.3, 0.5, 0.1]))
    fitted = DMP().fit(DEMO)
    plain = fitted.rollout(ctx, avoid_obstacle=False)
    avoided = fitted.rollout(ctx)
    assert _clearance(ctx, plain.x) < 0.005
    assert _clearance(ctx, avoided.x) > 0.02


def test_potential_gradient_matches_finite_differences():
    field = DynamicPotentialField(gain=0.5, beta=2.0)
    c, r = np.array([0.5, 0.0, 0.1]), 0.1
    x, v = np.array([0.3, 0.05, 0.12]), np.array([0.4, -0.1, 0.0])
    eps = 1e-6
    numeric = np.array(
        [(field.potential(x + eps * e, v, c, r) - field.potential(x - eps * e, v, c, r)) / (2 * eps) for e in np.eye(3)]
    )
    assert np.allclose(-numeric, field.acceleration(x, v, c, r), rtol=1e-5, atol=1e-8)
    # moving away from the obstacle: no force at all
    assert np.all(field.acceleration(x, -v, c, r) == 0.0)


def test_bad_inputs_name_the_problem():
    with pytest.raises(InvalidInputError, match="not fitted"):
        DMP().rollout(CTX)
    with pytest.raises(InvalidTrajectoryError, match="at least 5"):
        DMP().fit(Trajectory(t=[0, 1, 2], x=[[0, 0, 0], [1, 0, 0], [2, 0, 0]]))
    with pytest.raises(InvalidInputError, match="n_basis"):
        DMP(n_basis=1).fit(DEMO)
