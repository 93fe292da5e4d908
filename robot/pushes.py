"""Pushes during execution: the external force on the hand, estimated and watched for a push.

The force is estimated from the impedance error, as a compliant arm without a force sensor does:
at steady state the controller's spring balances the push, so

    F̂ = K (x − x_ref) + D (ẋ − ẋ_ref)     (N; K, D the controller's translational gains)

:class:`PushDetector` reads F̂ every ``dt`` seconds of motion. A push starts once ‖F̂‖ has stayed
above :data:`PUSH_THRESHOLD_N` for :data:`PUSH_ONSET_S`; it ends at the first sample below it. Its
trace is every sample from the first one above the threshold to the last. Any sample above
:data:`FORCE_LIMIT_N` is over the limit: the caller ends in a hold with one message.

Example:
    >>> d = PushDetector(dt_s=0.01)
    >>> [d.feed(0.01 * i, [0.0, 0.0, 10.0 if 10 <= i < 40 else 0.0]) for i in range(45)].count("ended")
    1
    >>> d.last.time_s, d.last.force_n.shape
    (0.1, (30, 3))
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from planner.arrays import FloatArray
from robot._validate import as_number

# The estimate's noise during an unpushed execution of scenario 1's default plan peaks at 0.41 N
# (10 ms samples, K = 2000 N/m; it is the tracking error, ~0 in a hold): 3 N is 7 times that, well
# below the synthetic people's 20 N and a light touch of the arrows.
PUSH_THRESHOLD_N = 3.0
PUSH_ONSET_S = 0.05  # s above the threshold before it is a push: a knock of the gizmo is not one
# Above the people's 20 N and the drag's 30 N cap (robot.modes.MAX_HAND_FORCE): only a collision,
# or a person fighting the arm, pushes this hard.
FORCE_LIMIT_N = 45.0


@dataclass(frozen=True)
class DetectedPush:
    """One push: it began ``time_s`` seconds into the motion; ``force_n`` is its K×3 trace (N), one row per ``dt_s``."""

    time_s: float
    force_n: FloatArray
    dt_s: float


def estimated_force(
    x: ArrayLike, v: ArrayLike, x_ref: ArrayLike, v_ref: ArrayLike, stiffness: float, damping: float
) -> FloatArray:
    """F̂ = K (x − x_ref) + D (ẋ − ẋ_ref) in newtons (module doc)."""
    a = np.asarray
    out: FloatArray = stiffness * (a(x, dtype=float) - a(x_ref, dtype=float)) + damping * (
        a(v, dtype=float) - a(v_ref, dtype=float)
    )
    return out


class PushDetector:
    """Watches a force sampled every ``dt_s`` seconds for pushes (module doc).

    :meth:`feed` returns ``"started"``, ``"ended"`` (the push is :attr:`last`), ``"over_limit"`` or
    None. A push still going when the motion ends is not reported.
    """

    def __init__(self, dt_s: float, threshold_n: float = PUSH_THRESHOLD_N, onset_s: float = PUSH_ONSET_S) -> None:
        self.dt_s = as_number(dt_s, "dt_s", 1e-4, 1.0)
        self.threshold_n = as_number(threshold_n, "threshold_n", 0.0, FORCE_LIMIT_N)
        self.onset_s = as_number(onset_s, "onset_s", 0.0, 5.0)
        self.last: DetectedPush | None = None
        self._trace: list[FloatArray] = []
        self._since = 0.0

    @property
    def pushing(self) -> bool:
        """Whether a push has started and not yet ended."""
        return len(self._trace) * self.dt_s >= self.onset_s and bool(self._trace)

    def feed(self, time_s: float, force: ArrayLike) -> str | None:
        """One sample of the force (N) at ``time_s`` seconds into the motion."""
        f = np.asarray(force, dtype=float)
        size = float(np.linalg.norm(f))
        if size > FORCE_LIMIT_N:
            self._trace = []
            return "over_limit"
        if size >= self.threshold_n:
            if not self._trace:
                self._since = time_s
            was = self.pushing
            self._trace.append(f.copy())
            return "started" if self.pushing and not was else None
        ended = self.pushing
        if ended:
            self.last = DetectedPush(round(self._since, 9), np.array(self._trace), self.dt_s)
        self._trace = []
        return "ended" if ended else None

    def reset(self) -> None:
        """Forget a push in progress (a new plan starts, or the arm stopped)."""
        self._trace = []
