"""The comparison study's scenes: the training scene, the nine new scenes, a control set and a
random sample — and the one number that decides whether a scene tests the velocity preference.

A preference to slow down *near the obstacle* and a habit of slowing down *at mid-motion* look
the same in a scene where the obstacle is met at the same point of the motion as in training.
So every scene is described by its **obstacle phase** u: the fraction of the straight start→goal
line at which the line comes closest to the obstacle centre (0 at the start, 1 at the goal), and
its **phase shift** u − u_train. A scene with a small shift cannot tell the two apart; one with
a large shift can. The scene sets, each built by a rule fixed before the methods ran on it:

* :func:`new_scenes` — the contract's nine (three goals, three starts, three obstacles moved),
  each moving the obstacle's place along the motion by |shift| ≥ 0.12;
* :func:`same_phase_scenes` — the control set: nine moves of 15–25 cm sideways and in height
  (|shift| ≤ 0.07 for the start/goal moves), which test the path preferences but hardly the
  velocity one;
* :func:`random_scenes` — a seeded sample from a fixed distribution, reported by shift bin.

Every scene keeps the obstacle in the way (the straight line passes within the obstacle radius
+ 5 cm of its centre, so the side matters), keeps start and goal ≥ 26 cm from the obstacle
centre (outside d_c = 22.5 cm, so the start/stop ramps never count as "slow near the obstacle"),
and keeps both ends inside the arm's gripper-down reach.

Example:
    >>> [round(obstacle_phase(s) - obstacle_phase(training_scene()), 2) for s in new_scenes()][:3]
    [0.12, 0.17, 0.19]
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from planner import Context, InvalidContextError, load_scenario
from planner.model import GRIPPER_DOWN_REACH

END_CLEARANCE = 0.26  # m from the obstacle centre to start and goal: outside d_c = 0.225 m
IN_THE_WAY = 0.05  # m beyond the radius the straight line may pass the centre: the hand is ±4 cm wide
MIN_SHIFT = 0.12  # |phase shift| of each contract scene: a tenth of the motion and more
SHIFT_BINS = (0.0, 0.1, 0.2, np.inf)  # how the random scenes are reported


def training_scene() -> Context:
    """Scenario 1 with the obstacle 10 cm nearer the robot, so the untrained robot passes it on
    the FAR side: a demonstration of what the robot does anyway carries no information (coactive
    learning learns from the difference), so this one really teaches "close side"."""
    return load_scenario("scenario-1").replace(obstacle_center=np.array([0.40, -0.02, 0.12]), name="training")


def obstacle_phase(context: Context) -> float:
    """u ∈ [0, 1]: where along the straight start→goal line the obstacle centre is passed."""
    line = context.goal - context.start
    return float(np.clip((context.obstacle_center - context.start) @ line / (line @ line), 0.0, 1.0))


def phase_shift(context: Context) -> float:
    """u − u_train: > 0 when the obstacle is met later in the motion than in training."""
    return obstacle_phase(context) - obstacle_phase(training_scene())


def line_offset(context: Context) -> float:
    """Distance (m) from the obstacle centre to the straight line's closest point."""
    u = obstacle_phase(context)
    return float(np.linalg.norm(context.start + u * (context.goal - context.start) - context.obstacle_center))


def is_admissible(context: Context) -> bool:
    """The rules every comparison scene keeps (module docstring): in the way, ends clear, reachable."""
    ends = np.stack([context.start, context.goal])
    clear = np.linalg.norm(ends - context.obstacle_center, axis=1).min() >= END_CLEARANCE
    return bool(
        clear
        and line_offset(context) <= context.obstacle_radius + IN_THE_WAY
        and GRIPPER_DOWN_REACH.contains(ends).all()
    )


