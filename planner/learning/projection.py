"""What the robot can fly of a demonstration: its projection onto the planner's feasible paths.

A person may demonstrate what the robot cannot do: a clearance smaller than the carried tool
(:data:`planner.model.tool.TOOL`) allows, a pass outside the gripper-down reach (:mod:`planner.model.reach`), a
plateau the one-waypoint spline cannot hold, speeds beyond the velocity limits. Learning from
Φ(ξ_H) − Φ(ξ_R) then never reaches zero on those features, and their weights grow with every
correction. The projection ξ_H* is the feasible plan of the robot's own path model
(:mod:`planner.model.path_model`, or :mod:`planner.optimise.multi_waypoint` for m waypoints) nearest the demonstration:

    p* = argmin_p  (1/N) Σ_k ‖x_k(p) − ξ_H(u_k(p))‖²   subject to every constraint of a plan
         (the tool and forearm clear the obstacle, the table, the gripper-down reach, the search region)

where x_k(p) are the model's N samples, u_k(p) ∈ [0, 1] their arc-length fractions and ξ_H(u) the
demonstration at the same fraction of its length (both start and end at the task's start and goal).
This is the paper's distance error (planner.reward.metrics.distance_error), squared so it is smooth, taken
as the measure of "imitates". Global over the region on a coarse lattice (``GRID_SPACING``), then
SLSQP from the ``N_SEEDS`` best feasible points with the planner's exact constraint Jacobians.

The projection keeps the demonstration's clock: sample k is reached when the demonstration reached
the same fraction of its length, so speeds are the person's, scaled by the length ratio.

Example:
    >>> import numpy as np
    >>> from planner import load_scenario, validate_demonstration
    >>> from planner.synthetic.demonstrators import PEOPLE
    >>> ctx = load_scenario("scenario-1")
    >>> demo = validate_demonstration(ctx, PEOPLE["tight-close-mid"].demonstrate(ctx, np.random.default_rng(0)))
    >>> fit = project_demonstration(ctx, demo)
    >>> fit.trajectory.x.shape, fit.waypoints.shape, bool(fit.residual_m < 0.05)
    ((80, 3), (1, 3), True)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import minimize

from planner._ops import NumpyOps
from planner.arrays import FloatArray
from planner.exceptions import OptimizationError
from planner.model.context import Context
from planner.model.path_model import sample_path, sample_path_multi, spline_points
from planner.model.scene import NumericScene, numeric_scene, scene_vector
from planner.model.trajectory import N_SAMPLES, Trajectory, arclength_points, cumulative_arc_length
from planner.optimise.region import DEFAULT_REGION, SearchRegion
from planner.optimise.velocity_optimizer import LIMITS, VelocityLimits, ramp_caps
from planner.reward.features import feature_counts, path_size, segments, velocity_features
from planner.reward.objective import FEASIBILITY_TOL, casadi_functions, casadi_functions_multi, feasible_samples

# m between lattice points of the global stage: ≈ 1000 candidates over the default region. The
# loss is smooth and nearly convex within one side of the obstacle, so SLSQP closes the gap
# (finer lattices or a third seed changed the RMS residual by ≤ 1.5 mm on the synthetic people).
GRID_SPACING = 0.08
# The loss counts a sample (1 + PASS_EMPHASIS·e^{−(d − d_min)/PASS_SCALE_M}) times, d its demonstrated
# distance to the obstacle centre: a person's side, height and clearance live where they pass the
# obstacle, while their lift and lowering are shapes the spline cannot hold anyway. Unweighted, the
# nearest spline to a high plateau passed 3.7 cm above it; weighted so, 1.7 cm (distance error +0.001).
PASS_EMPHASIS = 10.0
PASS_SCALE_M = 0.03
N_SEEDS = 2  # local solves from the best feasible lattice points that are ≥ 2 spacings apart
_S = np.linspace(0.0, 1.0, N_SAMPLES)
_FEATURE_SET = "paper"  # the constraints do not depend on the weights; the smaller graph is cheaper


@dataclass(frozen=True)
class Projection:
    """The feasible plan path nearest a demonstration (see the module doc for the maths).

    ``trajectory``: N states (m, s) evenly spaced in arc length, timed by the demonstration's clock;
    ``waypoints``: the m×3 middle waypoints (m) of the model path; ``residual_m``: the RMS distance
    (m) from the demonstration, what the robot cannot follow.

    Example:
        >>> import numpy as np
        >>> from planner import load_scenario
        >>> ctx = load_scenario("scenario-2")
        >>> line = Trajectory(t=np.linspace(0, 6, 80), x=np.linspace(ctx.start, ctx.goal, 80) + [0, 0, 0.2])
        >>> fit = project_demonstration(ctx, line)
        >>> round(fit.residual_m, 2) > 0   # the ends are pinned to start and goal: a lifted line cannot be met
        True
    """

    trajectory: Trajectory
    waypoints: FloatArray
    residual_m: float


def project_demonstration(
    context: Context, demonstration: Trajectory, n_waypoints: int = 1, region: SearchRegion = DEFAULT_REGION
) -> Projection:
    """The projection ξ_H* of a demonstration (already validated: N arc-length states) onto feasible plans.

    Raises :class:`planner.OptimizationError` if no feasible plan exists in ``region``.
    """
    target = _Target(context, demonstration)
    single = _project_single(context, target, region)
    if n_waypoints == 1:
        waypoints = single[None, :]
    else:
        waypoints = _project_multi(context, target, region, single, n_waypoints)
    dense = (
        sample_path(context, waypoints[0], 400) if len(waypoints) == 1 else sample_path_multi(context, waypoints, 400)
    )
    x = arclength_points(Trajectory(t=np.arange(len(dense), dtype=float), x=dense), len(demonstration.t))
    residual = float(np.sqrt(np.mean(np.sum((x - demonstration.x) ** 2, axis=1))))
    return Projection(Trajectory(t=demonstration.t, x=x), waypoints, residual)


class _Target:
    """The demonstration as a function of arc-length fraction, and the loss of model samples against it."""

    def __init__(self, context: Context, demonstration: Trajectory) -> None:
        self.x = demonstration.x
        s = cumulative_arc_length(self.x)
        self.u = s / s[-1]
        d = np.linalg.norm(self.x - context.obstacle_center, axis=1)
        self.emphasis = 1.0 + PASS_EMPHASIS * np.exp(-(d - d.min()) / PASS_SCALE_M)

    def loss(self, points: FloatArray) -> FloatArray:
        """Weighted mean squared distance (m²) per candidate of model samples ``points`` (K×N×3)."""
        seg = np.linalg.norm(np.diff(points, axis=1), axis=-1)
        s = np.concatenate([np.zeros((len(points), 1)), np.cumsum(seg, axis=1)], axis=1)
        u = s / np.maximum(s[:, -1:], 1e-12)
        at = np.stack([np.interp(u, self.u, self.x[:, i]) for i in range(3)], axis=-1)
        w = np.interp(u, self.u, self.emphasis)
        out: FloatArray = np.sum(w * np.sum((points - at) ** 2, axis=-1), axis=1) / np.sum(w, axis=1)
        return out


def _single_points(scene: NumericScene, w: FloatArray) -> tuple[Any, Any, Any]:
    px, py, pz = spline_points(NumpyOps, scene, (w[:, 0:1], w[:, 1:2], w[:, 2:3]), _S)
    shape = (len(w), N_SAMPLES)
    return np.broadcast_to(px, shape), np.broadcast_to(py, shape), np.broadcast_to(pz, shape)


def _project_single(context: Context, target: _Target, region: SearchRegion) -> FloatArray:
    scene = numeric_scene(context)
    grid = region.grid(context.table_height, context.robot_base, GRID_SPACING)
    points = _single_points(scene, grid)
    loss = target.loss(np.stack(points, axis=-1))
    ok = feasible_samples(NumpyOps, scene, points, FEASIBILITY_TOL)
    if not ok.any():
        raise OptimizationError(
            "no collision-free plan in the search region to compare the demonstration with; "
            "move the obstacle or the start/goal"
        )
    seeds: list[FloatArray] = []
    for i in np.argsort(np.where(ok, loss, np.inf)):
        if not ok[i] or len(seeds) == N_SEEDS:
            break
        if all(np.linalg.norm(grid[i] - s) >= 2 * GRID_SPACING for s in seeds):
            seeds.append(grid[i])
    _, g = casadi_functions(_FEATURE_SET)

    def loss_of(p: FloatArray) -> float:
        return float(target.loss(np.stack(_single_points(scene, p[None, :]), axis=-1))[0])

    def feasible(p: FloatArray) -> bool:
        return bool(feasible_samples(NumpyOps, scene, _single_points(scene, p[None, :]), FEASIBILITY_TOL)[0])

    return _refine(context, region, seeds, (loss_of, feasible), g, 1)[0]


def _project_multi(context: Context, target: _Target, region: SearchRegion, single: FloatArray, m: int) -> FloatArray:
    scene = numeric_scene(context)
    guide = Trajectory(t=np.arange(400.0), x=sample_path(context, single, 400))
    lo, hi = region.bounds(context.table_height)
    start = np.clip(arclength_points(guide, m + 2)[1:-1], lo, hi)
    _, g = casadi_functions_multi(_FEATURE_SET, m)

    def loss_of(p: FloatArray) -> float:
        return float(target.loss(sample_path_multi(context, p.reshape(m, 3))[None])[0])

    def feasible(p: FloatArray) -> bool:
        x = sample_path_multi(context, p.reshape(m, 3))
        return bool(
            feasible_samples(NumpyOps, scene, (x[None, :, 0], x[None, :, 1], x[None, :, 2]), FEASIBILITY_TOL)[0]
        )

    best, value = _refine(context, region, [start.ravel()], (loss_of, feasible), g, m)
    # the start lies on the feasible one-waypoint path, but the m-point spline through it may not:
    # then the one-waypoint projection stands (its path is a plan the robot can fly)
    return best.reshape(m, 3) if np.isfinite(value) else single[None, :]


def _refine(
    context: Context,
    region: SearchRegion,
    seeds: list[FloatArray],
    evaluate: tuple[Callable[[FloatArray], float], Callable[[FloatArray], bool]],
    constraints: Any,
    m: int,
) -> tuple[FloatArray, float]:
    """SLSQP on the loss from each seed under the plan constraints: the best feasible point (seeds
    included) and its loss (m², inf if none was feasible)."""
    scene = scene_vector(context)
    theta = np.zeros(path_size(_FEATURE_SET))
    lo, hi = region.bounds(context.table_height)
    centre = context.robot_base + np.asarray(region.shoulder)
    cons = [
        {
            "type": "ineq",
            "fun": lambda p: np.asarray(constraints(p, scene, theta)[0]).ravel(),
            "jac": lambda p: np.asarray(constraints(p, scene, theta)[1]),
        },
        {"type": "ineq", "fun": lambda p: region.reach**2 - np.sum((p.reshape(m, 3) - centre) ** 2, axis=1)},
    ]
    box = list(zip(np.tile(lo, m), np.tile(hi, m), strict=True))
    loss_of, feasible = evaluate
    best, best_loss = seeds[0], np.inf
    for seed in seeds:
        res = minimize(
            loss_of,
            seed,
            method="SLSQP",
            bounds=box,
            constraints=cons,
            options={"maxiter": 60, "ftol": 1e-9},  # m²: residuals are ≥ 1e-4 m², and 1e-12 changed none
        )
        for candidate in (seed, np.clip(res.x, np.tile(lo, m), np.tile(hi, m))):
            value = loss_of(candidate)
            if value >= best_loss or not feasible(candidate):
                continue
            if region.contains(candidate.reshape(m, 3), context.table_height, context.robot_base).all():
                best, best_loss = candidate, value
    return np.asarray(best, dtype=float), float(best_loss)


def attainable_counts(
    context: Context,
    demonstration: Trajectory,
    feature_set: str,
    n_waypoints: int = 1,
    limits: VelocityLimits = LIMITS,
) -> dict[str, Any]:
    """Φ(ξ_H*): the feature counts (JSON shape of the weights) of what the robot can do of a demonstration.

    The path counts are those of :func:`project_demonstration`; the velocity counts take the
    projection's segment speeds clipped to what a plan may fly (``limits``: v_min … v_max, and the
    start/stop ramps of :func:`planner.optimise.velocity_optimizer.ramp_caps`), in the projection's near/far bins.
    """
    projected = project_demonstration(context, demonstration, n_waypoints).trajectory
    counts = feature_counts(context, projected, feature_set)
    speeds, near = segments(context, projected)
    caps = ramp_caps(len(speeds), projected.length / len(speeds), limits)
    flown = np.clip(speeds, limits.v_min, np.minimum(limits.v_max, caps))
    vel = velocity_features(flown, near)
    counts["velocity"] = {"near": vel[0].tolist(), "far": vel[1].tolist()}
    return counts
