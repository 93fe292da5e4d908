"""The supplementary comparison study, made quantitative: ours vs DMP vs PHI (two feature sets).

One demonstration in the training scene carries three preferences — pass on the close side,
stay close to the obstacle, slow down near it (d_c = 22.5 cm from the obstacle centre, the
planner's ``near_distance``) — and every method learns from exactly that demonstration. Each then
plans in the nine new scenes, the control set and a random sample (:mod:`app.simulated_study.scenes`), and
we count, per method, the scenes that keep each preference, the collisions and the time to plan.
The whole comparison is repeated for REPEATS demonstrations by different people with the same
three preferences. The criteria were fixed before any method ran on these scenes: side kept when
the closest approach is on the demonstrated side; clearance kept within 5 cm of the
demonstration's; velocity kept when the near/far speed ratio is closer to the demonstration's
than to 1 (constant speed), not judged when the path never comes within d_c.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import asdict, dataclass, replace
from itertools import pairwise
from typing import Any, NamedTuple

import numpy as np

from app.simulated_study.defaults import RANDOM_SCENES, REPEATS
from app.simulated_study.scenes import (
    SHIFT_BINS,
    new_scenes,
    phase_shift,
    random_scenes,
    same_phase_scenes,
    shift_bin,
    training_scene,
)
from planner import Context, PlannerError, Trajectory, Weights, learn, plan, validate_demonstration
from planner.baselines import DMP, PhiPlanner, original_features, our_features, phi_learn, phi_plan
from planner.model import arclength_points
from planner.reward import closest_approach, distance_error, obstacle_side, speed_ratio
from planner.synthetic import Demonstrator

METHODS = ("ours", "dmp", "phi", "phi_ours")
# The demonstrated person: close side, 4 cm from the bag, slow (7 cm/s) near it and 22 cm/s away.
DEMONSTRATOR = Demonstrator(
    side="close", height_m=0.20, clearance_m=0.04, speed_near=0.07, speed_far=0.22, noise_m=0.002
)
# "Stays close" holds when the clearance is within 5 cm of the demonstrated one.
CLEARANCE_TOLERANCE = 0.05
# Other people with the same three preferences: height, clearance and speeds drawn uniformly.
REPEAT_RANGES = {
    "height_m": (0.15, 0.25),
    "clearance_m": (0.03, 0.06),
    "speed_near": (0.05, 0.09),
    "speed_far": (0.18, 0.26),
}


def demonstrator(seed: int, repeat: int = 0) -> Demonstrator:
    """Who demonstrates in ``repeat``: DEMONSTRATOR first, then people drawn from REPEAT_RANGES."""
    if repeat == 0:
        return DEMONSTRATOR
    rng = np.random.default_rng([seed, 7919, repeat, 1])
    drawn = {k: float(rng.uniform(*bounds)) for k, bounds in REPEAT_RANGES.items()}  # one draw per key, in order
    return replace(
        DEMONSTRATOR,
        height_m=drawn["height_m"],
        clearance_m=drawn["clearance_m"],
        speed_near=drawn["speed_near"],
        speed_far=drawn["speed_far"],
    )


def scene_metrics(
    context: Context, traj: Trajectory, demo_clearance: float, demo_ratio: float | None
) -> dict[str, Any]:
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
    weights it had after 45 % of the demonstration (the paper's PHI_τ=0.45).

    Example (the DMP, as ``_learn("dmp", ...)`` builds it; it replays the demonstration's shape):
        >>> train, demo = training_scene(), demonstration(seed=0)
        >>> dmp = Learned(DMP().fit(demo).rollout)
        >>> replayed = dmp.plan(train)
        >>> bool(distance_error(train, replayed, demo) < 0.05), obstacle_side(train, replayed), dmp.intermediate
        (True, 'close', None)
    """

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
    return {
        "failed": str(exc),
        "side": None,
        "side_kept": False,
        "clearance": None,
        "clearance_error": None,
        "clearance_kept": False,
        "speed_ratio": None,
        "velocity_kept": False,
        "collision": False,
        "plan_s": elapsed,
        "trajectory": None,
    }


def demonstration(seed: int, repeat: int = 0) -> Trajectory:
    """The one demonstration of ``repeat`` in the training scene (filtered, 80 states)."""
    train = training_scene()
    rng = np.random.default_rng([seed, 7919] if repeat == 0 else [seed, 7919, repeat])
    return validate_demonstration(train, demonstrator(seed, repeat).demonstrate(train, rng))


