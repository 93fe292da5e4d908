"""Two backends for the same maths: numpy (vectorised over candidates) and casadi (exact gradients).

The feature and trajectory-model code is written once against this small interface. With numpy a
quantity along the path is an array whose LAST axis runs over the N samples (leading axes may run
over candidate waypoints); with casadi it is an N×1 symbolic column. Reductions (``sum``) and
shifts (``diff``, ``pad``) act along the sample axis in both.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np


class NumpyOps:
    """Elementwise maths over numpy arrays; the sample axis is the last one.

    Example:
        >>> NumpyOps.sum(np.array([[1.0, 2.0], [3.0, 4.0]])).tolist()   # one sum per candidate row
        [3.0, 7.0]
    """

    abs = staticmethod(np.abs)
    exp = staticmethod(np.exp)
    log = staticmethod(np.log)
    sqrt = staticmethod(np.sqrt)
    tanh = staticmethod(np.tanh)
    minimum = staticmethod(np.minimum)
    maximum = staticmethod(np.maximum)

    @staticmethod
    def where(condition: Any, a: Any, b: Any) -> Any:
        """``a`` where ``condition`` holds, else ``b`` (elementwise)."""
        return np.where(condition, a, b)

    @staticmethod
    def sum(a: Any) -> Any:
        return np.sum(a, axis=-1)

    @staticmethod
    def diff(a: Any) -> Any:
        return a[..., 1:] - a[..., :-1]

    @staticmethod
    def pad(a: Any) -> tuple[Any, Any]:
        """``(a with a 0 prepended, a with a 0 appended)`` along the sample axis."""
        zero = np.zeros(a.shape[:-1] + (1,), dtype=a.dtype)
        return np.concatenate([zero, a], axis=-1), np.concatenate([a, zero], axis=-1)


class CasadiOps:
    """The same interface over casadi SX/MX columns (N×1): expressions casadi can differentiate.

    Example:
        >>> x = ca.MX.sym("x", 3)
        >>> span = ca.Function("span", [x], [CasadiOps.sum(CasadiOps.diff(x))])   # Σ (x[k+1] − x[k])
        >>> float(span([1.0, 4.0, 9.0]))
        8.0
    """

    abs = staticmethod(ca.fabs)
    exp = staticmethod(ca.exp)
    log = staticmethod(ca.log)
    sqrt = staticmethod(ca.sqrt)
    tanh = staticmethod(ca.tanh)
    minimum = staticmethod(ca.fmin)
    maximum = staticmethod(ca.fmax)

    @staticmethod
    def where(condition: Any, a: Any, b: Any) -> Any:
        return ca.if_else(condition, a, b)

    @staticmethod
    def sum(a: Any) -> Any:
        return ca.sum1(a)

    @staticmethod
    def diff(a: Any) -> Any:
        return a[1:] - a[:-1]

    @staticmethod
    def pad(a: Any) -> tuple[Any, Any]:
        return ca.vertcat(0, a), ca.vertcat(a, 0)


# The backend a function of the shared maths is evaluated with. Its quantities are typed Any: a float or
# numpy array with NumpyOps, a casadi expression with CasadiOps, one duck type no library's typing names.
Ops = type[NumpyOps] | type[CasadiOps]


def safe_norm(ops: Ops, *components: Any) -> Any:
    """√(Σ c² + 1e-12): a Euclidean norm whose gradient stays finite at zero (e.g. at rest)."""
    total = 1e-12
    for c in components:
        total = total + c * c
    return ops.sqrt(total)


def soft_min(ops: Ops, values: list[Any], k: float) -> Any:
    """v₀ − (1/k) log Σ e^{−k (v_i − v₀)}: never above min_i v_i, at most log(n)/k below it (smooth)."""
    total = 0.0
    for v in values:
        total = total + ops.exp(-k * (v - values[0]))
    return values[0] - ops.log(total) / k
