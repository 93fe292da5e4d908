"""A velocity demonstration made from the two speed sliders instead of a drag.

(A dragged demonstration is recorded by the simulated arm itself: ``robot.PandaSim``'s recorder
stamps the TCP with simulation time, which the paced loop keeps in step with the wall clock.)
"""

from __future__ import annotations

import numpy as np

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
    :data:`RAMP_ACCEL`; times follow from t = ∫ ds / v. Raises ``ValueError`` naming the slider
    when a speed is outside :data:`SPEED_RANGE`.
    """
    lo, hi = SPEED_RANGE
    for name, value in (("speed near obstacle", near), ("speed far from obstacle", far)):
        if not np.isfinite(value) or not lo <= value <= hi:
            raise ValueError(f"{name}: must be between {lo} and {hi} m/s, got {value}")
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
