"""The path objective J(p_m) = θ_HP·Φ_P + θ_RP·Φ_RP that the path optimiser maximises.

Robot path objectives Φ_RP (weights θ_RP hand-tuned, see ``ROBOT``):

- path efficiency: −(L/D − 1), the excess of the path length L over the start–goal distance D
  (dimensionless, 0 for the straight line, so its weight is comparable to the normalised counts);
- collision avoidance: −∫c(q) dl / (D·ε), CHOMP's obstacle cost (Zucker et al. 2013) of the
  clearance q = ‖x − c‖ − r: c = −q + ε/2 inside, (q − ε)²/(2ε) within ε of the surface, else 0.
  It is finite everywhere, so J is finite anywhere in the search region.

Feasibility is a hard constraint, not a cost: at every one of the N samples, every box of the
carried tool (:data:`planner.model.tool.TOOL`: hand, fingers, wrist, held object) and the arm's forearm
and wrist housing (:data:`planner.model.arm.ARM`: a far-side pass low beside the bag put the forearm on
it) keep ``margin`` from the obstacle surface, the tool's lowest point stays ``table_margin`` above
the table, and the TCP stays where the arm reaches gripper-down
(:data:`planner.model.reach.GRIPPER_DOWN_REACH`; the waypoint's search region alone let path samples, and
even waypoints, go where the arm cannot) (:func:`constraint_values`). A TCP-only constraint let the
hand, 4–16 cm above the TCP, dig into the sphere's bulge. The CHOMP cost and the human features
still measure from the TCP (the carried object's point, where a demonstration is recorded; see
:mod:`planner.reward.features`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from planner._ops import CasadiOps, NumpyOps, Ops, safe_norm, soft_min
from planner._validate import as_array
from planner.arrays import BoolArray, FloatArray
from planner.exceptions import InvalidInputError
from planner.model.arm import ARM
from planner.model.context import Context
from planner.model.path_model import sample_path_multi, spline_points, spline_points_multi
from planner.model.reach import GRIPPER_DOWN_REACH
from planner.model.scene import SCENE_SIZE, NumericScene, numeric_scene
from planner.model.tool import TOOL
from planner.model.trajectory import N_SAMPLES
from planner.reward.features import (
    DEFAULT_PARAMS,
    arc_weights,
    path_counts,
    path_size,
)
from planner.reward.weights import Weights


@dataclass(frozen=True)
class RobotPathObjective:
    """Hand-tuned robot path weights θ_RP and the CHOMP influence distance ε (metres).

    Example:
        >>> RobotPathObjective().length_weight
        1.0
    """

    length_weight: float = 1.0  # same order as one learning step: α = 1 times a count in [0, 1]
    obstacle_weight: float = 2.0  # makes grazing the obstacle cost about as much as a 10 % detour
    chomp_epsilon: float = 0.05  # CHOMP starts to push 5 cm from the surface
    margin: float = 0.01  # hard tool clearance from the surface (m): covers the gaps between samples
    table_margin: float = 0.003  # m from the tool's lowest point to the table at the samples, likewise


ROBOT = RobotPathObjective()
# m: SLSQP ends ON an active constraint, to ≈ 1e-9 either side; a micrometre is nothing next to
# the 1 cm margin, and without it a converged local solve on the tool constraint is thrown away
FEASIBILITY_TOL = 1e-6


def chomp_cost(ops: Ops, d: Any, eps: float) -> Any:
    """CHOMP's obstacle cost c(d) (Zucker et al. 2013) for signed clearance ``d`` and influence ``eps`` (m).

    c = eps/2 − d inside (d < 0), (d − eps)²/(2 eps) within eps of the surface, 0 beyond.
    """
    return ops.where(d < 0, -d + 0.5 * eps, ops.where(d < eps, (d - eps) ** 2 / (2 * eps), 0.0 * d))


def chomp_slope(d: FloatArray, eps: float) -> FloatArray:
    """dc/dd of :func:`chomp_cost` (numpy), for callers that write their own gradients."""
    return np.where(d < 0, -1.0, np.where(d < eps, (d - eps) / eps, 0.0))


def path_value(ops: Ops, scene: NumericScene, points: tuple[Any, Any, Any], human: Any) -> Any:
    """J from the spline samples and the human reward R_P = θ_HP·Φ_P (computed by the caller)."""
    c = scene.center
    d = safe_norm(ops, points[0] - c[0], points[1] - c[1], points[2] - c[2])
    return human + robot_value(ops, scene, arc_weights(ops, points), d)


def robot_value(ops: Ops, scene: NumericScene, w: Any, d: Any) -> Any:
    """θ_RP·Φ_RP from the samples' arc-length weights ``w`` (m) and distances ``d`` to the obstacle centre (m)."""
    eps = ROBOT.chomp_epsilon
    obstacle = ops.sum(w * chomp_cost(ops, d - scene.radius, eps)) / (scene.span * eps)
    return -ROBOT.length_weight * (ops.sum(w) / scene.span - 1.0) - ROBOT.obstacle_weight * obstacle


