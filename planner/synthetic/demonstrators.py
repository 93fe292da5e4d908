"""Synthetic human demonstrators, independent of the planner's trajectory model.

A :class:`Demonstrator` carries the object along a cubic spline through five hand-placed via
points — start, a lift point, a pass point beside the obstacle, a lowering point, goal — so it
lifts early to a cruising height and holds it, unlike the planner's three-point model. The pass
point sits on the chosen side, ``height_m`` above the table and ``clearance_m`` from the obstacle
surface (TCP). Where the gripper itself (planner.model.tool.TOOL) would come within ``DEMO_TOOL_GAP`` of the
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

from planner.arrays import FloatArray
from planner.exceptions import InvalidInputError, InvalidTrajectoryError
from planner.learning.preprocess import resample_arclength
from planner.model.context import Context
from planner.model.scene import side_normal
from planner.model.tool import TOOL
from planner.model.trajectory import N_SAMPLES, Trajectory, cumulative_arc_length
from planner.synthetic.human_motion import hand_position, sensor_clock, submovements, tremor

NEAR_ZONE = 0.10  # m from the obstacle surface where a person counts as "near" it
ACCELERATION = 0.4  # m/s² of the start and stop ramps
REST_S = 0.3  # s held still before moving and after arriving
DEMO_TOOL_GAP = 0.02  # m a person keeps the hand (planner.model.tool.TOOL) off the obstacle: never touching it
# HumanDemonstrator: the pass arc spans ±ARC_DEG about the side normal; the object keeps at least
# MIN_HUMAN_CLEARANCE off the obstacle and MIN_LATERAL to the side of its plane (no pass over the top)
ARC_DEG = 40.0
MIN_HUMAN_CLEARANCE = 0.015
MIN_LATERAL = 0.03
AIM_STEPS = 4  # fixed-point re-aims of the arc: the closest approach then lands within ≈ 2 mm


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


@dataclass(frozen=True)
class HumanDemonstrator:
    """A person whose preference the arm cannot fully follow, moving as people do (metres, m/s, s).

    They pass the obstacle on ``side`` with the carried object (TCP) ``height_m`` above the table and
    ``clearance_m`` from its surface — and, unlike :class:`Demonstrator`, they do not give way to the
    robot's hand: a clearance below what :data:`planner.model.tool.TOOL` allows, or a pass at the edge of the
    gripper-down reach (:mod:`planner.model.reach`), is demonstrated as the person likes it.

    The hand moves by overlapping minimum-jerk strokes (:mod:`planner.synthetic.human_motion`) through seven
    via points: a brisk, steep lift that overshoots the cruising height by ``overshoot_m``, an arc of
    three points around the obstacle (±``ARC_DEG`` about the side normal, at ``speed_near``) with a
    hesitation of about ``hesitation_s`` before the pass, a long gentle lowering, and a goal overshot
    by ``overshoot_m`` then corrected. Where the strokes blend the hand cuts corners; each
    demonstration re-aims its arc (a few fixed-point steps) until the closest approach lands at the
    preferred height and clearance, as a person watching the bag would. Each demonstration jitters
    height and clearance by ``variation_m``, the speed by 5 % and the stroke overlap; samples carry
    ``tremor_m`` of 8–12 Hz tremor and ``noise_m`` of sensor noise at an irregular 20–100 Hz.

    Example:
        >>> from planner import load_scenario, metrics
        >>> ctx = load_scenario("scenario-1")
        >>> demo = PEOPLE["tight-close-mid"].demonstrate(ctx, np.random.default_rng(0))
        >>> close = metrics.closest_approach(ctx, demo)
        >>> metrics.obstacle_side(ctx, demo), round(close["height"], 2), round(close["clearance"], 2)
        ('close', 0.17, 0.03)
    """

    side: str = "close"
    height_m: float = 0.15
    clearance_m: float = 0.03
    speed_near: float = 0.12
    speed_far: float = 0.18
    noise_m: float = 0.0015
    tremor_m: float = 0.0008
    variation_m: float = 0.008
    overshoot_m: float = 0.015
    hesitation_s: float = 0.3

    def __post_init__(self) -> None:
        Demonstrator(self.side, self.height_m, self.clearance_m, self.speed_near, self.speed_far, self.noise_m)
        for name in ("tremor_m", "variation_m", "overshoot_m", "hesitation_s"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0):
                raise InvalidInputError(name, f"must be a finite non-negative number, got {value!r}")
        if self.clearance_m < MIN_HUMAN_CLEARANCE:
            raise InvalidInputError(
                "clearance_m",
                f"the object itself must stay {MIN_HUMAN_CLEARANCE} m off the obstacle, got {self.clearance_m}",
            )

    def via_points(self, context: Context, height_m: float, clearance_m: float, overshoot: FloatArray) -> FloatArray:
        """The seven via points (7×3, m) aiming the arc at ``height_m`` / ``clearance_m``; ``overshoot`` (2,) m."""
        c, r = context.obstacle_center, context.obstacle_radius
        cruise = context.table_height + height_m
        lateral = max(float(np.sqrt(max((r + clearance_m) ** 2 - (cruise - c[2]) ** 2, 0.0))), MIN_LATERAL)
        normal = np.append(side_normal(context), 0.0) * (1.0 if self.side == "far" else -1.0)
        along = np.append((context.goal - context.start)[:2], 0.0)
        along /= np.linalg.norm(along)
        arc = [
            np.array([c[0], c[1], cruise]) + lateral * (np.cos(a) * normal + np.sin(a) * along)
            for a in np.radians([-ARC_DEG, 0.0, ARC_DEG])
        ]
        lift = context.start + 0.15 * (arc[0] - context.start)
        lift[2] = cruise + overshoot[0]
        lower = arc[2] + 0.7 * (context.goal - arc[2])
        lower[2] = context.goal[2] + 0.4 * (cruise - context.goal[2])
        past = context.goal + overshoot[1] * (context.goal - lower) / np.linalg.norm(context.goal - lower)
        return np.stack([context.start, lift, *arc, lower, past, context.goal])

    def demonstrate(self, context: Context, rng: np.random.Generator) -> Trajectory:
        """One demonstration in ``context``: irregular timestamps, tremor and noise (see the class doc)."""
        height = self.height_m + rng.normal(0.0, self.variation_m)
        clearance = max(self.clearance_m + rng.normal(0.0, self.variation_m), MIN_HUMAN_CLEARANCE)
        overshoot = self.overshoot_m * rng.uniform(0.5, 1.5, size=2)
        scale = 1.0 + rng.normal(0.0, 0.05)
        far, near = scale * self.speed_far, scale * self.speed_near
        speeds = [1.25 * far, far, near, near, far, 0.7 * far, 0.05]  # brisk lift, gentle lowering, slow fix
        pauses = [0.0, 0.0, 0.0, self.hesitation_s * rng.uniform(0.5, 1.5), 0.0, 0.0, 0.0]
        overlap = rng.uniform(0.55, 0.7)
        aim_h, aim_q = height, clearance
        for _ in range(AIM_STEPS):  # re-aim the arc until the closest approach is where they want it
            via = self.via_points(context, aim_h, aim_q, overshoot)
            moves = submovements(via, speeds, overlap, pauses)
            dense = hand_position(moves, via[0], np.linspace(0.0, moves[-1].end, 1500))
            d = np.linalg.norm(dense - context.obstacle_center, axis=1)
            k = int(np.argmin(d))
            aim_h += height - (dense[k, 2] - context.table_height)
            aim_q += clearance - (d[k] - context.obstacle_radius)
        t = sensor_clock(moves[-1].end + 2 * REST_S, rng)
        x = hand_position(moves, via[0], np.clip(t - REST_S, 0.0, moves[-1].end))
        x = x + tremor(t, self.tremor_m, rng) + rng.normal(0.0, self.noise_m, x.shape)
        return Trajectory(t=t, x=x)

    def ground_truth(self, context: Context, n: int = 4, rng: np.random.Generator | None = None) -> list[Trajectory]:
        """``n`` independent demonstrations (the paper's ground truth is their mean)."""
        rng = np.random.default_rng() if rng is None else rng
        return [self.demonstrate(context, rng) for _ in range(n)]


PRESETS: dict[str, Demonstrator] = {
    "close-low": Demonstrator(side="close", height_m=0.10, clearance_m=0.06, speed_near=0.15, speed_far=0.2),
    "far-high": Demonstrator(side="far", height_m=0.30, clearance_m=0.10, speed_near=0.2, speed_far=0.2),
    "close-high-wide": Demonstrator(side="close", height_m=0.28, clearance_m=0.15, speed_near=0.15, speed_far=0.15),
    "far-low-near": Demonstrator(side="far", height_m=0.12, clearance_m=0.04, speed_near=0.12, speed_far=0.18),
    "slow-near": Demonstrator(side="close", height_m=0.20, clearance_m=0.06, speed_near=0.06, speed_far=0.25),
    "fast-near": Demonstrator(side="far", height_m=0.18, clearance_m=0.06, speed_near=0.30, speed_far=0.10),
}

# People the arm cannot fully follow (HumanDemonstrator). The hand (TOOL) needs ≈ 5 cm of TCP
# clearance at 8 cm above the table and ≈ 4 cm at mid heights: the "tight" people ask for 1–2 cm
# less. The two "high" people carry high and wide (where one demonstration was reported to overshoot
# in new scenes); the far-side one passes at the stretched-arm edge of the gripper-down reach
# (planner.model.reach) in scenarios 2 and 3 and leaves it on the way. None asks for more than the study's
# tolerances can absorb: the nearest feasible plan to each ground truth (planner.learning.projection) passes
# within 4 cm of their height and clearance in every study scenario (tested; at most 3.4 cm seen). A
# far-side pass 11 cm high needed 3.7 cm more clearance in scenario 3, where the forearm meets the bag.
PEOPLE: dict[str, HumanDemonstrator] = {
    "tight-close-low": HumanDemonstrator(
        side="close", height_m=0.07, clearance_m=0.035, speed_near=0.15, speed_far=0.2
    ),
    "tight-close-mid": HumanDemonstrator(side="close", height_m=0.17, clearance_m=0.03, speed_near=0.1, speed_far=0.18),
    "tight-far-mid": HumanDemonstrator(side="far", height_m=0.14, clearance_m=0.03, speed_near=0.08, speed_far=0.2),
    "high-close-wide": HumanDemonstrator(
        side="close", height_m=0.28, clearance_m=0.15, speed_near=0.15, speed_far=0.15
    ),
    "high-far-wide": HumanDemonstrator(side="far", height_m=0.28, clearance_m=0.14, speed_near=0.2, speed_far=0.2),
}
