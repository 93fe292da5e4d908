"""How a person's hand moves: overlapping minimum-jerk submovements, tremor and an irregular clock.

A hand carrying an object through via points v_0 … v_n is modelled as the sum of n minimum-jerk
submovements (Flash & Hogan 1985; superposition: Flash & Henis 1991):

    x(t) = v_0 + Σ_i (v_{i+1} − v_i) · σ((t − t_i) / D_i),   σ(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on [0, 1]

(σ = 0 before, 1 after). Submovement i lasts D_i = ‖v_{i+1} − v_i‖ / u_i (u_i its mean speed in
m/s, never under ``MIN_DURATION_S``) and starts ``overlap`` · D_{i−1} after the previous one, plus
a pause where the person hesitates. Overlapping submovements blend into rounded corners: the hand
cuts them instead of passing through every via point, the speed dips between submovements, and a
pause shows as a near-stop — none of which the planner's clamped splines (planner.model.path_model) do.

On top of the motion a physiological tremor (8–12 Hz, Elble 1996) of a fraction of a millimetre
per axis, and a sensor clock that ticks irregularly at 20–100 Hz.

Example:
    >>> import numpy as np
    >>> via = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.1, 0.1, 0.0]])
    >>> moves = submovements(via, speeds=[0.1, 0.1], overlap=0.6)
    >>> [round(m.onset, 2) for m in moves], [round(m.duration, 2) for m in moves]
    ([0.0, 0.6], [1.0, 1.0])
    >>> x = hand_position(moves, via[0], np.array([0.0, 1.6]))
    >>> np.round(x, 3).tolist()   # at rest at the start, arrived at the last via point
    [[0.0, 0.0, 0.0], [0.1, 0.1, 0.0]]
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from planner.arrays import FloatArray

MIN_DURATION_S = 0.25  # s: even a tiny corrective movement takes a quarter second
TREMOR_HZ = (8.0, 12.0)  # physiological tremor band
CLOCK_STEP_S = (0.01, 0.05)  # s between samples: an irregular 20–100 Hz stream


@dataclass(frozen=True)
class Submovement:
    """One minimum-jerk stroke: ``displacement`` (m, 3 values) from ``onset`` (s) over ``duration`` (s).

    Its contribution at time t is displacement · σ((t − onset) / duration) (module doc).

    Example:
        >>> m = Submovement(np.array([0.2, 0.0, 0.0]), onset=1.0, duration=2.0)
        >>> round(float(m.position(np.array([2.0]))[0, 0]), 3), m.end   # half-way: half the stroke
        (0.1, 3.0)
    """

    displacement: FloatArray
    onset: float
    duration: float

    @property
    def end(self) -> float:
        """When the stroke is complete (s)."""
        return self.onset + self.duration

    def position(self, t: FloatArray) -> FloatArray:
        """The stroke's displacement so far at times ``t`` (s): an array (len(t), 3) in metres."""
        tau = np.clip((np.asarray(t, dtype=float) - self.onset) / self.duration, 0.0, 1.0)
        shape = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
        out: FloatArray = shape[:, None] * self.displacement[None, :]
        return out


def submovements(
    via: ArrayLike, speeds: Sequence[float], overlap: float, pauses: Sequence[float] | None = None
) -> list[Submovement]:
    """The strokes from via point i to i + 1 (via: (n+1)×3 m; ``speeds``: n mean speeds, m/s).

    Stroke i starts ``overlap`` (0–1] of stroke i−1's duration after it, plus ``pauses[i]`` seconds.
    """
    points = np.asarray(via, dtype=float)
    hold = [0.0] * len(speeds) if pauses is None else list(pauses)
    out: list[Submovement] = []
    onset = 0.0
    for i, speed in enumerate(speeds):
        step = points[i + 1] - points[i]
        duration = max(float(np.linalg.norm(step)) / speed, MIN_DURATION_S)
        if out:
            onset = out[-1].onset + overlap * out[-1].duration
        onset += hold[i]
        out.append(Submovement(step, onset, duration))
    return out


def hand_position(moves: Sequence[Submovement], origin: ArrayLike, t: FloatArray) -> FloatArray:
    """Σ of the strokes at times ``t`` (s) from ``origin`` (m): an array (len(t), 3) in metres."""
    x = np.tile(np.asarray(origin, dtype=float), (len(t), 1))
    for m in moves:
        x += m.position(t)
    return x


def tremor(t: FloatArray, amplitude_m: float, rng: np.random.Generator) -> FloatArray:
    """Physiological tremor at times ``t``: per axis a sinusoid of ``amplitude_m`` (m) in the 8–12 Hz band."""
    freq = rng.uniform(*TREMOR_HZ, size=3)
    phase = rng.uniform(0.0, 2 * np.pi, size=3)
    out: FloatArray = amplitude_m * np.sin(2 * np.pi * freq[None, :] * np.asarray(t)[:, None] + phase[None, :])
    return out


def sensor_clock(duration_s: float, rng: np.random.Generator) -> FloatArray:
    """Sample times from 0 to ``duration_s`` (s), spaced irregularly by 10–50 ms (the last one exact)."""
    n = int(np.ceil(duration_s / CLOCK_STEP_S[0])) + 2
    stamps = np.concatenate([[0.0], np.cumsum(rng.uniform(*CLOCK_STEP_S, size=n))])
    inner = stamps[stamps < duration_s]
    return np.append(inner, duration_s)