def scene_sets(seed: int, repeat: int, n_random: int = RANDOM_SCENES) -> dict[str, list[Context]]:
    """The scenes ``repeat`` plans in: the training scene, the nine new ones, the control set and
    ``n_random`` random ones."""
    return {
        "training": [training_scene()],
        "new": new_scenes(),
        "same_phase": same_phase_scenes(),
        "random": random_scenes(np.random.default_rng([seed, 31, repeat]), n_random),
    }


def run_method(method: str, seed: int, repeat: int = 0, n_random: int = RANDOM_SCENES) -> dict[str, Any]:
    """Learn ``method`` from the demonstration of ``repeat``, plan in every scene set, measure.

    Trajectories are kept for the training, new and control scenes (the figures draw them), not
    for the random sample.
    """
    train, demo = training_scene(), demonstration(seed, repeat)
    demo_metrics = scene_metrics(train, demo, closest_approach(train, demo)["clearance"], None)
    t0 = time.perf_counter()
    learned = _learn(method, train, demo)
    learn_s = time.perf_counter() - t0
    sets: dict[str, dict[str, Any]] = {}
    for set_name, contexts in scene_sets(seed, repeat, n_random).items():
        sets[set_name] = {}
        for ctx in contexts:
            row = _plan_and_measure(learned, ctx, demo_metrics)
            if set_name == "random":
                row["trajectory"] = None
            sets[set_name][_name(ctx)] = {**row, "phase_shift": phase_shift(ctx)}
    training = sets["training"]["training"]
    if training["trajectory"] is not None:
        training["distance_error"] = distance_error(train, Trajectory.from_dict(training["trajectory"]), demo)
    if learned.intermediate is not None:
        training["intermediate_trajectory"] = learned.intermediate(train).to_dict()
    return {"learn_s": learn_s, "demo_metrics": demo_metrics, "scene_sets": sets}


def _name(ctx: Context) -> str:
    """A comparison scene's name, the key of its row (every scene set names its scenes)."""
    if ctx.name is None:
        raise ValueError("a comparison scene needs a name")
    return ctx.name


def _plan_and_measure(learned: Learned, ctx: Context, demo_metrics: dict[str, Any]) -> dict[str, Any]:
    t0 = time.perf_counter()
    try:
        traj = learned.plan(ctx)
    except PlannerError as exc:  # e.g. no collision-free path: recorded, the study goes on
        return _failed(exc, time.perf_counter() - t0)
    elapsed = time.perf_counter() - t0
    metrics = scene_metrics(ctx, traj, demo_metrics["clearance"], demo_metrics["speed_ratio"])
    return {**metrics, "failed": None, "plan_s": elapsed, "trajectory": traj.to_dict()}


class ComparisonJob(NamedTuple):
    """One method on one repeat's demonstration and scenes: the arguments of :func:`run_method`.

    Example:
        >>> [(job.method, job.repeat) for job in comparison_jobs(seed=0, repeats=2)][:5]
        [('ours', 0), ('dmp', 0), ('phi', 0), ('phi_ours', 0), ('ours', 1)]
    """

    method: str
    seed: int
    repeat: int
    n_random: int

    @property
    def key(self) -> tuple[str, int]:
        """(method, repeat): where :func:`assemble_comparison` looks the job's row up."""
        return self.method, self.repeat

    def run(self) -> dict[str, Any]:
        return run_method(self.method, self.seed, self.repeat, self.n_random)


def comparison_jobs(seed: int, repeats: int = REPEATS, n_random: int = RANDOM_SCENES) -> list[ComparisonJob]:
    """Every method on every repeat, repeat by repeat: the comparison's work, built once."""
    return [ComparisonJob(m, seed, r, n_random) for r in range(repeats) for m in METHODS]


def assemble_comparison(
    seed: int, rows: Mapping[tuple[str, int], dict[str, Any]], repeats: int = REPEATS
) -> dict[str, Any]:
    """The comparison from every job's row, by :attr:`ComparisonJob.key` (rows may have come in any order).

    ``repeats[m]`` holds every repeat's run; the first is the contract's (:func:`first_runs`).
    """
    sets = scene_sets(seed, 0, 0)
    return {
        "demonstration": demonstration(seed).to_dict(),
        "demo_metrics": rows[(METHODS[0], 0)]["demo_metrics"],
        "demonstrators": [asdict(demonstrator(seed, r)) for r in range(repeats)],
        "scenes": {_name(ctx): ctx.to_dict() for key in ("training", "new", "same_phase") for ctx in sets[key]},
        "repeats": {m: [rows[(m, r)] for r in range(repeats)] for m in METHODS},
    }


