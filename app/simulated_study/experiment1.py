"""Experiment 1 (user-defined preferences): feedback given until the participant is satisfied.

As in the paper: in scenario 1 the participant gives a path demonstration and a separate
velocity demonstration (the training step counts as one feedback; the velocity one is a second
full carrying demonstration learned with ``part="velocity"``, where the paper's participants
moved along a straight line — our demonstrators always carry around the obstacle); the robot plans; while the
participant is not satisfied they give a corrective (path) demonstration, up to a cap; then
scenarios 2 and 3 start from what was learned so far, where only corrections count. Speed is
trained once and never corrected, as the paper's participants were told.

A simulated participant is *satisfied* when the plan passes on their side and its normalised
distance error to their intended path (the mean of four of their demonstrations, which the
learner never sees) is at most ``threshold``.
"""

from __future__ import annotations

from typing import Any

from app.domain.protocol import GROUND_TRUTH_PER_SCENARIO, SCENARIOS
from app.simulated_study.participants import SimulatedParticipant
from planner import Weights, learn, load_scenario, plan
from planner.reward import distance_error, obstacle_side, speed_ratio
from planner.synthetic import mean_demonstration

# 0.08 of the start–goal distance (≈ 6–9 cm in the study scenes): the width of a hand, about the
# tolerance people showed when they accepted the paper's plans (its errors were 0.14–0.20 with
# real demonstrations, which also carried the participants' own inconsistency).
SATISFIED_ERROR = 0.08
# Corrections allowed per scenario (the paper capped each scenario at 10 minutes).
MAX_CORRECTIONS = 5


def _speed_kept(style: str, ratio: float | None) -> bool | None:
    """Whether the plan's near/far speed ratio goes the participant's way (None: no preference)."""
    if style == "constant" or ratio is None:
        return None
    return ratio < 1.0 if style == "slow-near" else ratio > 1.0


def run_experiment1(
    participant: SimulatedParticipant, threshold: float = SATISFIED_ERROR, max_corrections: int = MAX_CORRECTIONS
) -> dict[str, Any]:
    """One participant's experiment 1: per scenario the feedback count and how the plan ended."""
    rng = participant.rng("exp1")
    person = participant.free
    weights = Weights()
    out: dict[str, Any] = {}
    for name in SCENARIOS:
        ctx = load_scenario(name)
        intent = mean_demonstration(person.ground_truth(ctx, GROUND_TRUTH_PER_SCENARIO, rng))
        feedback = 0
        if name == SCENARIOS[0]:
            weights = learn(ctx, person.demonstrate(ctx, rng), weights, part="path")
            weights = learn(ctx, person.demonstrate(ctx, rng), weights, part="velocity")
            feedback = 1  # the paper counts the training step in task 1 as feedback
        first_error = None
        while True:
            traj = plan(ctx, weights).trajectory
            error = distance_error(ctx, traj, intent)
            first_error = error if first_error is None else first_error
            satisfied = error <= threshold and obstacle_side(ctx, traj) == person.side
            if satisfied or feedback >= max_corrections + (name == SCENARIOS[0]):
                break
            weights = learn(ctx, person.demonstrate(ctx, rng), weights, part="path")
            feedback += 1
        out[name] = {
            "feedback": feedback,
            "satisfied": bool(satisfied),
            "first_error": first_error,
            "final_error": error,
            "speed_ratio": speed_ratio(ctx, traj),
            "speed_kept": _speed_kept(participant.speed_style, speed_ratio(ctx, traj)),
        }
    return {"participant": participant.id, "speed_style": participant.speed_style, "scenarios": out}


def summarise_experiment1(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """Per scenario: feedback counts (all, mean), how many ended satisfied, speed styles kept."""
    out: dict[str, Any] = {}
    for name in SCENARIOS:
        rows = [run["scenarios"][name] for run in runs]
        counts = [row["feedback"] for row in rows]
        speed = [row["speed_kept"] for row in rows if row["speed_kept"] is not None]
        out[name] = {
            "feedback": counts,
            "feedback_mean": sum(counts) / len(counts),
            "satisfied": sum(row["satisfied"] for row in rows),
            "participants": len(rows),
            "first_error_mean": sum(row["first_error"] for row in rows) / len(rows),
            "speed_kept": sum(speed),
            "speed_preferences": len(speed),
        }
    return out
