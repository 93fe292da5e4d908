"""Human preference features φ_P (path) and φ_V (velocity), and their normalised counts Φ.

Path features per sample x_k (h = height above the table, d = distance to the obstacle centre,
S = signed lateral distance to the vertical plane through the obstacle centre parallel to
start→goal, positive on the side far from the robot, q = d − r = clearance from the surface):

- ``height``            φ_h = 1 / (1 + e^{−λ(h − h₀)})       (paper: sigmoid, 'low' → 'high')
- ``obstacle_distance`` φ_d = e^{−β d²}                        (paper: 'close' → 'far')
- ``obstacle_side``     φ_s = 2 / (1 + e^{γS}) − 1 ∈ [−1, 1]   (paper: +1 close side, −1 far side)
- ``height_rbf``        e^{−((h − c_j)/w_h)²} for centres c_j  (extended set: "about 25 cm high")
- ``clearance_rbf``     e^{−((q − c_j)/w_q)²} for centres c_j  (extended set: "about 8 cm away")
- ``passing_side``      φ_s, averaged near the closest approach  (extended set: the side where it passes)

Distances are measured from the TCP, not from the gripper envelope (:mod:`planner.model.tool`): the TCP
is where the carried object is and what a demonstration records, so it is what a person places
relative to the obstacle; keeping the hand off it is the robot's job, a hard constraint (like the
table) in :mod:`planner.reward.objective`. One distance per sample also keeps every feature smooth and
tabulable in 1-D for screening, where a min over boxes would add kinks and depend on the heading.
A demonstrator cannot push the hand through the obstacle, so "close" means as close as it allows.

Normalisation (the paper sums over N samples): Φ_P is the arc-length-weighted MEAN of φ_P along
the path, ∫φ dl / ∫dl, with trapezoid weights on the polyline. Every count then lies in [0, 1]
(side: [−1, 1]) whatever the sampling, so one learning rate α ≈ 1 serves every feature.

Velocity features: the path is cut into M segments of equal arc length; a segment's mean speed v̄
(its length over the time spent in it) is mapped onto n = 9 RBFs ψ_j = e^{−((v̄ − c_j)/w_v)²}.
Segments whose mid-point lies within d_c of the obstacle centre feed the ``near`` bin, the others
the ``far`` bin; Φ_V of a bin is the mean of ψ over its segments, and an empty bin takes the mean
over all segments of that trajectory (the paper's mean imputation).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from planner._ops import NumpyOps, Ops, safe_norm
from planner.arrays import BoolArray, FloatArray
from planner.exceptions import InvalidWeightsError
from planner.model.context import Context
from planner.model.scene import NumericScene, numeric_scene
from planner.model.trajectory import Trajectory, cumulative_arc_length

FEATURE_SETS = ("rbf", "paper")
SCALAR_FEATURES = ("height", "obstacle_distance", "obstacle_side", "passing_side")
DEFAULT_FEATURE_SET = "rbf"  # the paper's monotone sigmoid cannot say "about 25 cm" (see module doc)
# d_c (m): a velocity segment whose mid-point lies closer than this to the obstacle centre is "near"
NEAR_DISTANCE_M = 0.225


@dataclass(frozen=True)
class FeatureParams:
    """Shape parameters of the features (SI units). Defaults are chosen for table-top carrying.

    Example:
        >>> FeatureParams().n_velocity
        9
    """

    height_slope: float = 20.0  # λ in 1/m: the sigmoid spans ≈ 0.05–0.35 m around h₀
    height_center: float = 0.20  # h₀ in m: a 'medium' carrying height
    distance_shape: float = 20.0  # β in 1/m²: φ_d falls below 0.05 at ≈ 0.39 m from the centre
    side_shape: float = 10.0  # γ in 1/m: |φ_s| = 0.76 at 20 cm, still active across the table
    # RBF width = spacing (neighbours overlap at e^-1). Narrow on purpose: one coactive step leaves
    # θ ≈ K(·, demo) − K(·, plan) whose peak overshoots the demonstrated value by ≈ a kernel width.
    height_centers: tuple[float, ...] = tuple(np.round(np.arange(0.0, 0.551, 0.025), 3))
    height_width: float = 0.025
    clearance_centers: tuple[float, ...] = tuple(np.round(np.arange(0.0, 0.301, 0.025), 3))
    clearance_width: float = 0.025
    pass_scale: float = 0.015  # κ in m: passing_side weighs samples within ≈ 1.5 cm of the closest approach
    pass_side_shape: float = 100.0  # 1/m: saturated 3 cm off the plane, so it says which side, not how far
    speed_centers: tuple[float, ...] = tuple(np.round(np.linspace(0.05, 0.45, 9), 3))
    speed_width: float = 0.05
    near_distance: float = NEAR_DISTANCE_M  # d_c in m from the obstacle centre
    n_segments: int = 16  # M: N_SAMPLES / M = 5 samples per segment

    @property
    def n_velocity(self) -> int:
        return len(self.speed_centers)


DEFAULT_PARAMS = FeatureParams()


def path_layout(feature_set: str, params: FeatureParams = DEFAULT_PARAMS) -> tuple[tuple[str, int], ...]:
    """(name, length) of each path feature block, in vector order; length 1 is a scalar."""
    base = (("height", 1), ("obstacle_distance", 1), ("obstacle_side", 1))
    if feature_set == "paper":
        return base
    if feature_set == "rbf":
        return base + (
            ("height_rbf", len(params.height_centers)),
            ("clearance_rbf", len(params.clearance_centers)),
            ("passing_side", 1),
        )
    raise InvalidWeightsError("feature_set", f"unknown {feature_set!r} (known: {', '.join(FEATURE_SETS)})")


def path_size(feature_set: str, params: FeatureParams = DEFAULT_PARAMS) -> int:
    return sum(n for _, n in path_layout(feature_set, params))


def height_terms(ops: Ops, h: Any, feature_set: str, params: FeatureParams = DEFAULT_PARAMS) -> list[Any]:
    """Features of the height above the table h (m): the sigmoid, then the RBFs ("rbf" set)."""
    out = [1.0 / (1.0 + ops.exp(-params.height_slope * (h - params.height_center)))]
    if feature_set == "rbf":
        out += [ops.exp(-(((h - cj) / params.height_width) ** 2)) for cj in params.height_centers]
    return out


def distance_terms(
    ops: Ops, d: Any, radius: Any, feature_set: str, params: FeatureParams = DEFAULT_PARAMS
) -> list[Any]:
    """Features of the distance d (m) to the obstacle centre: e^{−βd²}, then clearance RBFs."""
    out = [ops.exp(-params.distance_shape * d * d)]
    if feature_set == "rbf":
        q = d - radius
        out += [ops.exp(-(((q - cj) / params.clearance_width) ** 2)) for cj in params.clearance_centers]
    return out


def side_term(ops: Ops, lateral: Any, params: FeatureParams = DEFAULT_PARAMS, shape: float | None = None) -> Any:
    """The obstacle-side feature 2/(1 + e^{γS}) − 1 of the signed lateral distance S (m, + far side)."""
    return 2.0 / (1.0 + ops.exp((params.side_shape if shape is None else shape) * lateral)) - 1.0


_PASS_EXPONENT_CAP = 600.0  # e^{-600} ≈ 1e-261: far above float64's smallest normal, so Σ weights > 0


def pass_weights(
    ops: Ops, scene: NumericScene, points: tuple[Any, Any, Any], params: FeatureParams = DEFAULT_PARAMS
) -> Any:
    """Arc-length weights × e^{−q/κ} (q = clearance): they concentrate where the path passes the obstacle.

    ``passing_side`` is φ_s averaged with these weights. The paper's side feature is averaged along
    the whole path, so where start and goal already lie on one side a far-side pass moves it
    little and later corrections can wash it out; this one sees the pass itself, in [−1, 1]
    however close it is (the normalisation cancels the scale of e^{−q/κ}, which cannot underflow
    on table-top distances).
    """
    _, d, _ = sample_geometry(ops, scene, points)
    # capped exponent: beyond 600 κ (9 m) e^{−q/κ} would underflow to 0 on every sample and Φ_s be 0/0
    return arc_weights(ops, points) * ops.exp(-ops.minimum((d - scene.radius) / params.pass_scale, _PASS_EXPONENT_CAP))


def term_groups(feature_set: str, params: FeatureParams = DEFAULT_PARAMS) -> tuple[list[int], list[int], int]:
    """Flat indices of the height terms, the distance terms and the side term."""
    n_h = len(params.height_centers) if feature_set == "rbf" else 0
    n_c = len(params.clearance_centers) if feature_set == "rbf" else 0
    height = [0] + list(range(3, 3 + n_h))
    distance = [1] + list(range(3 + n_h, 3 + n_h + n_c))
    return height, distance, 2


def sample_geometry(ops: Ops, scene: NumericScene, points: tuple[Any, Any, Any]) -> tuple[Any, Any, Any]:
    """(height above the table, distance to the obstacle centre, signed lateral distance S)."""
    px, py, pz = points
    c, n = scene.center, scene.normal
    d = safe_norm(ops, px - c[0], py - c[1], pz - c[2])
    return pz - scene.table, d, (px - c[0]) * n[0] + (py - c[1]) * n[1]


def sample_features(
    ops: Ops,
    scene: NumericScene,
    feature_set: str,
    points: tuple[Any, Any, Any],
    params: FeatureParams = DEFAULT_PARAMS,
) -> list[Any]:
    """Per-sample path features φ_P (one array per feature, in :func:`path_layout` order)."""
    h, d, lateral = sample_geometry(ops, scene, points)
    hs = height_terms(ops, h, feature_set, params)
    ds = distance_terms(ops, d, scene.radius, feature_set, params)
    side = side_term(ops, lateral, params)
    out = [hs[0], ds[0], side] + hs[1:] + ds[1:]
    if feature_set != "rbf":
        return out
    # passing_side: a steep φ_s (saturated once clear of the plane) counted with pass_weights
    return out + [side_term(ops, lateral, params, params.pass_side_shape)]


def arc_weights(ops: Ops, points: tuple[Any, Any, Any]) -> Any:
    """Trapezoid arc-length weights: half the length of the polyline segments on either side."""
    seg = safe_norm(ops, *(ops.diff(p) for p in points))
    before, after = ops.pad(seg)
    return 0.5 * (before + after)


def path_counts(
    ops: Ops,
    scene: NumericScene,
    feature_set: str,
    points: tuple[Any, Any, Any],
    params: FeatureParams = DEFAULT_PARAMS,
) -> list[Any]:
    """Φ_P: arc-length-weighted means of :func:`sample_features` (``passing_side``: :func:`pass_weights`)."""
    w = arc_weights(ops, points)
    total = ops.sum(w)
    phis = sample_features(ops, scene, feature_set, points, params)
    if feature_set != "rbf":
        return [ops.sum(w * phi) / total for phi in phis]
    wp = pass_weights(ops, scene, points, params)
    return [ops.sum(w * phi) / total for phi in phis[:-1]] + [ops.sum(wp * phis[-1]) / ops.sum(wp)]


def path_features(
    context: Context, x: ArrayLike, feature_set: str = DEFAULT_FEATURE_SET, params: FeatureParams = DEFAULT_PARAMS
) -> FloatArray:
    """Per-sample path features of an N×3 position array (m): an N×P matrix (P = :func:`path_size`)."""
    p = np.asarray(x, dtype=float)
    phis = sample_features(NumpyOps, numeric_scene(context), feature_set, (p[:, 0], p[:, 1], p[:, 2]), params)
    return np.stack(phis, axis=-1)


def speed_rbf(speed: ArrayLike, params: FeatureParams = DEFAULT_PARAMS) -> FloatArray:
    """ψ_j(v̄) for each speed (m/s): an array of shape speed.shape + (n,)."""
    c = np.asarray(params.speed_centers, dtype=float)
    psi: FloatArray = np.exp(-(((np.asarray(speed, dtype=float)[..., None] - c) / params.speed_width) ** 2))
    return psi


def velocity_features(speeds: ArrayLike, near: ArrayLike, params: FeatureParams = DEFAULT_PARAMS) -> FloatArray:
    """Φ_V as a 2×n array (row 0 ``near``, row 1 ``far``) from segment mean speeds (m/s) and bin flags."""
    psi = speed_rbf(speeds, params)
    is_near = np.asarray(near, dtype=bool)
    overall = psi.mean(axis=0)  # imputation value for an empty bin
    rows = [psi[mask].mean(axis=0) if mask.any() else overall for mask in (is_near, ~is_near)]
    return np.stack(rows)


def segments(
    context: Context, trajectory: Trajectory, params: FeatureParams = DEFAULT_PARAMS
) -> tuple[FloatArray, BoolArray]:
    """(mean speed in m/s, near-bin flag) of the M equal-arc-length segments of a trajectory."""
    s = cumulative_arc_length(trajectory.x)
    bounds, near = segment_bins(context, trajectory.x, s, params)
    t_bounds = np.interp(bounds, s, trajectory.t)
    speeds = np.diff(bounds) / np.maximum(np.diff(t_bounds), 1e-9)
    return speeds, near


def segment_bins(
    context: Context, x: FloatArray, s: FloatArray, params: FeatureParams = DEFAULT_PARAMS
) -> tuple[FloatArray, BoolArray]:
    """(M + 1 segment boundaries as arc lengths in m, M near-bin flags) of the polyline ``x`` (N×3, m).

    ``s`` is :func:`cumulative_arc_length` of ``x``. The M = ``params.n_segments`` segments have
    equal arc length; a segment is *near* when its mid-point lies within d_c =
    ``params.near_distance`` of the obstacle centre.
    """
    bounds = np.linspace(0.0, s[-1], params.n_segments + 1)
    mids = 0.5 * (bounds[1:] + bounds[:-1])
    centre = np.stack([np.interp(mids, s, x[:, i]) for i in range(3)], axis=-1)
    near = np.linalg.norm(centre - context.obstacle_center, axis=1) < params.near_distance
    return bounds, near


def feature_vectors(
    context: Context,
    trajectory: Trajectory,
    feature_set: str = DEFAULT_FEATURE_SET,
    params: FeatureParams = DEFAULT_PARAMS,
) -> tuple[FloatArray, FloatArray]:
    """(Φ_P as a flat vector, Φ_V as a 2×n array) of a trajectory, normalised as described above."""
    x = trajectory.x
    phi_p = path_counts(NumpyOps, numeric_scene(context), feature_set, (x[:, 0], x[:, 1], x[:, 2]), params)
    flat = np.concatenate([np.atleast_1d(np.asarray(v, dtype=float)) for v in phi_p])
    speeds, near = segments(context, trajectory, params)
    return flat, velocity_features(speeds, near, params)


def feature_counts(
    context: Context,
    trajectory: Trajectory | Mapping[str, Any],
    feature_set: str = DEFAULT_FEATURE_SET,
    params: FeatureParams = DEFAULT_PARAMS,
) -> dict[str, Any]:
    """Φ of a trajectory in the JSON shape of the weights (``{"path": {...}, "velocity": {...}}``).

    Example:
        >>> from planner import load_scenario
        >>> ctx = load_scenario("scenario-1")
        >>> line = Trajectory(t=np.linspace(0, 5, 80), x=np.linspace(ctx.start, ctx.goal, 80))
        >>> sorted(feature_counts(ctx, line, "paper")["path"])
        ['height', 'obstacle_distance', 'obstacle_side']
    """
    if not isinstance(trajectory, Trajectory):
        trajectory = Trajectory.from_dict(trajectory)
    flat, vel = feature_vectors(context, trajectory, feature_set, params)
    return {
        "path": unflatten_path(flat, feature_set, params),
        "velocity": {"near": vel[0].tolist(), "far": vel[1].tolist()},
    }


def unflatten_path(flat: ArrayLike, feature_set: str, params: FeatureParams = DEFAULT_PARAMS) -> dict[str, Any]:
    """Split a flat path vector into the named JSON blocks (scalars stay scalars)."""
    values = np.asarray(flat, dtype=float)
    out: dict[str, Any] = {}
    i = 0
    for name, n in path_layout(feature_set, params):
        block = values[i : i + n]
        out[name] = float(block[0]) if name in SCALAR_FEATURES else block.tolist()
        i += n
    return out
