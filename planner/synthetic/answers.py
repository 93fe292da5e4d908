"""How a synthetic person answers a comparison question: from their own preferred motion, never the reward.

The cost of a motion to a person is its normalised distance error from their preferred motion in
that scene (:func:`planner.reward.metrics.distance_error`; the mean of their demonstrations there)
plus ``SPEED_WEIGHT`` × the mean relative difference of its 16 segment speeds from theirs. They
say "about the same" when the two costs differ by less than ``SAME_BELOW``, else pick A with
probability σ(``BETA_PERSON``·(cost_B − cost_A)): Boltzmann noise, drawn from the ``rng`` given.

Example (a person's cost of their own motion is nothing, and they prefer it to a straight line):
    >>> from planner.model.context import load_scenario
    >>> from planner.synthetic.demonstrators import PRESETS
    >>> ctx = load_scenario("scenario-1")
    >>> own = PRESETS["far-high"].demonstrate(ctx, np.random.default_rng(0))
    >>> line = Trajectory(t=own.t, x=np.linspace(ctx.start, ctx.goal, len(own.t)))
    >>> motion_cost(ctx, own, own), answer_comparison(ctx, own, line, own, np.random.default_rng(0))
    (0.0, 'a')
"""

from __future__ import annotations

import numpy as np

from planner.model.context import Context
from planner.model.trajectory import Trajectory
from planner.reward.features import segments
from planner.reward.metrics import distance_error

BETA_PERSON = 100.0  # per unit of cost: motions 0.01 apart in distance error are told apart 73:27
SAME_BELOW = 0.002  # cost difference under which a person says "about the same"
SPEED_WEIGHT = 0.1  # a 10 % speed difference costs as much as 1 % of the start-goal distance off the path


def motion_cost(context: Context, motion: Trajectory, preferred: Trajectory) -> float:
    """What ``motion`` costs a person whose own motion in ``context`` is ``preferred`` (module doc; ≥ 0)."""
    mine, theirs = segments(context, motion)[0], segments(context, preferred)[0]
    speed = float(np.mean(np.abs(mine - theirs)) / np.mean(theirs))
    return distance_error(context, motion, preferred) + SPEED_WEIGHT * speed


def answer_comparison(
    context: Context, a: Trajectory, b: Trajectory, preferred: Trajectory, rng: np.random.Generator
) -> str:
    """``"a"``, ``"b"`` or ``"same"``: the answer of a person whose own motion is ``preferred`` (module doc)."""
    cost_a, cost_b = (motion_cost(context, m, preferred) for m in (a, b))
    if abs(cost_a - cost_b) < SAME_BELOW:
        return "same"
    return "a" if rng.uniform() < 1.0 / (1.0 + np.exp(-BETA_PERSON * (cost_b - cost_a))) else "b"
