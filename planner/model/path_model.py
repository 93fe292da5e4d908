"""The trajectory model ξ = f(p, t_P): a clamped cubic spline through [start, p_m, goal].

The paper interpolates its waypoints with MATLAB's minimum-acceleration clothoid trajectories; a
clamped cubic spline is the interpolant that minimises ∫‖ẍ‖² dt among all C² curves through the
waypoints with zero end velocities, so it is the exact minimum-acceleration counterpart. Knot times
follow the paper, t_P = t_g·[0, τ, 1] with τ = D(p_m)/D(p_g) (D = distance from the start), which
makes the model move at a roughly constant speed so uniform-time samples are evenly spread.
τ is clipped to [TAU_MIN, TAU_MAX]: the raw fraction exceeds 1 whenever the waypoint lies
farther from the start than the goal does, and the spline degenerates as τ → 0 or 1.

The richer model: a clamped cubic spline through [start, p_1 … p_m, goal], m ≥ 2. More waypoints
let a path hold a height or hug an obstacle over a longer stretch. Knot times generalise the
paper's fraction as cumulative chord lengths, t_i = Σ_{j<i}(L_j + ε) / Σ_j(L_j + ε) with L_j the
distance between consecutive points (ε = ``KNOT_FLOOR`` = 1 cm keeps pieces from collapsing when
two waypoints meet). The interior knot velocities solve the clamped spline's tridiagonal C² system
(Thomas algorithm, written once for numpy and casadi), with v = 0 at start and goal.

A moving start (a re-plan while the arm moves: the context's ``start_velocity`` v₀ ≠ 0) clamps the
spline's start tangent instead, dx/ds(0) = m₀ = v₀·D/max(‖v₀‖, ``TANGENT_SPEED``) (s: normalised
time, D = ‖goal − start‖): the path leaves along the arm's motion, which the velocity stage then
times to start at ‖v₀‖, so position and velocity carry on without a jump. A motion at constant
speed over about D has ‖dx/ds‖ ≈ D; slower starts get a shorter tangent, so a creeping arm bends the
path less. With a start tangent the middle knot's velocity gains −(1 − τ)m₀/2 (the C² condition).

Example:
    >>> from planner import load_scenario
    >>> x = sample_path_multi(load_scenario("scenario-2"), [[0.4, 0.1, 0.3], [0.5, -0.1, 0.3]])
    >>> x.shape
    (80, 3)
"""

from __future__ import annotations

from typing import Any

import numpy as np

from planner._ops import NumpyOps, Ops, safe_norm
from planner.arrays import FloatArray
from planner.exceptions import InvalidInputError
from planner.model.context import Context
from planner.model.scene import NumericScene, numeric_scene
from planner.model.trajectory import N_SAMPLES

TAU_MIN, TAU_MAX = 0.1, 0.9  # keeps both spline pieces at least 10 % of the duration
TAU_BAND = 0.05  # half-width of the rounded corners of the clip
KNOT_FLOOR = 0.01  # m added to every chord length of the m-waypoint spline (ε above)
TANGENT_SPEED = 0.15  # m/s: a start this fast gets the full-length tangent (the arm's default carrying speed)


def time_fraction(ops: Ops, scene: NumericScene, waypoint: tuple[Any, Any, Any]) -> Any:
    """τ = clip(‖p_m − start‖ / ‖goal − start‖, TAU_MIN, TAU_MAX), with C¹-rounded corners.

    A hard clip puts a concave kink into J along the sphere where it starts to bind, and
    optimisers stall on it; rounding each corner over ±TAU_BAND keeps J smooth (works for both
    backends).
    """
    r = safe_norm(ops, *(w - s for w, s in zip(waypoint, scene.start, strict=True))) / scene.span
    b = TAU_BAND
    hi = ops.where(r >= TAU_MAX + b, TAU_MAX + 0.0 * r, r - (r - (TAU_MAX - b)) ** 2 / (4 * b))
    hi = ops.where(r <= TAU_MAX - b, r, hi)
    return ops.where(
        r <= TAU_MIN - b, TAU_MIN + 0.0 * r, ops.where(r < TAU_MIN + b, r + (TAU_MIN + b - r) ** 2 / (4 * b), hi)
    )


