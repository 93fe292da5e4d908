"""Descriptive statistics of one measure: n, mean, sample sd, median, min and max.

``sd`` is the sample standard deviation (``ddof = 1``, as the paper's error bars). A statistic
that cannot be computed is ``None`` with a ``note`` saying why — never NaN — so the JSON stays
valid and a reader sees the n behind every number.

Example:
    >>> describe([6, 7, 5]).to_dict()
    {'n': 3, 'mean': 6.0, 'sd': 1.0, 'median': 6.0, 'min': 5.0, 'max': 7.0}
    >>> describe([4]).to_dict()["note"]
    'sd needs at least 2 values'
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Summary:
    """One measure's descriptive statistics over ``n`` values (``None`` where not computable).

    Example:
        >>> Summary(0, None, None, None, None, None, "no values").to_dict()["mean"] is None
        True
    """

    n: int
    mean: float | None
    sd: float | None
    median: float | None
    min: float | None
    max: float | None
    note: str | None = None

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "n": self.n,
            "mean": self.mean,
            "sd": self.sd,
            "median": self.median,
            "min": self.min,
            "max": self.max,
        }
        if self.note is not None:
            out["note"] = self.note
        return out

    def mean_range(self, digits: int = 2) -> str:
        """The paper's table cell, ``mean [min, max]`` (``–`` without values).

        Example:
            >>> describe([0.09, 0.14, 0.18]).mean_range()
            '0.14 [0.09, 0.18]'
        """
        if self.mean is None or self.min is None or self.max is None:
            return "–"
        return f"{self.mean:.{digits}f} [{self.min:.{digits}f}, {self.max:.{digits}f}]"

    def mean_sd(self, digits: int = 2) -> str:
        """``mean ± sd`` (``mean`` alone when sd is undefined, ``–`` without values).

        Example:
            >>> describe([6, 7, 5]).mean_sd(1)
            '6.0 ± 1.0'
        """
        if self.mean is None:
            return "–"
        return f"{self.mean:.{digits}f}" + ("" if self.sd is None else f" ± {self.sd:.{digits}f}")


def describe(values: Iterable[float]) -> Summary:
    """The :class:`Summary` of ``values`` (non-finite values are a bug upstream and refused)."""
    a = np.asarray(list(values), dtype=float)
    if a.size and not np.all(np.isfinite(a)):
        raise ValueError(f"describe: non-finite values {a[~np.isfinite(a)].tolist()}")
    if a.size == 0:
        return Summary(0, None, None, None, None, None, "no values")
    sd = float(np.std(a, ddof=1)) if a.size > 1 else None
    return Summary(
        n=int(a.size),
        mean=float(np.mean(a)),
        sd=sd,
        median=float(np.median(a)),
        min=float(np.min(a)),
        max=float(np.max(a)),
        note=None if sd is not None else "sd needs at least 2 values",
    )


def finite_or_none(x: float | None) -> float | None:
    """``x`` as a float, or ``None`` for a missing or non-finite value (JSON has no NaN).

    Example:
        >>> finite_or_none(float("nan")), finite_or_none(2)
        (None, 2.0)
    """
    return None if x is None or not math.isfinite(float(x)) else float(x)
