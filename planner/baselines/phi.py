"""PHI (Bajcsy et al. 2017): learning a cost from physical corrections at every time step.

As modified in the paper's comparison study: the "human correction" at each time step is the
mismatch between the current plan and the demonstration at that time; the plan is a trajectory
of a fully actuated point mass with waypoints equally spaced in time (interpolated by a spline)
and is executed at constant speed along its path, so PHI has no way to express a velocity
preference.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import minimize

from planner._ops import NumpyOps
from planner.arrays import FloatArray
from planner.baselines.phi_features import FeatureSet
from planner.exceptions import InvalidInputError, InvalidTrajectoryError, OptimizationError
from planner.model.context import Context
from planner.model.trajectory import N_SAMPLES, Trajectory, cumulative_arc_length
from planner.reward.objective import chomp_cost, chomp_slope


@dataclass(frozen=True)
class PhiConfig:
    """Hand-tuned constants of the PHI baseline (the paper tuned ranges and rates by hand too).

    ``n_waypoints`` free waypoints between start and goal, ``n_samples`` equally timed samples
    of the interpolating spline; the cost is
    ``efficiency_weight·E + collision_weight·C + θᵀΦ`` with ``E = (N−1)Σ‖Δx‖²/‖g−s‖²`` (1 for
    a straight line at constant speed) and ``C`` CHOMP's obstacle cost with margin
    ``collision_margin`` (m). Learning takes ``steps`` corrections along the demonstration (at
    the feature set's own rate) and deforms a window of ``window`` samples around each.

    Example:
        >>> PhiConfig(steps=10).window
        21
    """

    n_waypoints: int = 6
    n_samples: int = N_SAMPLES  # the same N as every other trajectory of the comparison
    efficiency_weight: float = 1.0
    collision_weight: float = 200.0
    collision_margin: float = 0.02
    steps: int = 20
    window: int = 21


def _basis(n_free: int, n_samples: int) -> FloatArray:
    """(N, n_free + 2) matrix of a clamped cubic spline through waypoints at uniform times."""
    knots = np.linspace(0.0, 1.0, n_free + 2)
    spline = CubicSpline(knots, np.eye(n_free + 2), bc_type="clamped")  # linear in the waypoints
    basis: FloatArray = spline(np.linspace(0.0, 1.0, n_samples))
    return basis


def _chomp(d: FloatArray, eps: float) -> tuple[FloatArray, FloatArray]:
    """CHOMP obstacle cost c(d) and dc/dd for signed clearance ``d`` (m): the planner's own."""
    return chomp_cost(NumpyOps, d, eps), chomp_slope(d, eps)


@dataclass
class PhiPlanner:
    """Point-mass trajectory optimisation under PHI's cost ``θᵀΦ`` plus fixed robot terms.

    Decision variables: the ``n_waypoints`` interior waypoints (m); samples ``X = B P`` of a
    clamped spline at equal time steps; the executed trajectory runs along it at constant speed
    for ``duration`` seconds.
    ``optimize`` is local (L-BFGS-B with exact gradients; per-sample feature gradients analytic
    where the feature set gives them, else central differences); ``plan`` adds a few initial
    guesses (straight, either side, over the top) as trajopt's straight-line start alone would
    pick a side arbitrarily.

    Example:
        >>> from planner.baselines.phi_features import original_features
        >>> from planner import load_scenario
        >>> planner = PhiPlanner(original_features())
        >>> traj = planner.plan(load_scenario("scenario-2"), np.zeros(3), duration=4.0)
        >>> traj.x.shape
        (80, 3)
    """

    features: FeatureSet
    config: PhiConfig = field(default_factory=PhiConfig)

    def __post_init__(self) -> None:
        if self.config.n_waypoints < 1 or self.config.n_samples < self.config.n_waypoints + 2:
            raise InvalidInputError("config", "needs n_waypoints ≥ 1 and n_samples ≥ n_waypoints + 2")
        self._B = _basis(self.config.n_waypoints, self.config.n_samples)

    def samples(self, context: Context, free: FloatArray) -> FloatArray:
        """The N sampled positions for interior waypoints ``free`` (shape (n_waypoints, 3))."""
        points = np.vstack([context.start, free, context.goal])
        return self._B @ points

    def cost(self, context: Context, theta: FloatArray, x: FloatArray) -> tuple[float, FloatArray]:
        """Cost of samples ``x`` (N, 3) and its gradient with respect to them."""
        with np.errstate(over="ignore"):  # sigmoids saturate harmlessly at far line-search probes
            return self._cost(context, theta, x)

    def _cost(self, context: Context, theta: FloatArray, x: FloatArray) -> tuple[float, FloatArray]:
        cfg, n = self.config, x.shape[0]
        scale = cfg.efficiency_weight * (n - 1) / context.start_goal_distance**2
        dx = np.diff(x, axis=0)
        total = scale * float((dx**2).sum())
        grad = np.zeros_like(x)
        grad[1:] += 2 * scale * dx
        grad[:-1] -= 2 * scale * dx
        rel = x - context.obstacle_center
        dist = np.linalg.norm(rel, axis=1)
        c_obs, dc_obs = _chomp(dist - context.obstacle_radius, cfg.collision_margin)
        c_tab, dc_tab = _chomp(x[:, 2] - context.table_height, cfg.collision_margin)
        w = cfg.collision_weight / n
        total += w * float(c_obs.sum() + c_tab.sum())
        grad += w * dc_obs[:, None] * rel / np.maximum(dist, 1e-9)[:, None]
        grad[:, 2] += w * dc_tab
        weights = np.asarray(theta) / np.asarray(self.features.scale) / n
        total += float(self.features.values(context, x).sum(axis=0) @ weights)
        grad += np.einsum("nfd,f->nd", self.features.jacobian(context, x), weights)
        return total, grad

    def optimize(self, context: Context, theta: FloatArray, free0: FloatArray) -> FloatArray:
        """Locally optimal interior waypoints from the initial guess ``free0``."""
        shape = free0.shape
        inner = self._B[:, 1:-1]

        def fun(z: FloatArray) -> tuple[float, FloatArray]:
            x = self.samples(context, z.reshape(shape))
            value, grad_x = self.cost(context, theta, x)
            return value, (inner.T @ grad_x).ravel()

        result = minimize(fun, free0.ravel(), jac=True, method="L-BFGS-B", options={"maxiter": 200})
        free: FloatArray = result.x.reshape(shape)
        return free

    def initial_guesses(self, context: Context) -> list[FloatArray]:
        """Straight line, and straight line bent around either side of the obstacle and over it."""
        u = np.linspace(0.0, 1.0, self.config.n_waypoints + 2)[1:-1, None]
        line = context.start + u * (context.goal - context.start)
        direction = (context.goal - context.start) / context.start_goal_distance
        lateral = np.cross([0.0, 0.0, 1.0], direction)
        lateral = lateral / max(float(np.linalg.norm(lateral)), 1e-9)
        bump = np.sin(np.pi * u) * (context.obstacle_radius + 0.1)
        offsets = [np.zeros(3), lateral, -lateral, np.array([0.0, 0.0, 1.0])]
        return [line + bump * o for o in offsets]

    def plan_free(self, context: Context, theta: FloatArray) -> FloatArray:
        """Interior waypoints of the best local optimum over :meth:`initial_guesses`."""
        best: FloatArray | None = None
        best_cost = np.inf
        for guess in self.initial_guesses(context):
            free = self.optimize(context, theta, guess)
            value, _ = self.cost(context, theta, self.samples(context, free))
            if value < best_cost:
                best, best_cost = free, value
        if best is None:
            raise OptimizationError("PHI's cost is not finite at any local optimum; check theta and the scene")
        return best

    def trajectory(self, context: Context, free: FloatArray, duration: float) -> Trajectory:
        """The plan as executed: its path at constant speed, samples equally spaced along it.

        PHI has no velocity model: the paper shows its waypoints "spaced equally along the
        trajectory". Re-timing also removes the speed changes a per-sample cost induces by
        bunching samples where a feature pays (an artefact, not a learned preference).
        """
        x = self.samples(context, free)
        s = cumulative_arc_length(x)
        grid = np.linspace(0.0, s[-1], x.shape[0])
        x = np.column_stack([np.interp(grid, s, x[:, i]) for i in range(3)])
        t = np.linspace(0.0, duration, x.shape[0])
        return Trajectory(t=t, x=x, v=np.gradient(x, t, axis=0))

    def plan(self, context: Context, theta: FloatArray, duration: float) -> Trajectory:
        """The trajectory PHI executes in ``context`` with cost weights ``theta``."""
        if not np.isfinite(duration) or duration <= 0:
            raise InvalidInputError("duration", f"must be a positive number of seconds, got {duration}")
        theta = np.asarray(theta, float)
        if theta.shape != (len(self.features.names),) or not np.all(np.isfinite(theta)):
            raise InvalidInputError("theta", f"expected {len(self.features.names)} finite weights")
        return self.trajectory(context, self.plan_free(context, theta), duration)


def _deformation_shape(n: int, centre: int, width: int) -> FloatArray:
    """Smooth bump over a window of samples (peak 1 at ``centre``, 0 at start and goal).

    Bajcsy et al. propagate a correction with ``A⁻¹`` of a finite-difference (smoothness) matrix;
    we take the column of ``(RᵀR)⁻¹`` (R: second differences, zero outside the window) at the
    corrected sample and scale it to reach the demonstration there.
    """
    lo, hi = max(1, centre - width // 2), min(n - 2, centre + width // 2)
    m = hi - lo + 1
    r = np.zeros((m + 2, m))
    for i in range(m):
        r[i : i + 3, i] = [1.0, -2.0, 1.0]
    col = np.linalg.solve(r.T @ r, np.eye(m)[:, centre - lo])
    shape = np.zeros(n)
    shape[lo : hi + 1] = col / col[centre - lo]
    return shape


@dataclass
class PhiResult:
    """What PHI learned from one demonstration: final cost weights and their path over time.

    ``history[k]`` is θ after the k-th correction (row 0: the initial weights), so
    ``weights_at(0.45)`` gives the paper's PHI_τ=0.45 intermediate model. θ are cost weights
    (dimensionless, on the feature set's scaled counts); ``duration`` (s) is the demonstration's.

    Example:
        >>> r = PhiResult(theta=np.ones(3), history=np.array([np.zeros(3), np.ones(3)]), duration=4.0)
        >>> r.weights_at(0.0).tolist()
        [0.0, 0.0, 0.0]
    """

    theta: FloatArray
    history: FloatArray
    duration: float

    def weights_at(self, fraction: float) -> FloatArray:
        """θ after ``fraction`` ∈ [0, 1] of the demonstration had been observed."""
        if not 0.0 <= fraction <= 1.0:
            raise InvalidInputError("fraction", f"must lie in [0, 1], got {fraction}")
        theta: FloatArray = self.history[int(round(fraction * (len(self.history) - 1)))]
        return theta


def _resample_in_time(traj: Trajectory, n: int) -> FloatArray:
    t = np.linspace(traj.t[0], traj.t[-1], n)
    return np.column_stack([np.interp(t, traj.t, traj.x[:, i]) for i in range(3)])


def phi_learn(
    planner: PhiPlanner, context: Context, demonstration: Trajectory, theta0: FloatArray | None = None
) -> PhiResult:
    """Learn PHI's cost weights online while the demonstration "corrects" the running plan.

    At each of ``config.steps`` time steps k: the correction ``u = ξ_D(t_k) − ξ_R(t_k)`` deforms
    the current plan into ``ξ_H`` (see :func:`_deformation_shape`), the weights take the step
    ``θ ← clip(θ − α (Φ(ξ_H) − Φ(ξ_R)))`` (the human's trajectory must cost less), and the plan is
    re-optimised locally from where it was (PHI re-plans online, it does not search globally).
    """
    if not isinstance(demonstration, Trajectory):
        raise InvalidTrajectoryError("demonstration", "expected a planner.Trajectory")
    cfg = planner.config
    n = cfg.n_samples
    theta = np.zeros(len(planner.features.names)) if theta0 is None else np.asarray(theta0, float).copy()
    demo = _resample_in_time(demonstration, n)
    free = planner.plan_free(context, theta)
    history = [theta.copy()]
    for centre in np.linspace(1, n - 2, cfg.steps).round().astype(int):
        x_r = planner.samples(context, free)
        x_h = x_r + np.outer(_deformation_shape(n, int(centre), cfg.window), demo[centre] - x_r[centre])
        delta = planner.features.counts(context, x_h) - planner.features.counts(context, x_r)
        theta = planner.features.clip(theta - planner.features.learning_rate * delta)
        history.append(theta.copy())
        free = planner.optimize(context, theta, free)
    return PhiResult(theta=theta, history=np.array(history), duration=demonstration.duration)


def phi_plan(planner: PhiPlanner, context: Context, learned: PhiResult) -> Trajectory:
    """PHI's plan in a (possibly new) context with the learned weights and the demo's duration."""
    return planner.plan(context, learned.theta, learned.duration)
