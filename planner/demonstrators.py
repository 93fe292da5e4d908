"""Synthetic human demonstrators, independent of the planner's trajectory model.

A :class:`Demonstrator` carries the object along a cubic spline through five hand-placed via
points — start, a lift point, a pass point beside the obstacle, a lowering point, goal — so it
lifts early to a cruising height and holds it, unlike the planner's three-point model. The pass
point sits on the chosen side, ``height_m`` above the table and ``clearance_m`` from the obstacle
surface (TCP). Where the gripper itself (planner.tool.TOOL) would come within ``DEMO_TOOL_GAP`` of the
obstacle, the curve is pushed away from it, as the bag pushes a dragged hand: no demonstrator
shows a path the gripper cannot take, and its "close" means as close as the hand allows.

Speed follows a human-like profile over arc length: ``speed_near`` within 10 cm of the obstacle
surface, ``speed_far`` elsewhere (smooth blend), with constant-acceleration ramps at both ends
and a short rest before and after. Samples arrive at an irregular 20–100 Hz with
Gaussian position noise, and each demonstration jitters the via points by ``variation_m``.

Example:
    >>> import numpy as np
    >>> from planner import load_scenario
    >>> demo = PRESETS["far-high"].demonstrate(load_scenario("scenario-1"), np.random.default_rng(0))
    >>> demo.x.shape[1], float(demo.t[0])
    (3, 0.0)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from planner._scene import side_normal
from planner.arrays import FloatArray
from planner.context import Context
from planner.exceptions import InvalidInputError, InvalidTrajectoryError
from planner.preprocess import resample_arclength
from planner.tool import TOOL
from planner.trajectory import N_SAMPLES, Trajectory, cumulative_arc_length

NEAR_ZONE = 0.10  # m from the obstacle surface where a person counts as "near" it
ACCELERATION = 0.4  # m/s² of the start and stop ramps
REST_S = 0.3  # s held still before moving and after arriving
DEMO_TOOL_GAP = 0.02  # m a person keeps the hand (planner.tool.TOOL) off the obstacle: never touching it


@dataclass(frozen=True)
class Demonstrator:
    """A simulated person's carrying preference (metres, m/s) and demonstration habits.

    ``side`` is ``"close"`` (nearer the robot base) or ``"far"``; ``height_m`` is the height above
    the table and ``clearance_m`` the distance from the obstacle surface where they pass it.

    Example:
        >>> import numpy as np
        >>> from planner import load_scenario
        >>> person = Demonstrator(side="far", height_m=0.25, clearance_m=0.08, speed_near=0.08, speed_far=0.2)
        >>> demos = person.ground_truth(load_scenario("scenario-2"), n=4, rng=np.random.default_rng(1))
        >>> len(demos), mean_demonstration(demos).x.shape
        (4, (80, 3))
    """

    side: str = "close"
    height_m: float = 0.20
    clearance_m: float = 0.08
    speed_near: float = 0.15
    speed_far: float = 0.15
    noise_m: float = 0.002
    variation_m: float = 0.01

    def __post_init__(self) -> None:
        if self.side not in ("close", "far"):
            raise InvalidInputError("side", f"must be 'close' or 'far', got {self.side!r}")
        for name in ("height_m", "clearance_m", "speed_near", "speed_far", "noise_m", "variation_m"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0) or (name.startswith("speed") and value <= 0):
                kind = "positive" if name.startswith("speed") else "non-negative"
                raise InvalidInputError(name, f"must be a finite {kind} number, got {value!r}")

    def via_points(self, context: Context, rng: np.random.Generator | None = None) -> FloatArray:
        """The five via points (5×3) for one demonstration in ``context``."""

        def jitter() -> float:
            return float(rng.normal(0.0, self.variation_m)) if rng is not None else 0.0

        start, goal, c = context.start, context.goal, context.obstacle_center
        height = context.table_height + self.height_m + jitter()
        reach = context.obstacle_radius + max(self.clearance_m + jitter(), 0.005)
        dz = height - c[2]
        lateral = np.sqrt(max(reach**2 - dz**2, 0.0))  # 0: high enough to pass over the top
        sign = 1.0 if self.side == "far" else -1.0
        passing = np.array([c[0], c[1], height]) + sign * lateral * np.append(side_normal(context), 0.0)
        lift = start + 0.3 * (passing - start)
        lift[2] = start[2] + 0.75 * (height - start[2])
        lower = passing + 0.7 * (goal - passing)
        lower[2] = goal[2] + 0.75 * (height - goal[2])
        return np.stack([start, lift, passing, lower, goal])

    def demonstrate(self, context: Context, rng: np.random.Generator) -> Trajectory:
        """One noisy, irregularly timestamped demonstration in ``context``."""
        dense = _deflect(context, _curve(self.via_points(context, rng)))
        s = cumulative_arc_length(dense)
        clearance = np.linalg.norm(dense - context.obstacle_center, axis=1) - context.obstacle_radius
        blend = 1.0 / (1.0 + np.exp((clearance - NEAR_ZONE) / 0.015))
        scale = 1.0 + rng.normal(0.0, 0.05)  # a person never repeats a speed exactly
        cruise = scale * (self.speed_far + (self.speed_near - self.speed_far) * blend)
        ramp = np.sqrt(2 * ACCELERATION * np.minimum(s, s[-1] - s) + 0.02**2)
        speed = np.minimum(cruise, ramp)
        t_of_s = np.concatenate([[0.0], np.cumsum(np.diff(s) / (0.5 * (speed[1:] + speed[:-1])))])
        duration = t_of_s[-1] + 2 * REST_S
        stamps = [0.0]
        while stamps[-1] < duration:
            stamps.append(stamps[-1] + rng.uniform(0.01, 0.05))  # an irregular 20–100 Hz stream
        t = np.array(stamps[:-1] + [duration])
        moving = np.clip(t - REST_S, 0.0, t_of_s[-1])
        idx = np.interp(moving, t_of_s, np.arange(s.size))
        x = np.stack([np.interp(idx, np.arange(s.size), dense[:, i]) for i in range(3)], axis=-1)
        x = x + rng.normal(0.0, self.noise_m, x.shape)
        return Trajectory(t=t, x=x)

    def ground_truth(self, context: Context, n: int = 4, rng: np.random.Generator | None = None) -> list[Trajectory]:
        """``n`` independent demonstrations (the paper's ground truth is their mean)."""
        rng = np.random.default_rng() if rng is None else rng
        return [self.demonstrate(context, rng) for _ in range(n)]


def _curve(via: FloatArray, n: int = 1500) -> FloatArray:
    """The demonstrated curve: a clamped cubic spline through the via points over chord length (n×3)."""
    chord = cumulative_arc_length(via)
    curve: FloatArray = CubicSpline(chord, via, bc_type="clamped")(np.linspace(0.0, chord[-1], n))
    return curve


def _deflect(context: Context, curve: FloatArray) -> FloatArray:
    """The curve (n×3) pushed away from the obstacle centre (never downward) until the tool keeps DEMO_TOOL_GAP.

    Each point moves the least distance (2 mm steps) that clears the tool; the pushes are then
    widened (running max) and smoothed (running mean of a narrower window), which keeps every push
    at least as large as needed while removing the kinks where the pushed stretch begins and ends.
    """
    away = curve - context.obstacle_center
    away[:, 2] = np.maximum(away[:, 2], 0.0)
    away /= np.maximum(np.linalg.norm(away, axis=1, keepdims=True), 1e-9)
    steps = np.arange(0.0, 0.3, 0.002)
    moved = curve[:, None, :] + steps[None, :, None] * away[:, None, :]
    gap = TOOL.clearance(moved.reshape(-1, 3), context.obstacle_center, context.obstacle_radius).reshape(
        moved.shape[:2]
    )
    push = steps[np.argmax(gap >= DEMO_TOOL_GAP, axis=1)]
    if not push.any():
        return curve
    padded = np.pad(push, 60, mode="edge")
    widened = np.max(np.lib.stride_tricks.sliding_window_view(padded, 121), axis=1)
    smooth = np.convolve(np.pad(widened, 40, mode="edge"), np.ones(81) / 81, mode="valid")
    return curve + smooth[:, None] * away


def mean_demonstration(trajectories: list[Trajectory], n: int = N_SAMPLES) -> Trajectory:
    """Arc-length-resampled mean: filter and resample each to n states, then average x, t and v."""
    if not trajectories:
        raise InvalidTrajectoryError("trajectories", "mean_demonstration needs at least one trajectory")
    resampled = [resample_arclength(tr, n) for tr in trajectories]
    t = np.mean([r.t for r in resampled], axis=0)
    return Trajectory(
        t=t,
        x=np.mean([r.x for r in resampled], axis=0),
        v=np.mean([r.v for r in resampled if r.v is not None], axis=0),  # resampling always sets v
    )


PRESETS: dict[str, Demonstrator] = {
    "close-low": Demonstrator(side="close", height_m=0.10, clearance_m=0.06, speed_near=0.15, speed_far=0.2),
    "far-high": Demonstrator(side="far", height_m=0.30, clearance_m=0.10, speed_near=0.2, speed_far=0.2),
    "close-high-wide": Demonstrator(side="close", height_m=0.28, clearance_m=0.15, speed_near=0.15, speed_far=0.15),
    "far-low-near": Demonstrator(side="far", height_m=0.12, clearance_m=0.04, speed_near=0.12, speed_far=0.18),
    "slow-near": Demonstrator(side="close", height_m=0.20, clearance_m=0.06, speed_near=0.06, speed_far=0.25),
    "fast-near": Demonstrator(side="far", height_m=0.18, clearance_m=0.06, speed_near=0.30, speed_far=0.10),
}
