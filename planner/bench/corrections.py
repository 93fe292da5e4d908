"""The corrections benchmark: does a learner keep what it learned when the person keeps correcting it?

Per synthetic person (:data:`planner.synthetic.demonstrators.PEOPLE`: preferences the arm cannot fully
follow, demonstrated by minimum-jerk strokes, not the planner's splines) and per learner
(:data:`planner.learning.incremental.LEARNERS`): starting untrained in the training scene, the person gives
``N_CORRECTIONS`` successive fresh demonstrations of the same preference; after each the learner
updates and the robot plans. Both learners see the very same demonstrations. Reported per run:

- ``steps``: per correction the plan's side, distance error e_i (planner.reward.metrics.distance_error,
  against the mean of four further demonstrations), closest-approach height and clearance errors (m)
  and ‖θ_P‖;
- ``side_flips``: how often the plan left the person's side after having been on it (kept, then
  lost), and ``side_lost`` = side_flips > 0;
- ``max_error_rise``: max_i (e_i − min_{j≤i} e_j), how far the error rose above the best so far;
- ``transfer``: the final weights' plans in the other study scenarios (side kept, error, height and
  clearance errors against that scenario's ground truth);
- ``one_demonstration``: the same comparison in every study scenario for the weights learned from
  the first demonstration alone (what one demonstration teaches).

``ok`` per run: no side lost, rise ≤ ``TARGET_ERROR_RISE``, every transfer on the person's side and
within ``TARGET_TRANSFER_ERROR``. Seeded: the same seed gives the same numbers on any machine (no
timings are reported, so the result never depends on the load).

Run it with ``prefteach bench`` (planner part) or ``python -c "from planner.bench.corrections import
run_corrections; print(run_corrections(quick=True)['summary'])"``.
"""

from __future__ import annotations

import zlib
from typing import Any

import numpy as np

import planner.reward.metrics as metrics
from planner.learning.incremental import LEARNERS, check_learner, learn
from planner.model.context import Context, load_scenario, scenario_names
from planner.model.trajectory import Trajectory
from planner.optimise.plan_memory import remembered_plan
from planner.reward.weights import Weights
from planner.synthetic.demonstrators import PEOPLE, HumanDemonstrator, mean_demonstration

N_CORRECTIONS = 10
TRAINING_SCENARIO = "scenario-1"
GROUND_TRUTH_DEMOS = 4  # the paper's ground truth: the mean of four demonstrations per scenario
TARGET_ERROR_RISE = 0.02  # normalised distance error a correction may add above the best so far
TARGET_TRANSFER_ERROR = 0.12  # planner.bench.benchmarks.TARGET_DISTANCE_ERROR, the acceptance bar in new scenes
# quick mode: the two people of the reported losses (close and low / mid, tighter than the tool)
# plus one who carries high and wide; ≈ 3 × 10 projected and paper steps
QUICK_PEOPLE = ("tight-close-low", "tight-close-mid", "high-close-wide")


def run_corrections(quick: bool = False, seed: int = 0, learners: tuple[str, ...] = LEARNERS) -> dict[str, Any]:
    """``learners`` (default both) on every synthetic person (``quick``: :data:`QUICK_PEOPLE`), JSON-ready.

    ``{"training_scenario", "n_corrections", "people", "runs": {learner: {person: run}}, "summary":
    {learner: {"ok", "people_ok", "side_flips", "max_error_rise", "worst_transfer_error"}}}``.
    """
    names = list(QUICK_PEOPLE) if quick else sorted(PEOPLE)
    contexts = {name: load_scenario(name) for name in scenario_names()}
    for learner in learners:
        check_learner(learner)
    runs: dict[str, dict[str, Any]] = {learner: {} for learner in learners}
    for name in names:
        person = PEOPLE[name]
        demos, truths = _material(person, contexts, seed, zlib.crc32(name.encode()))
        for learner in learners:
            runs[learner][name] = correction_run(person, learner, contexts, demos, truths)
    summary = {learner: _summary(rows) for learner, rows in runs.items()}
    return {
        "training_scenario": TRAINING_SCENARIO,
        "n_corrections": N_CORRECTIONS,
        "people": names,
        "targets": {"error_rise": TARGET_ERROR_RISE, "transfer_error": TARGET_TRANSFER_ERROR},
        "runs": runs,
        "summary": summary,
    }


