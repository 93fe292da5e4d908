"""Experiment 2's dummies: each breaks exactly the preference it is named for, and no other."""

from __future__ import annotations

import numpy as np
import pytest

from planner import InvalidInputError, load_scenario, scenario_names
from planner.model.tool import TOOL
from planner.reward.dummies import DUMMY_KINDS, PREFERENCES, TOOL_GAP, dummy_trajectory, passing, preferences_met
from planner.synthetic.demonstrators import Demonstrator, mean_demonstration

# a participant following experiment 2's instructions: close side, far from the bag, high
PREDEFINED = Demonstrator(side="close", height_m=0.30, clearance_m=0.15)


@pytest.mark.parametrize("name", scenario_names())
@pytest.mark.parametrize("with_reference", [False, True])
def test_each_dummy_meets_two_of_three_preferences(name, with_reference):
    ctx = load_scenario(name)
    reference = None
    if with_reference:
        reference = mean_demonstration([PREDEFINED.demonstrate(ctx, np.random.default_rng(i)) for i in range(4)])
        assert all(preferences_met(ctx, reference).values())  # the ground truth meets all three
    for kind, broken in DUMMY_KINDS.items():
        traj = dummy_trajectory(ctx, kind, reference=reference)
        met = preferences_met(ctx, traj)
        assert met == {p: p != broken for p in PREFERENCES}, (kind, met)
        assert passing(ctx, traj.x).clearance > 0.01  # never into the obstacle
        assert TOOL.clearance(traj.x, ctx.obstacle_center, ctx.obstacle_radius).min() >= TOOL_GAP - 1e-9  # nor the hand
        assert traj.x[:, 2].min() - TOOL.depth > ctx.table_height  # never into the table, not even the held object
        assert np.allclose(traj.x[[0, -1]], [ctx.start, ctx.goal]) and np.allclose(traj.v[[0, -1]], 0)


def test_a_dummy_keeps_the_participants_own_height():
    ctx = load_scenario("scenario-2")
    tall = Demonstrator(side="close", height_m=0.40, clearance_m=0.2)
    reference = mean_demonstration([tall.demonstrate(ctx, np.random.default_rng(i)) for i in range(4)])
    far_side = dummy_trajectory(ctx, "far_side", reference=reference)
    assert passing(ctx, far_side.x).height == pytest.approx(passing(ctx, reference.x).height, abs=0.02)


def test_duration_is_honoured_and_bad_arguments_are_named():
    ctx = load_scenario("scenario-1")
    assert dummy_trajectory(ctx, "low", duration=6.5).duration == pytest.approx(6.5)
    with pytest.raises(InvalidInputError, match="^kind: unknown dummy 'sideways'"):
        dummy_trajectory(ctx, "sideways")
    with pytest.raises(InvalidInputError, match="^duration:"):
        dummy_trajectory(ctx, "low", duration=float("nan"))
