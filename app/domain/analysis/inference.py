"""Tests on experiment 2's ratings: Friedman over the three trajectories, Wilcoxon signed-rank
pairs with Holm's correction and the matched-pairs rank-biserial correlation (scipy.stats).

- Friedman (``scipy.stats.friedmanchisquare``) over the participants who rated all three; the
  effect size is Kendall's W = χ² / (n (k − 1)).
- Wilcoxon (``scipy.stats.wilcoxon``, two-sided, ``zero_method="wilcox"``: pairs with equal
  ratings are dropped, ``method="auto"``) of optimised vs each dummy; ``effect_size`` is the
  rank-biserial r = (W⁺ − W⁻) / (W⁺ + W⁻) over the non-zero differences (optimised − dummy),
  so r > 0 means the optimised trajectory was rated higher.
- Holm's step-down correction over the comparisons of one scenario.

A test that cannot be computed has ``statistic`` and ``p`` ``None`` and a ``note``.

Example:
    >>> test = friedman([[7, 4, 2], [6, 5, 3], [7, 3, 4]])   # 3 participants x 3 trajectories
    >>> test.n, round(test.statistic, 3), round(test.p, 3), test.note
    (3, 4.667, 0.097, None)
    >>> friedman([[5, 5, 5]] * 4).note
    'all ratings tied'
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from scipy import stats

from app.domain.analysis.describe import finite_or_none

MIN_PARTICIPANTS = 3  # fewer give no meaningful p (a Wilcoxon exact p is ≥ 0.25 at n = 3)


@dataclass(frozen=True)
class TestResult:
    """One test's outcome: ``statistic`` and ``p`` (``None`` with a ``note`` if not computable),
    ``n`` participants, and for pairwise tests the Holm-adjusted ``p_holm`` and ``effect_size``.

    Example:
        >>> TestResult("friedman", None, None, 2, note="needs at least 3 participants").to_dict()
        {'statistic': None, 'p': None, 'n': 2, 'note': 'needs at least 3 participants'}
    """

    test: str
    statistic: float | None
    p: float | None
    n: int
    p_holm: float | None = None
    effect_size: float | None = None
    extra: tuple[tuple[str, Any], ...] = ()
    note: str | None = None

    __test__ = False  # not a pytest test class, whatever its name

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"statistic": self.statistic, "p": self.p, "n": self.n}
        if self.test == "wilcoxon":
            out.update(p_holm=self.p_holm, effect_size=self.effect_size)
        out.update(dict(self.extra))
        if self.note is not None:
            out["note"] = self.note
        return out


def friedman(ratings: Sequence[Sequence[float]]) -> TestResult:
    """Friedman's test on ``ratings`` (one row per participant, one column per trajectory)."""
    n = len(ratings)
    if n < MIN_PARTICIPANTS:
        return TestResult("friedman", None, None, n, note=f"needs at least {MIN_PARTICIPANTS} participants")
    a = np.asarray(ratings, dtype=float)
    k = a.shape[1]
    if np.all(a == a[:, :1]):  # every participant gave one rating to all: no ranks to compare
        return TestResult("friedman", None, None, n, note="all ratings tied")
    result = stats.friedmanchisquare(*a.T)
    chi2 = finite_or_none(result.statistic)
    kendall_w = None if chi2 is None else chi2 / (n * (k - 1))
    return TestResult("friedman", chi2, finite_or_none(result.pvalue), n, extra=(("kendall_w", kendall_w),))


def wilcoxon(x: Sequence[float], y: Sequence[float]) -> TestResult:
    """Wilcoxon signed-rank test of paired ``x`` − ``y`` with the rank-biserial effect size."""
    d = np.asarray(x, dtype=float) - np.asarray(y, dtype=float)
    n, nonzero = int(d.size), int(np.count_nonzero(d))
    extra: tuple[tuple[str, Any], ...] = (("n_nonzero", nonzero),)
    if n < MIN_PARTICIPANTS:
        return TestResult(
            "wilcoxon", None, None, n, extra=extra, note=f"needs at least {MIN_PARTICIPANTS} participants"
        )
    if nonzero == 0:
        return TestResult("wilcoxon", None, None, n, extra=extra, note="all ratings tied")
    result = stats.wilcoxon(x, y, zero_method="wilcox", alternative="two-sided", method="auto")
    return TestResult(
        "wilcoxon",
        finite_or_none(result.statistic),
        finite_or_none(result.pvalue),
        n,
        effect_size=rank_biserial(d),
        extra=extra,
    )


def rank_biserial(differences: Sequence[float] | np.ndarray) -> float | None:
    """Matched-pairs rank-biserial r = (W⁺ − W⁻) / (W⁺ + W⁻), zero differences dropped.

    Example:
        >>> rank_biserial([2, 1, 3, -1]), rank_biserial([0, 0])
        (0.7, None)
    """
    d = np.asarray(differences, dtype=float)
    d = d[d != 0]
    if d.size == 0:
        return None
    ranks = stats.rankdata(np.abs(d))  # ties share their mean rank, as in the test
    plus, minus = float(ranks[d > 0].sum()), float(ranks[d < 0].sum())
    return (plus - minus) / (plus + minus)


def holm(results: dict[str, TestResult]) -> dict[str, TestResult]:
    """Holm-adjusted p values over the computable tests of one family (the others keep ``None``).

    Sorted ascending, the i-th smallest of m p values becomes max over j ≤ i of min(1, (m − j) p₍ⱼ₎).

    Example:
        >>> done = holm({"a": TestResult("wilcoxon", 1.0, 0.01, 9), "b": TestResult("wilcoxon", 2.0, 0.04, 9)})
        >>> done["a"].p_holm, done["b"].p_holm
        (0.02, 0.04)
    """
    ready = sorted(((r.p, name) for name, r in results.items() if r.p is not None), key=lambda t: t[0])
    m, running, adjusted = len(ready), 0.0, {}
    for i, (p, name) in enumerate(ready):
        running = max(running, min(1.0, (m - i) * p))
        adjusted[name] = running
    return {name: replace(r, p_holm=adjusted.get(name)) for name, r in results.items()}