def exact_reward(ops: Ops, scene: NumericScene, feature_set: str, theta: Any, points: tuple[Any, Any, Any]) -> Any:
    """R_P = Σ_i θ_i Φ_i, with every count evaluated exactly."""
    reward = 0.0
    for i, phi in enumerate(path_counts(ops, scene, feature_set, points, DEFAULT_PARAMS)):
        reward = reward + theta[i] * phi
    return reward


def body_clearance(ops: Ops, scene: NumericScene, points: tuple[Any, Any, Any]) -> Any:
    """Smooth clearance (m) from the obstacle surface of the tool's boxes and the arm's forearm and
    wrist boxes (:data:`planner.model.arm.ARM`), per TCP sample: one soft minimum over all of them."""
    tool = TOOL.part_distances(ops, points, scene.center)
    arm = ARM.distances(ops, relative(points, scene.base), relative(scene.center, scene.base))
    return soft_min(ops, [d - scene.radius for d in tool + arm], TOOL.softness)


def clearance_margin(ops: Ops, scene: NumericScene) -> Any:
    """The hard clearance margin: ROBOT.margin, or half the clearance at the start or goal if smaller
    (a context may put the tool closer than the margin; the path must still be able to leave). A
    negative end clearance (only the conservative forearm box can overlap there: the tool is refused
    by name) gives 1.5× it, so the path may leave but goes no deeper."""
    margin = ROBOT.margin
    for end in (scene.start, scene.goal):
        q = body_clearance(ops, scene, end)
        margin = ops.minimum(margin, q - 0.5 * ops.abs(q))
    return margin


def reach_slack(ops: Ops, scene: NumericScene) -> Any:
    """How far (m, ≥ 0) the path may leave the gripper-down reach model: 0, or as far as the start
    or goal already lies outside it (a context may start there; the path must still be able to leave)."""
    slack = 0.0
    for end in (scene.start, scene.goal):
        slack = ops.maximum(slack, -GRIPPER_DOWN_REACH.smooth_margin(ops, relative(end, scene.base)))
    return slack


def constraint_values(ops: Ops, scene: NumericScene, points: tuple[Any, Any, Any]) -> tuple[Any, Any, Any]:
    """(the tool and forearm boxes' smooth clearance − margin, the TCP's height above its floor,
    the gripper-down reach margin) per sample; feasible when all three are ≥ 0.

    The TCP's floor keeps the tool's lowest point ROBOT.table_margin above the table (less if the
    start or goal is lower): the spline may dip slightly between samples. The reach margin is
    :data:`planner.model.reach.GRIPPER_DOWN_REACH`'s (its bounds keep 1 cm inside the arm's, which covers
    the spline between samples), so every sample is a pose the arm takes gripper-down.
    """
    q = body_clearance(ops, scene, points)
    reach = GRIPPER_DOWN_REACH.smooth_margin(ops, relative(points, scene.base)) + reach_slack(ops, scene)
    return q - clearance_margin(ops, scene), points[2] - tcp_floor(ops, scene), reach


def tcp_floor(ops: Ops, scene: NumericScene) -> Any:
    """The lowest TCP height (m): the tool's lowest point ROBOT.table_margin above the table, or the
    lower of the start and goal if either is lower still (the path must be able to leave them)."""
    lift = ops.minimum(
        ops.minimum(scene.start[2] - scene.table, scene.goal[2] - scene.table), TOOL.depth + ROBOT.table_margin
    )
    return scene.table + lift


def feasible_samples(ops: Ops, scene: NumericScene, points: tuple[Any, Any, Any], tol: float = 0.0) -> Any:
    """Whether every sample of each candidate meets all constraints (numpy: bool per candidate)."""
    return np.all([g.min(axis=-1) >= -tol for g in constraint_values(ops, scene, points)], axis=0)


def relative(points: tuple[Any, Any, Any], base: tuple[Any, Any, Any]) -> tuple[Any, Any, Any]:
    """Base-relative components of world points (the reach model and the arm are relative to the base)."""
    return points[0] - base[0], points[1] - base[1], points[2] - base[2]