def spline_points(ops: Ops, scene: NumericScene, waypoint: tuple[Any, Any, Any], s: Any) -> tuple[Any, Any, Any]:
    """Positions (x, y, z components) of the model at normalised times ``s`` ∈ [0, 1].

    ``waypoint`` holds the three coordinates of p_m (numpy arrays of shape (K, 1) for K candidates,
    or casadi scalars); ``s`` is a numpy array (N,) or a casadi column. With v₀ = v₂ = 0 the C²
    condition at the middle knot gives its velocity v₁ = 1.5·[(1−τ)(p₁−p₀)/τ + τ(p₂−p₁)/(1−τ)],
    so for a given τ every sample is a fixed blend c₀p₀ + c₁p₁ + c₂p₂ of the three waypoints: the
    blend weights are computed once and shared by the three coordinates.
    """
    tau = time_fraction(ops, scene, waypoint)
    c0, c1, c2 = spline_basis(ops, tau, s)
    out = tuple(c0 * p0 + c1 * p1 + c2 * p2 for p0, p1, p2 in zip(scene.start, waypoint, scene.goal, strict=True))
    tangent = start_tangent(ops, scene)
    if tangent is None:
        return out
    ct = tangent_basis(ops, tau, s)
    return out[0] + ct * tangent[0], out[1] + ct * tangent[1], out[2] + ct * tangent[2]


def start_tangent(ops: Ops, scene: NumericScene) -> tuple[Any, Any, Any] | None:
    """m₀ = v₀·D/max(‖v₀‖, TANGENT_SPEED) (m per unit normalised time), or None for a numeric start at rest.

    Example:
        >>> from planner import load_scenario
        >>> ctx = load_scenario("scenario-1").replace(start_velocity=[0.3, 0.0, 0.0])
        >>> [round(float(c), 2) for c in start_tangent(NumpyOps, numeric_scene(ctx))]
        [1.08, 0.0, 0.0]
    """
    v = scene.velocity
    if all(isinstance(c, (int, float, np.floating)) and c == 0 for c in v):
        return None  # at rest: the paper's spline, with nothing added
    scale = scene.span / ops.maximum(safe_norm(ops, *v), TANGENT_SPEED)
    return v[0] * scale, v[1] * scale, v[2] * scale


def tangent_basis(ops: Ops, tau: Any, s: Any) -> Any:
    """Blend weight of the start tangent m₀ at times ``s``: directly in the first piece, and through
    the middle knot's velocity (∂v₁/∂m₀ = −(1 − τ)/2) in both."""
    b = -0.5 * (1.0 - tau)
    first = s < tau
    u = ops.where(first, s / tau, (s - tau) / (1.0 - tau))
    return ops.where(first, tau * (_h10(u) + _h11(u) * b), _h10(u) * (1.0 - tau) * b)


def spline_basis(ops: Ops, tau: Any, s: Any) -> tuple[Any, Any, Any]:
    """Blend weights (c₀, c₁, c₂) of start, p_m and goal at times ``s`` for knot fraction τ."""
    a0 = -1.5 * (1.0 - tau) / tau  # v₁ = a0·p₀ + a1·p₁ + a2·p₂
    a2 = 1.5 * tau / (1.0 - tau)
    a1 = -(a0 + a2)
    first = s < tau
    u = ops.where(first, s / tau, (s - tau) / (1.0 - tau))
    h00, h01 = _h00(u), _h01(u)
    k1 = _h11(u) * tau  # scales v₁ in the first piece
    k2 = _h10(u) * (1.0 - tau)  # and in the second
    c0 = ops.where(first, h00 + k1 * a0, k2 * a0)
    c1 = ops.where(first, h01 + k1 * a1, h00 + k2 * a1)
    c2 = ops.where(first, k1 * a2, h01 + k2 * a2)
    return c0, c1, c2