def run_comparison(
    seed: int,
    map_fn: Callable[..., Iterable[dict[str, Any]]] = map,
    repeats: int = REPEATS,
    n_random: int = RANDOM_SCENES,
) -> dict[str, Any]:
    """Every method on every repeat's demonstration, in this process unless ``map_fn`` (e.g. a pool's
    ``map``) runs :meth:`ComparisonJob.run` elsewhere; it returns one row per job, in order."""
    jobs = comparison_jobs(seed, repeats, n_random)
    rows = map_fn(ComparisonJob.run, jobs)
    return assemble_comparison(seed, {job.key: row for job, row in zip(jobs, rows, strict=True)}, repeats)


def _counts(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Per-preference counts over some scenes' metrics (``velocity_kept`` None = not judged, not kept)."""
    ratios = [m["speed_ratio"] for m in rows if m["speed_ratio"] is not None]
    errors = [m["clearance_error"] for m in rows if m["clearance_error"] is not None]
    return {
        "scenes": len(rows),
        "side_kept": sum(bool(m["side_kept"]) for m in rows),
        "clearance_kept": sum(bool(m["clearance_kept"]) for m in rows),
        "velocity_kept": sum(bool(m["velocity_kept"]) for m in rows),
        "velocity_not_judged": sum(m["velocity_kept"] is None for m in rows),
        "failed": sum(m["failed"] is not None for m in rows),
        "collisions": sum(bool(m["collision"]) for m in rows),
        "clearance_error_mean_m": float(np.mean(errors)) if errors else None,
        "speed_ratio_mean": float(np.mean(ratios)) if ratios else None,
        "plan_time_median_s": float(np.median([m["plan_s"] for m in rows])) if rows else None,
    }


SPREAD_KEYS = ("side_kept", "clearance_kept", "velocity_kept", "collisions", "failed")


def _spread(per_repeat: list[dict[str, Any]]) -> dict[str, Any]:
    """Each count's mean, min, max and values over the repeats."""
    out: dict[str, Any] = {"repeats": len(per_repeat), "scenes": per_repeat[0]["scenes"]}
    for key in SPREAD_KEYS:
        values = [c[key] for c in per_repeat]
        out[key] = {"mean": float(np.mean(values)), "min": min(values), "max": max(values), "per_repeat": values}
    return out


def _by_shift(rows: list[dict[str, Any]]) -> dict[str, dict[str, int]]:
    """Velocity kept / judged per |phase shift| bin: does the slowdown follow the obstacle?"""
    bins: dict[str, dict[str, int]] = {}
    for lo, hi in pairwise(SHIFT_BINS):
        inside = [m for m in rows if lo <= abs(m["phase_shift"]) < hi]
        bins[shift_bin(lo)] = {
            "scenes": len(inside),
            "velocity_judged": sum(m["velocity_kept"] is not None for m in inside),
            "velocity_kept": sum(bool(m["velocity_kept"]) for m in inside),
        }
    return bins


def first_runs(run: dict[str, Any]) -> dict[str, dict[str, Any]]:
    """Each method's run on the first demonstration: the contract's numbers and the figures."""
    return {method: repeats[0] for method, repeats in run["repeats"].items()}


def summarise_comparison(run: dict[str, Any]) -> dict[str, Any]:
    """Per method: the contract's counts over the nine new scenes (repeat 0), the training scene
    apart, the control set, the spread over repeats, and the random scenes by phase shift."""
    out: dict[str, Any] = {}
    for method, row in first_runs(run).items():
        sets = row["scene_sets"]
        repeats = run["repeats"][method]
        random_rows = [m for r in repeats for m in r["scene_sets"]["random"].values()]
        out[method] = {
            **_counts(list(sets["new"].values())),
            "learn_time_s": row["learn_s"],
            "training": {k: v for k, v in sets["training"]["training"].items() if not k.endswith("trajectory")},
            "same_phase": _counts(list(sets["same_phase"].values())),
            "repeats": _spread([_counts(list(r["scene_sets"]["new"].values())) for r in repeats]),
            "random": {**_counts(random_rows), "by_shift": _by_shift(random_rows)},
        }
    return out
