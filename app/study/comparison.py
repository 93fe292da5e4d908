"""The supplementary comparison study, made quantitative: ours vs DMP vs PHI (two feature sets).

One demonstration in the training scene carries three preferences — pass on the close side,
stay close to the obstacle, slow down near it (d_c = 22.5 cm from the obstacle centre, the
planner's ``near_distance``) — and every method learns from exactly that demonstration. Each then
plans in nine new scenes (three goals, three starts, three obstacles moved) and we count, per
method, the scenes that keep each preference, the collisions and the time to plan.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from planner import Context, PlannerError, Trajectory, Weights, learn, load_scenario, plan, validate_demonstration
from planner.baselines.dmp import DMP
from planner.baselines.phi import PhiPlanner, phi_learn, phi_plan
from planner.baselines.phi_features import original_features, our_features
from planner.demonstrators import Demonstrator
from planner.metrics import arclength_points, closest_approach, distance_error, obstacle_side, speed_ratio

METHODS = ("ours", "dmp", "phi", "phi_ours")
# The demonstrated person: close side, 4 cm from the bag, slow (7 cm/s) near it and 22 cm/s away.
DEMONSTRATOR = Demonstrator(side="close", height_m=0.20, clearance_m=0.04, speed_near=0.07, speed_far=0.22, noise_m=0.002)
# "Stays close" holds when the clearance is within 5 cm of the demonstrated one.
CLEARANCE_TOLERANCE = 0.05


def training_scene() -> Context:
    """Scenario 1 with the obstacle 10 cm nearer the robot, so the untrained robot passes it on
    the FAR side: a demonstration of what the robot does anyway carries no information (coactive
    learning learns from the difference), so this one really teaches "close side"."""
    return load_scenario("scenario-1").replace(obstacle_center=np.array([0.40, -0.02, 0.12]), name="training")


def new_scenes() -> list[Context]:
    """Nine unseen scenes: three goals, three starts, three obstacles moved from the training scene."""
    base = training_scene()
    # moves of 15–25 cm, each keeping the obstacle between start and goal so the side matters
    goals = ([0.62, -0.40, 0.15], [0.30, -0.55, 0.10], [0.50, -0.58, 0.40])
    starts = ([0.30, 0.40, 0.15], [0.62, 0.35, 0.10], [0.40, 0.62, 0.28])
    obstacles = (([0.42, 0.18, 0.12], 0.12), ([0.45, -0.25, 0.12], 0.12), ([0.52, -0.05, 0.10], 0.10))
    scenes = [base.replace(goal=np.array(g), name=f"goal-{i + 1}") for i, g in enumerate(goals)]
    scenes += [base.replace(start=np.array(s), name=f"start-{i + 1}") for i, s in enumerate(starts)]
    scenes += [
        base.replace(obstacle_center=np.array(c), obstacle_radius=r, name=f"obstacle-{i + 1}")
        for i, (c, r) in enumerate(obstacles)
    ]
    return scenes


def scene_metrics(context: Context, traj: Trajectory, demo_clearance: float, demo_ratio: float | None) -> dict[str, Any]:
    """Which preferences a trajectory keeps in ``context``, and whether it collides.

    Slow-near is kept when the near/far speed ratio is closer to the demonstration's than to 1
    (constant speed); it cannot be judged (``None``) when the path never comes within d_c.
    """
    approach = closest_approach(context, traj)
    dense = arclength_points(traj, 400)
    surface = np.linalg.norm(dense - context.obstacle_center, axis=1) - context.obstacle_radius
    ratio = speed_ratio(context, traj)
    return {
        "side": obstacle_side(context, traj),
        "side_kept": obstacle_side(context, traj) == DEMONSTRATOR.side,
        "clearance": approach["clearance"],
        "clearance_error": abs(approach["clearance"] - demo_clearance),
        "clearance_kept": abs(approach["clearance"] - demo_clearance) <= CLEARANCE_TOLERANCE,
        "speed_ratio": ratio,
        "velocity_kept": None if ratio is None or demo_ratio is None else ratio < 0.5 * (1.0 + demo_ratio),
        "collision": bool(surface.min() < 0.0 or dense[:, 2].min() < context.table_height),
    }


@dataclass(frozen=True)
class Learned:
    """What a method learned: its planner for any context, and (PHI only) the planner with the
    weights it had after 45 % of the demonstration (the paper's PHI_τ=0.45)."""

    plan: Callable[[Context], Trajectory]
    intermediate: Callable[[Context], Trajectory] | None = None


def _learn(method: str, train: Context, demo: Trajectory) -> Learned:
    """Learn ``method`` from the one demonstration."""
    if method == "ours":
        weights = learn(train, demo, Weights(), part="both")
        return Learned(lambda ctx: plan(ctx, weights).trajectory)
    if method == "dmp":
        return Learned(DMP().fit(demo).rollout)
    if method in ("phi", "phi_ours"):
        planner = PhiPlanner(original_features() if method == "phi" else our_features())
        result = phi_learn(planner, train, demo)
        return Learned(
            lambda ctx: phi_plan(planner, ctx, result),
            lambda ctx: planner.plan(ctx, result.weights_at(0.45), result.duration),
        )
    raise ValueError(f"unknown method {method!r} (known: {', '.join(METHODS)})")


def _failed(exc: PlannerError, elapsed: float) -> dict[str, Any]:
    """A scene where the method found no plan: every preference counts as not kept."""
    return {"failed": str(exc), "side": None, "side_kept": False, "clearance": None, "clearance_error": None,
            "clearance_kept": False, "speed_ratio": None, "velocity_kept": False, "collision": False,
            "plan_s": elapsed, "trajectory": None}


def demonstration(seed: int) -> Trajectory:
    """The comparison's one demonstration in the training scene (filtered, 80 states)."""
    train = training_scene()
    return validate_demonstration(train, DEMONSTRATOR.demonstrate(train, np.random.default_rng([seed, 7919])))


def run_method(method: str, seed: int) -> dict[str, Any]:
    """Learn ``method`` from the demonstration, plan in the training + nine new scenes, measure."""
    train, demo = training_scene(), demonstration(seed)
    demo_metrics = scene_metrics(train, demo, closest_approach(train, demo)["clearance"], None)
    t0 = time.perf_counter()
    learned = _learn(method, train, demo)
    learn_s = time.perf_counter() - t0
    per_scene = {}
    for ctx in [train, *new_scenes()]:
        t0 = time.perf_counter()
        try:
            traj = learned.plan(ctx)
        except PlannerError as exc:  # e.g. no collision-free path: recorded, the study goes on
            per_scene[ctx.name] = _failed(exc, time.perf_counter() - t0)
            continue
        elapsed = time.perf_counter() - t0
        metrics = scene_metrics(ctx, traj, demo_metrics["clearance"], demo_metrics["speed_ratio"])
        per_scene[ctx.name] = {**metrics, "failed": None, "plan_s": elapsed, "trajectory": traj.to_dict()}
    training = per_scene["training"]
    if training["trajectory"] is not None:
        training["distance_error"] = distance_error(train, Trajectory.from_dict(training["trajectory"]), demo)
    if learned.intermediate is not None:
        training["intermediate_trajectory"] = learned.intermediate(train).to_dict()
    return {"learn_s": learn_s, "scenes": per_scene}


def run_comparison(seed: int, map_fn: Callable = map) -> dict[str, Any]:
    """Every method on the same demonstration; ``map_fn`` may be a process pool's ``map``."""
    train, demo = training_scene(), demonstration(seed)
    demo_metrics = scene_metrics(train, demo, closest_approach(train, demo)["clearance"], None)
    rows = list(map_fn(run_method, METHODS, [seed] * len(METHODS)))
    return {
        "demonstration": demo.to_dict(),
        "demo_metrics": demo_metrics,
        "scenes": {ctx.name: ctx.to_dict() for ctx in [train, *new_scenes()]},
        "methods": dict(zip(METHODS, rows)),
    }


def summarise_comparison(run: dict[str, Any]) -> dict[str, Any]:
    """The contract's per-method counts over the nine new scenes (the training scene reported apart)."""
    out: dict[str, Any] = {}
    for method, row in run["methods"].items():
        new = [m for name, m in row["scenes"].items() if name != "training"]
        ratios = [m["speed_ratio"] for m in new if m["speed_ratio"] is not None]
        errors = [m["clearance_error"] for m in new if m["clearance_error"] is not None]
        out[method] = {
            "scenes": len(new),
            "side_kept": sum(m["side_kept"] for m in new),
            "clearance_kept": sum(m["clearance_kept"] for m in new),
            "velocity_kept": sum(bool(m["velocity_kept"]) for m in new),
            "velocity_not_judged": sum(m["velocity_kept"] is None for m in new),
            "failed": sum(m["failed"] is not None for m in new),
            "collisions": sum(m["collision"] for m in new),
            "clearance_error_mean_m": float(np.mean(errors)) if errors else None,
            "speed_ratio_mean": float(np.mean(ratios)) if ratios else None,
            "plan_time_median_s": float(np.median([m["plan_s"] for m in new])),
            "learn_time_s": row["learn_s"],
            "training": {k: v for k, v in row["scenes"]["training"].items() if not k.endswith("trajectory")},
        }
    return out
