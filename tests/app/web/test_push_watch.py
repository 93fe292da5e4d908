"""A push during a simulated execution: detected, learned from, re-planned, handed over without a jump."""

from __future__ import annotations

import numpy as np
import pytest

import planner
from app.web.arms.sim_arm import SimArm
from robot.exceptions import PushLimitError
from robot.pushes import FORCE_LIMIT_N, PushDetector

DT = 1 / 30


def _run(arm: SimArm, seconds: float) -> None:
    for _ in range(int(round(seconds / DT))):
        arm.advance(DT)


def test_a_push_up_is_learned_replanned_and_handed_over_without_a_jump() -> None:
    ctx = planner.load_scenario("scenario-1")
    weights = planner.Weights()
    first = planner.plan(ctx, weights)
    arm = SimArm(ctx)
    arm.play(first.trajectory)
    _run(arm, 2.0)
    arm.set_hand_target(arm.advance(DT).tcp + [0.0, 0.0, 0.06])  # 18 N up, the spring of the drag
    _run(arm, 0.4)
    assert arm.take_push() is None  # still pushing
    arm.let_go()
    _run(arm, 0.2)
    push = arm.take_push()
    assert push is not None and arm.take_push() is None  # reported once
    assert 1.9 < push.time_s < 2.2 and push.force_n[:, 2].mean() > 5.0
    frozen = arm.advance(DT)
    _run(arm, 0.3)  # waiting for the plan: the arm does not move on in simulated time
    assert arm.advance(DT).time == pytest.approx(frozen.time)
    lesson = planner.learn_from_push(ctx, weights, first, planner.Push(push.time_s, push.force_n, push.dt_s))
    assert lesson.understood.get("path") == "higher"
    new = planner.replan(ctx, lesson.weights, push.position, push.velocity)
    jump_x = float(np.linalg.norm(new.trajectory.x[0] - push.position))
    jump_v = float(np.linalg.norm(new.trajectory.v[0] - push.velocity))
    assert jump_x <= 1e-3 and jump_v <= 0.05, (jump_x, jump_v)
    arm.continue_with(new.trajectory)
    # the arm tracks the new plan from where it was: the first ticks stay within a millimetre of it
    tcp = arm.advance(0.002).tcp
    assert np.linalg.norm(tcp - new.trajectory.x[0]) < 1e-3
    while not arm.execution_finished:
        arm.advance(0.1)
    result = arm.finish_execution()
    assert np.linalg.norm(result.executed.x[-1] - ctx.goal) < 0.01  # reached the goal along the new plan


def test_a_push_over_the_limit_ends_in_a_hold_with_one_message() -> None:
    ctx = planner.load_scenario("scenario-1")
    arm = SimArm(ctx)
    arm.play(planner.plan(ctx).trajectory)
    _run(arm, 1.0)
    arm._sim.apply_external_force([0.0, 0.0, 2 * FORCE_LIMIT_N])  # harder than any drag (capped at 30 N)
    _run(arm, 0.3)
    arm._sim.apply_external_force([0.0, 0.0, 0.0])
    assert arm.execution_finished and arm.mode == "hold"
    with pytest.raises(PushLimitError, match="over 45 N: the arm holds"):
        arm.finish_execution()


def test_an_execution_nobody_touches_has_no_push() -> None:
    ctx = planner.load_scenario("scenario-2")
    arm = SimArm(ctx)
    arm.play(planner.plan(ctx).trajectory)
    while not arm.execution_finished:
        arm.advance(DT)
        assert arm.take_push() is None
    arm.finish_execution()


def test_the_detector_needs_the_force_to_last() -> None:
    d = PushDetector(dt_s=0.01)
    knock = [d.feed(0.01 * i, [0.0, 20.0 if i < 3 else 0.0, 0.0]) for i in range(10)]  # 30 ms: shorter than onset
    assert "ended" not in knock and d.last is None
