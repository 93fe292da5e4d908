"""The exact solves' one SLSQP set-up: max J(p) under g(p) ≥ 0, a box and the reach ball.

Both exact stages (one waypoint from a refined seed, :mod:`planner.optimise.local_solve`; m joint
waypoints, :mod:`planner.optimise.multi_waypoint`) solve

    max_p J(p)   s.t.   g(p) ≥ 0,   lo ≤ p ≤ hi,   r² − ‖p_i − c‖² ≥ 0 for each waypoint p_i,

with p the m waypoints flattened (3m, metres), c the shoulder and r the region's reach (m). SLSQP
works in u = (p − start)/scale: in metres J's curvature is ≈ 1e2 and SLSQP starts from an identity
Hessian, so a length unit near 1/√curvature halves the evaluations (the local solve's measured
``SCALE``). The casadi rows and the reach ball go to scipy as ONE constraint block: scipy wraps and
re-checks every block on every iteration.

Example:
    >>> import numpy as np
    >>> end = slsqp_maximise(
    ...     lambda p: (-float(np.sum((p - 0.3) ** 2)), -2 * (p - 0.3)),
    ...     lambda p: (np.zeros(0), np.zeros((0, 3))),
    ...     np.zeros(3), np.full(3, -1.0), np.ones(3), np.zeros(3), 2.0, max_iter=50, ftol=1e-10,
    ... )
    >>> np.round(end, 6).tolist()
    [0.3, 0.3, 0.3]
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.optimize import minimize

from planner.arrays import FloatArray

ValueAndGradient = Callable[[FloatArray], tuple[float, FloatArray]]  # p ↦ (J, ∂J/∂p (3m))
RowsAndJacobian = Callable[[FloatArray], tuple[FloatArray, FloatArray]]  # p ↦ (g (R), ∂g/∂p (R×3m))


def slsqp_maximise(
    value: ValueAndGradient,
    rows: RowsAndJacobian,
    start: FloatArray,
    lo: FloatArray,
    hi: FloatArray,
    centre: FloatArray,
    reach: float,
    *,
    max_iter: int,
    ftol: float,
    scale: float = 1.0,
) -> FloatArray:
    """SLSQP's end p (3m, clipped to the box) from ``start``; the caller checks its feasibility.

    ``lo``/``hi`` bound one waypoint (3) and apply to each; ``centre`` (3) and ``reach`` (m) make the
    ball; ``scale`` (m) is the solver's unit of length (module doc).
    """
    start = np.asarray(start, dtype=float).ravel()
    m = start.size // 3
    lower, upper = np.tile(lo, m), np.tile(hi, m)

    def at(u: FloatArray) -> FloatArray:
        p: FloatArray = start + scale * u
        return p

    def ball(u: FloatArray) -> tuple[FloatArray, FloatArray]:
        offset = at(u).reshape(m, 3) - centre
        jac = np.zeros((m, 3 * m))
        for i in range(m):
            jac[i, 3 * i : 3 * i + 3] = -2 * scale * offset[i]
        return reach**2 - np.sum(offset**2, axis=1), jac

    def negative(u: FloatArray) -> tuple[float, FloatArray]:
        j, grad = value(at(u))
        return -j, -scale * np.asarray(grad, dtype=float).ravel()

    constraints = {
        "type": "ineq",
        "fun": lambda u: np.append(rows(at(u))[0], ball(u)[0]),
        "jac": lambda u: np.vstack((scale * rows(at(u))[1], ball(u)[1])),
    }
    res = minimize(
        negative,
        np.zeros_like(start),
        jac=True,
        method="SLSQP",
        bounds=list(zip((lower - start) / scale, (upper - start) / scale, strict=True)),
        constraints=constraints,
        options={"maxiter": max_iter, "ftol": ftol},
    )
    end: FloatArray = np.clip(at(res.x), lower, upper)
    return end
