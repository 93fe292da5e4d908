"""A velocity demonstration made from the two speed sliders instead of a drag.

(A dragged demonstration is recorded by the simulated arm itself: ``robot.PandaSim``'s recorder
stamps the TCP with simulation time, which the paced loop keeps in step with the wall clock.)
"""

from __future__ import annotations

import math

import numpy as np

from app.domain.exceptions import InvalidSessionInputError
from planner import NEAR_DISTANCE_M, Context  # the velocity features' near/far split (the paper's d_c)

# Start and end at rest: speed ramps with this acceleration (m/s²), as a person's hand would.
RAMP_ACCEL = 0.6
# Where near meets far, speeds blend over this distance (m) instead of jumping.
BLEND_M = 0.03
SLIDER_SAMPLES = 120
SPEED_RANGE = (0.02, 0.6)  # m/s: the sliders' limits, inside the planner's feasible speeds


def slider_demonstration(context: Context, near: float, far: float) -> dict[str, list]:
    """A velocity demonstration along the straight start→goal line from two preferred speeds.

    Speed is ``near`` (m/s) where the line is within :data:`NEAR_DISTANCE_M` of the obstacle
    centre and ``far`` elsewhere, blended over :data:`BLEND_M`, ramping from and to rest at
    :data:`RAMP_ACCEL`; times follow from t = ∫ ds / v. Raises
    :class:`app.domain.exceptions.InvalidSessionInputError` (a ``ValueError``) naming the slider
    when a speed is not a number inside :data:`SPEED_RANGE`.
    """
    near = check_slider_speed(near, "speed near obstacle")
    far = check_slider_speed(far, "speed far from obstacle")
    length = context.start_goal_distance
    # Samples crowd at both ends (cosine spacing), where the speed ramps from and to rest.
    s = length * (1 - np.cos(np.linspace(0.0, np.pi, SLIDER_SAMPLES))) / 2
    direction = (context.goal - context.start) / length
    x = context.start + s[:, None] * direction
    d = np.linalg.norm(x - context.obstacle_center, axis=1)
    blend = np.clip((d - NEAR_DISTANCE_M) / BLEND_M + 0.5, 0.0, 1.0)  # 0 near, 1 far
    v = near + (far - near) * blend
    ramp = np.sqrt(2 * RAMP_ACCEL * np.minimum(s, length - s))
    v = np.maximum(np.minimum(v, ramp), 0.01)  # 1 cm/s floor keeps ∫ ds / v finite at the ends
    dt = np.diff(s) / (0.5 * (v[:-1] + v[1:]))
    t = np.concatenate([[0.0], np.cumsum(dt)])
    return {"t": t.tolist(), "x": x.tolist()}


def check_slider_speed(value: object, field: str) -> float:
    """A slider's speed as it came from the page: a finite number (m/s) inside :data:`SPEED_RANGE`.

    Example:
        >>> check_slider_speed(0.25, "speed far from obstacle")
        0.25
        >>> try:
        ...     check_slider_speed("nan", "speed near obstacle")
        ... except InvalidSessionInputError as exc:
        ...     print(exc)
        speed near obstacle: must be a number from 0.02 to 0.6 m/s, got 'nan'
    """
    lo, hi = SPEED_RANGE
    number = value if isinstance(value, (int, float)) and not isinstance(value, bool) else None
    if number is None or not math.isfinite(number) or not lo <= number <= hi:
        raise InvalidSessionInputError(field, f"must be a number from {lo} to {hi} m/s, got {value!r}")
    return float(number)