def _material(
    person: HumanDemonstrator, contexts: dict[str, Context], seed: int, key: int
) -> tuple[list[Trajectory], dict[str, Trajectory]]:
    """The person's N_CORRECTIONS training demonstrations and each scenario's ground-truth mean.

    ``key`` names the person in the seed (a hash of their name), so a person's demonstrations are
    the same whichever other people are run.
    """
    truth_rng = np.random.default_rng([seed, key, 0])
    truths = {
        name: mean_demonstration(person.ground_truth(ctx, GROUND_TRUTH_DEMOS, truth_rng))
        for name, ctx in contexts.items()
    }
    demo_rng = np.random.default_rng([seed, key, 1])
    demos = [person.demonstrate(contexts[TRAINING_SCENARIO], demo_rng) for _ in range(N_CORRECTIONS)]
    return demos, truths


def correction_run(
    person: HumanDemonstrator,
    learner: str,
    contexts: dict[str, Context],
    demos: list[Trajectory],
    truths: dict[str, Trajectory],
) -> dict[str, Any]:
    """One person, one learner: learn from each demonstration in turn in the training scene (module doc)."""
    ctx = contexts[TRAINING_SCENARIO]
    weights = Weights()
    steps = []
    first: dict[str, Any] = {}
    for demo in demos:
        weights = learn(ctx, demo, weights, learner=learner)
        if not first:
            first = {
                name: _compare(c, remembered_plan(c, weights).trajectory, truths[name], person.side)
                for name, c in contexts.items()
            }
        row = _compare(ctx, remembered_plan(ctx, weights).trajectory, truths[TRAINING_SCENARIO], person.side)
        steps.append({**row, "weight_norm": float(np.linalg.norm(weights.path))})
    errors = np.array([s["distance_error"] for s in steps])
    rise = float(np.max(errors - np.minimum.accumulate(errors)))
    flips = _side_losses([s["side_kept"] for s in steps])
    transfer = {
        name: _compare(c, remembered_plan(c, weights).trajectory, truths[name], person.side)
        for name, c in contexts.items()
        if name != TRAINING_SCENARIO
    }
    ok = (
        flips == 0
        and rise <= TARGET_ERROR_RISE
        and all(t["side_kept"] and t["distance_error"] <= TARGET_TRANSFER_ERROR for t in transfer.values())
    )
    return {
        "steps": steps,
        "side_flips": flips,
        "side_lost": flips > 0,
        "max_error_rise": rise,
        "final_error": float(errors[-1]),
        "transfer": transfer,
        "one_demonstration": first,
        "weights": weights.to_dict(),
        "ok": ok,
    }


def _side_losses(kept: list[bool]) -> int:
    """How often the side went from kept to lost (after it was first kept)."""
    return sum(1 for before, now in zip(kept, kept[1:], strict=False) if before and not now)


def _compare(context: Context, trajectory: Trajectory, truth: Trajectory, side: str) -> dict[str, Any]:
    got, want = metrics.closest_approach(context, trajectory), metrics.closest_approach(context, truth)
    return {
        "side": metrics.obstacle_side(context, trajectory),
        "side_kept": metrics.obstacle_side(context, trajectory) == side,
        "distance_error": metrics.distance_error(context, trajectory, truth),
        "height_error_m": got["height"] - want["height"],
        "clearance_error_m": got["clearance"] - want["clearance"],
    }


def _summary(rows: dict[str, Any]) -> dict[str, Any]:
    return {
        "ok": all(r["ok"] for r in rows.values()),
        "people_ok": {name: r["ok"] for name, r in rows.items()},
        "side_flips": {name: r["side_flips"] for name, r in rows.items()},
        "max_error_rise": {name: round(r["max_error_rise"], 4) for name, r in rows.items()},
        "worst_transfer_error": max(t["distance_error"] for r in rows.values() for t in r["transfer"].values()),
        "one_demonstration_worst_m": _worst_one_demonstration(rows),
    }


def _worst_one_demonstration(rows: dict[str, Any]) -> dict[str, dict[str, float]]:
    """The largest |height| and |clearance| errors (m) after one demonstration: training scene, new scenes."""
    out: dict[str, dict[str, float]] = {}
    for where in ("training", "new"):
        cells = [
            row
            for run in rows.values()
            for name, row in run["one_demonstration"].items()
            if (name == TRAINING_SCENARIO) == (where == "training")
        ]
        out[where] = {key: max(abs(c[key]) for c in cells) for key in ("height_error_m", "clearance_error_m")}
    return out