def evaluate_candidates(context: Context, weights: Weights, waypoints: ArrayLike) -> tuple[FloatArray, BoolArray]:
    """Exact J and feasibility of K candidate waypoints (K×3): arrays (K,) and bool (K,)."""
    scene = numeric_scene(context)
    w = np.asarray(waypoints, dtype=float)
    points = spline_points(NumpyOps, scene, (w[:, 0:1], w[:, 1:2], w[:, 2:3]), np.linspace(0, 1, N_SAMPLES))
    reward = exact_reward(NumpyOps, scene, weights.feature_set, weights.path, points)
    feasible: BoolArray = feasible_samples(NumpyOps, scene, points, FEASIBILITY_TOL)
    value: FloatArray = path_value(NumpyOps, scene, points, reward)
    return value, feasible


def path_objective(context: Context, weights: Weights, waypoints: Any) -> float:
    """J at one middle waypoint (3 numbers, or [[x, y, z]]): exactly what the optimiser maximises.

    Example:
        >>> from planner import load_scenario
        >>> j = path_objective(load_scenario("scenario-1"), Weights(), [0.3, 0.0, 0.25])
        >>> bool(np.isfinite(j))
        True
    """
    w = as_array(np.reshape(np.asarray(waypoints, dtype=object), (-1,)), "waypoints", (3,), InvalidInputError)[None, :]
    value, _ = evaluate_candidates(context, weights, w)
    return float(value[0])


@cache
def casadi_functions(feature_set: str) -> tuple[ca.Function, ca.Function]:
    """(objective with gradient, constraints with Jacobian) over p_m, for any scene and θ_HP.

    Inputs: p (3), scene (SCENE_SIZE numbers in scene_vector order), theta (P). Built once per
    feature set: the scene and weights are parameters, so moving the obstacle needs no rebuild.
    """
    # MX (vector ops on the N samples) evaluates about twice as fast as the scalar SX graph here
    p = ca.MX.sym("p", 3)
    scene_v = ca.MX.sym("scene", SCENE_SIZE)
    scene = NumericScene.from_vector(scene_v)
    theta = ca.MX.sym("theta", path_size(feature_set))
    s = ca.DM(np.linspace(0, 1, N_SAMPLES))
    points = spline_points(CasadiOps, scene, (p[0], p[1], p[2]), s)
    value = path_value(CasadiOps, scene, points, exact_reward(CasadiOps, scene, feature_set, theta, points))
    g = ca.vertcat(*constraint_values(CasadiOps, scene, points))
    f = ca.Function("J", [p, scene_v, theta], [value, ca.gradient(value, p)])
    c = ca.Function("g", [p, scene_v, theta], [g, ca.jacobian(g, p)])
    return f, c


def evaluate_multi(context: Context, weights: Weights, waypoints: FloatArray) -> tuple[float, bool]:
    """Exact J and feasibility (collision, table, reach) of one set of m middle waypoints."""
    scene = numeric_scene(context)
    x = sample_path_multi(context, waypoints)
    points = (x[:, 0], x[:, 1], x[:, 2])
    value = path_value(
        NumpyOps, scene, points, exact_reward(NumpyOps, scene, weights.feature_set, weights.path, points)
    )
    return float(value), bool(feasible_samples(NumpyOps, scene, points, FEASIBILITY_TOL))


@cache
def casadi_functions_multi(feature_set: str, m: int) -> tuple[ca.Function, ca.Function]:
    """(J with gradient, per-sample constraints with Jacobian) over the 3m waypoint coordinates."""
    p = ca.MX.sym("p", 3 * m)
    scene_v = ca.MX.sym("scene", SCENE_SIZE)
    scene = NumericScene.from_vector(scene_v)
    theta = ca.MX.sym("theta", path_size(feature_set))
    comps = [(p[3 * i], p[3 * i + 1], p[3 * i + 2]) for i in range(m)]
    points = spline_points_multi(CasadiOps, scene, comps, ca.DM(np.linspace(0, 1, N_SAMPLES)))
    value = path_value(CasadiOps, scene, points, exact_reward(CasadiOps, scene, feature_set, theta, points))
    g = ca.vertcat(*constraint_values(CasadiOps, scene, points))
    return (
        ca.Function("Jm", [p, scene_v, theta], [value, ca.gradient(value, p)]),
        ca.Function("gm", [p, scene_v, theta], [g, ca.jacobian(g, p)]),
    )
