"""Benchmark ``questions``: do comparison questions teach more than a demonstration alone?

Synthetic people (:data:`planner.synthetic.demonstrators.PRESETS`) demonstrate once in scenario 1;
a :class:`planner.Belief` starts from that demonstration and asks up to ``max(CHECKPOINTS)``
questions there (every fifth about the speeds, the others about the path), chosen by information
gain, or at random among the same candidates. Each person answers from their own preferred motion
(the mean of four of their demonstrations in that scene), never from the planner's reward, as
:func:`planner.synthetic.answers.answer_comparison` says (Boltzmann noise seeded by (seed, question)).

Figures, per strategy, after 0 (the demonstration alone; also today's ``projected`` learner on the
same demonstration, the bar the belief must meet before it becomes the app's default), 5 and 10
questions: the mean normalised distance error of the plans over the three study scenes and
``NEW_SCENES`` generated ones
(:func:`planner.bench.cases.random_scene`, fixed seed ``SCENE_SEED``, never used to tune anything).
People whose first demonstration is poor (``POOR``: 8 cm too low, or on the wrong side by mistake)
must be repaired within 10 questions: the plan in scenario 1 passes on their side, its closest
approach within ``REPAIR_HEIGHT_M`` of their height. Question latency: from an answer to the next
question (the belief's update and the question's planning), p90 over every question asked.

Example (the quick people's settings):
    >>> len(QUICK_PEOPLE), CHECKPOINTS
    (4, (5, 10))
"""

from __future__ import annotations

import sys
import time
from dataclasses import replace
from typing import Any

import numpy as np

from planner.bench.cases import random_scene
from planner.learning.belief import Belief
from planner.learning.incremental import learn
from planner.learning.questions import Question
from planner.model.context import Context, load_scenario, scenario_names
from planner.model.trajectory import Trajectory
from planner.optimise.planning import plan
from planner.reward.metrics import closest_approach, distance_error, obstacle_side
from planner.reward.weights import Weights
from planner.synthetic.answers import BETA_PERSON, SAME_BELOW, SPEED_WEIGHT, answer_comparison
from planner.synthetic.demonstrators import PRESETS, Demonstrator, mean_demonstration

CHECKPOINTS = (5, 10)  # questions after which the plans are scored
SEEDS = (0, 1, 2)  # per preset person: demonstration noise, belief chains, answers
NEW_SCENES = 9
SCENE_SEED = 2021
REPAIR_HEIGHT_M = 0.04
TARGET_LATENCY_S = 1.0
STRATEGIES = ("information_gain", "random")
# (preset, seed, what is wrong with the first demonstration): 8 cm too low, or the other side
POOR: list[tuple[str, int, str | None]] = [
    ("far-high", 0, "low"),
    ("close-high-wide", 0, "low"),
    ("slow-near", 0, "side"),
    ("far-low-near", 0, "side"),
]
QUICK_PEOPLE: list[tuple[str, int, str | None]] = [
    ("far-high", 0, None),
    ("slow-near", 0, None),
    ("far-high", 0, "low"),
    ("slow-near", 0, "side"),
]


def run_questions(
    quick: bool = False,
    people: list[tuple[str, int, str | None]] | None = None,
    checkpoints: tuple[int, ...] | None = None,
) -> dict[str, Any]:
    """The ``questions`` benchmark (module doc) as a JSON-ready dict; ``quick``: 4 people, 5 questions, 3 new scenes."""
    if people is None:
        default: list[tuple[str, int, str | None]] = [(name, s, None) for name in sorted(PRESETS) for s in SEEDS]
        people = QUICK_PEOPLE if quick else default + POOR
    checkpoints = checkpoints or ((5,) if quick else CHECKPOINTS)
    scenes = [load_scenario(n) for n in scenario_names()]
    scenes += [
        random_scene(np.random.default_rng([SCENE_SEED, i]), f"new-{i}") for i in range(3 if quick else NEW_SCENES)
    ]
    rows, latencies = [], []
    for k, (name, seed, flaw) in enumerate(people):
        _log(f"planner: questions {k + 1}/{len(people)} ({name}, seed {seed}, first demonstration {flaw or 'good'})")
        row, lat = _run_person(PRESETS[name], seed, flaw, scenes, checkpoints)
        rows.append({"person": name, "seed": seed, "flaw": flaw, **row})
        latencies += lat
    return {"people": rows, "summary": _summary(rows, latencies, checkpoints), **_settings(scenes, checkpoints)}