def new_scenes() -> list[Context]:
    """The contract's nine unseen scenes: goals moved towards the obstacle along the motion (it is
    met later, shifts +0.12…+0.19), starts moved towards it (met earlier, −0.12…−0.17), the
    obstacle moved along the motion both ways (−0.24…+0.21). Goals can only shift one way: a goal
    further on than the training one leaves the arm's reach."""
    base = training_scene()
    goals = ([0.45, -0.35, 0.25], [0.40, -0.30, 0.20], [0.50, -0.25, 0.25])
    starts = ([0.45, 0.30, 0.15], [0.40, 0.25, 0.10], [0.25, 0.20, 0.10])
    obstacles = (([0.40, 0.15, 0.12], 0.12), ([0.35, 0.25, 0.12], 0.12), ([0.45, -0.25, 0.12], 0.12))
    return _moved(base, goals, starts, obstacles)


def same_phase_scenes() -> list[Context]:
    """The control set: nine moves of 15–25 cm that mostly keep the
    obstacle's place along the motion (shifts −0.06…+0.07 for goals and starts)."""
    base = training_scene()
    goals = ([0.62, -0.40, 0.15], [0.30, -0.55, 0.10], [0.50, -0.58, 0.40])
    starts = ([0.30, 0.40, 0.15], [0.62, 0.35, 0.10], [0.40, 0.62, 0.28])
    obstacles = (([0.42, 0.18, 0.12], 0.12), ([0.45, -0.25, 0.12], 0.12), ([0.52, -0.05, 0.10], 0.10))
    return _moved(base, goals, starts, obstacles, prefix="same-")


def random_scenes(rng: np.random.Generator, n: int) -> list[Context]:
    """``n`` admissible scenes: start on the left (y ∈ [0.2, 0.6]), goal on the right
    (y ∈ [−0.6, −0.2]), x ∈ [0.3, 0.6], z ∈ [0.1, 0.35] above the table; an obstacle of radius
    10–12 cm resting 0–2 cm above the table, centred at a uniform fraction 0.25–0.75 of the line
    and up to radius + 5 cm beside it. Draws are rejected until admissible (the same ``rng``
    state gives the same scenes)."""
    scenes: list[Context] = []
    while len(scenes) < n:
        start = np.array([rng.uniform(0.3, 0.6), rng.uniform(0.2, 0.6), rng.uniform(0.1, 0.35)])
        goal = np.array([rng.uniform(0.3, 0.6), rng.uniform(-0.6, -0.2), rng.uniform(0.1, 0.35)])
        radius = rng.uniform(0.10, 0.12)
        along = start + rng.uniform(0.25, 0.75) * (goal - start)
        side = np.array([-(goal - start)[1], (goal - start)[0], 0.0])
        centre = along + rng.uniform(-1.0, 1.0) * (radius + IN_THE_WAY) * side / np.linalg.norm(side)
        centre[2] = radius + rng.uniform(0.0, 0.02)
        try:
            scene = training_scene().replace(
                start=start, goal=goal, obstacle_center=centre, obstacle_radius=radius, name=f"random-{len(scenes) + 1}"
            )
        except InvalidContextError:  # an end inside the sphere: draw again
            continue
        if is_admissible(scene):
            scenes.append(scene)
    return scenes


def shift_bin(shift: float) -> str:
    """The report's label of a |phase shift| bin, e.g. ``"0.10–0.20"``."""
    k = int(np.searchsorted(SHIFT_BINS, abs(shift), side="right")) - 1
    lo, hi = SHIFT_BINS[k], SHIFT_BINS[k + 1]
    return f"≥ {lo:.2f}" if not np.isfinite(hi) else f"{lo:.2f}–{hi:.2f}"


def _moved(
    base: Context,
    goals: Sequence[Sequence[float]],
    starts: Sequence[Sequence[float]],
    obstacles: Sequence[tuple[Sequence[float], float]],
    prefix: str = "",
) -> list[Context]:
    """``base`` with each goal, each start and each obstacle (centre, radius) in turn, named by what moved."""
    scenes = [base.replace(goal=np.array(g), name=f"{prefix}goal-{i + 1}") for i, g in enumerate(goals)]
    scenes += [base.replace(start=np.array(s), name=f"{prefix}start-{i + 1}") for i, s in enumerate(starts)]
    scenes += [
        base.replace(obstacle_center=np.array(c), obstacle_radius=r, name=f"{prefix}obstacle-{i + 1}")
        for i, (c, r) in enumerate(obstacles)
    ]
    return scenes