def sample_path(context: Context, waypoint: FloatArray, n: int = N_SAMPLES) -> FloatArray:
    """The model's N×3 positions at uniform normalised time, for one middle waypoint (metres).

    Example:
        >>> from planner import load_scenario
        >>> x = sample_path(load_scenario("scenario-1"), np.array([0.3, 0.0, 0.25]))
        >>> x.shape, bool(abs(x[0] - [0.45, 0.5, 0.1]).max() < 1e-12)
        ((80, 3), True)
    """
    w = np.asarray(waypoint, dtype=float).reshape(3, 1, 1)
    px, py, pz = spline_points(NumpyOps, numeric_scene(context), (w[0], w[1], w[2]), np.linspace(0, 1, n))
    return np.stack([px[0], py[0], pz[0]], axis=-1)


def _h00(u: Any) -> Any:
    return (2 * u - 3) * u * u + 1


def _h10(u: Any) -> Any:
    return ((u - 2) * u + 1) * u


def _h01(u: Any) -> Any:
    return (3 - 2 * u) * u * u


def _h11(u: Any) -> Any:
    return (u - 1) * u * u


def spline_points_multi(
    ops: Ops, scene: NumericScene, waypoints: list[tuple[Any, Any, Any]], s: Any
) -> tuple[Any, Any, Any]:
    """Positions (x, y, z components) at normalised times ``s`` for m middle waypoints."""
    pts = [tuple(scene.start), *waypoints, tuple(scene.goal)]
    chords = [
        safe_norm(ops, *(a - b for a, b in zip(pts[i + 1], pts[i], strict=True))) + KNOT_FLOOR
        for i in range(len(pts) - 1)
    ]
    total = chords[0]
    for c in chords[1:]:
        total = total + c
    h = [c / total for c in chords]  # piece durations, summing to 1
    knots = [0.0]
    for hi in h[:-1]:
        knots.append(knots[-1] + hi)
    m = len(waypoints)
    tangent = start_tangent(ops, scene)
    # Thomas algorithm for h_i v_{i-1} + 2(h_{i-1} + h_i) v_i + h_{i-1} v_{i+1} = rhs_i, v_0 = m₀, v_{m+1} = 0
    cp: list[Any] = []
    denoms: list[Any] = []
    for i in range(1, m + 1):
        denom = 2 * (h[i - 1] + h[i]) - (h[i] * cp[-1] if cp else 0.0)
        denoms.append(denom)
        cp.append(h[i - 1] / denom)
    out = []
    for axis in range(3):
        p = [q[axis] for q in pts]
        v0 = 0.0 if tangent is None else tangent[axis]
        dp: list[Any] = []
        for i in range(1, m + 1):
            rhs = 3 * (h[i] * (p[i] - p[i - 1]) / h[i - 1] + h[i - 1] * (p[i + 1] - p[i]) / h[i])
            dp.append((rhs - (h[i] * dp[-1] if dp else h[1] * v0)) / denoms[i - 1])
        v = [v0] + [0.0] * (m + 1)
        for i in range(m, 0, -1):
            v[i] = dp[i - 1] - cp[i - 1] * v[i + 1]
        result = None
        for i in range(m + 1):
            u = (s - knots[i]) / h[i]
            piece = _h00(u) * p[i] + _h10(u) * h[i] * v[i] + _h01(u) * p[i + 1] + _h11(u) * h[i] * v[i + 1]
            result = piece if result is None else ops.where(s >= knots[i], piece, result)
        out.append(result)
    return out[0], out[1], out[2]


def sample_path_multi(context: Context, waypoints: FloatArray, n: int = N_SAMPLES) -> FloatArray:
    """The model's n×3 positions at uniform normalised time for an m×3 array of middle waypoints."""
    w = as_waypoints(waypoints)
    comps = [(np.array([[x]]), np.array([[y]]), np.array([[z]])) for x, y, z in w]
    px, py, pz = spline_points_multi(NumpyOps, numeric_scene(context), comps, np.linspace(0, 1, n))
    return np.stack([np.ravel(px), np.ravel(py), np.ravel(pz)], axis=-1)


def as_waypoints(waypoints: Any) -> FloatArray:
    w = np.asarray(waypoints, dtype=float)
    if w.ndim != 2 or w.shape[1] != 3 or w.shape[0] < 1 or not np.all(np.isfinite(w)):
        raise InvalidInputError("waypoints", f"expected an m×3 array of finite numbers, got shape {w.shape}")
    return w