def _run_person(
    person: Demonstrator, seed: int, flaw: str | None, scenes: list[Context], checkpoints: tuple[int, ...]
) -> tuple[dict[str, Any], list[float]]:
    rng = np.random.default_rng([seed, 17])
    truths = [mean_demonstration(person.ground_truth(c, 4, rng)) for c in scenes]
    shown = person
    if flaw == "low":
        shown = replace(person, height_m=max(person.height_m - 0.08, 0.02))
    elif flaw == "side":
        shown = replace(person, side="far" if person.side == "close" else "close")
    demo = shown.demonstrate(scenes[0], rng)
    start = Belief.from_demonstration(scenes[0], demo, seed=seed)
    today = learn(scenes[0], demo)  # today's default learner on the same demonstration, for comparison
    errors = {"none": _errors(start.weights(), scenes, truths), "projected": _errors(today, scenes, truths)}
    out: dict[str, Any] = {"errors": errors, "repair": {}}
    latencies: list[float] = []
    for strategy in STRATEGIES:
        belief, asked, stopped = start, 0, set[str]()
        question = _ask(belief, scenes[0], 1, strategy, seed, stopped)
        for q in range(1, max(checkpoints) + 1):
            if question is not None:
                noise = np.random.default_rng([seed, q])
                answer = answer_comparison(scenes[0], question.a, question.b, truths[0], noise)
                belief = belief.tell(question, answer)
                asked += 1
            t0 = time.perf_counter()
            question = _ask(belief, scenes[0], q + 1, strategy, seed, stopped)
            latencies.append(time.perf_counter() - t0 if question is not None else float("nan"))
            if q in checkpoints:
                out["errors"][f"{strategy}@{q}"] = _errors(belief.weights(), scenes, truths)
                got = plan(scenes[0], belief.weights()).trajectory
                out["repair"][f"{strategy}@{q}"] = {
                    "side_kept": obstacle_side(scenes[0], got) == person.side,
                    "height_error_m": closest_approach(scenes[0], got)["height"]
                    - closest_approach(scenes[0], truths[0])["height"],
                    "asked": asked,
                }
    return out, latencies


def _ask(belief: Belief, context: Context, q: int, strategy: str, seed: int, stopped: set[str]) -> Question | None:
    """The q-th question (every fifth about speeds); a part past its stop rule hands over to the other."""
    order = ["velocity", "path"] if q % 5 == 0 else ["path", "velocity"]
    for part in order:
        if part in stopped:
            continue
        question = belief.ask(context, part, strategy, seed=seed * 1000 + q)
        if question is not None:
            return question
        stopped.add(part)
    return None


def _errors(weights: Weights, scenes: list[Context], truths: list[Trajectory]) -> dict[str, float]:
    errors = [distance_error(c, plan(c, weights).trajectory, t) for c, t in zip(scenes, truths, strict=True)]
    return {"study": float(np.mean(errors[:3])), "new": float(np.mean(errors[3:])), "all": float(np.mean(errors))}


def _summary(rows: list[dict[str, Any]], latencies: list[float], checkpoints: tuple[int, ...]) -> dict[str, Any]:
    keys = ["projected", "none"] + [f"{s}@{q}" for q in checkpoints for s in STRATEGIES]
    mean = {
        key: {part: float(np.mean([r["errors"][key][part] for r in rows])) for part in ("study", "new", "all")}
        for key in keys
    }
    asked = [lat for lat in latencies if np.isfinite(lat)]
    p90 = float(np.percentile(asked, 90)) if asked else float("nan")
    last = f"information_gain@{max(checkpoints)}"
    poor = [r for r in rows if r["flaw"]]
    repaired = [
        r["repair"][last]["side_kept"] and abs(r["repair"][last]["height_error_m"]) <= REPAIR_HEIGHT_M for r in poor
    ]
    met: dict[str, bool] = {}
    lines = []
    for q in checkpoints:
        ig, rnd, none = (mean[k]["all"] for k in (f"information_gain@{q}", f"random@{q}", "none"))
        name = f"questions: after {q}, information gain < random < no questions (mean error)"
        met[name] = ig < rnd < none
        lines.append(f"{'PASS' if met[name] else 'FAIL'} {name}: {ig:.4f} / {rnd:.4f} / {none:.4f}")
    name = f"questions: every poor first demonstration repaired within {max(checkpoints)} (side, height ±4 cm)"
    met[name] = bool(poor) and all(repaired)
    lines.append(f"{'PASS' if met[name] else 'FAIL'} {name}: {sum(repaired)} of {len(poor)}")
    name = f"questions: latency p90 <= {TARGET_LATENCY_S:.0f} s"
    met[name] = p90 <= TARGET_LATENCY_S
    lines.append(f"{'PASS' if met[name] else 'FAIL'} {name}: {p90:.2f} s over {len(asked)} questions")
    return {
        "mean_error": mean,
        "latency_p90_s": p90,
        "latency_median_s": float(np.median(asked)) if asked else None,
        "repaired": f"{sum(repaired)}/{len(poor)}",
        "targets_met": met,
        "targets": lines,
    }


def _settings(scenes: list[Context], checkpoints: tuple[int, ...]) -> dict[str, Any]:
    return {
        "beta_person": BETA_PERSON,
        "same_below": SAME_BELOW,
        "speed_weight": SPEED_WEIGHT,
        "seeds": list(SEEDS),
        "scene_seed": SCENE_SEED,
        "scenes": [c.name for c in scenes],
        "checkpoints": list(checkpoints),
    }


def _log(message: str) -> None:
    print(message, file=sys.stderr, flush=True)
