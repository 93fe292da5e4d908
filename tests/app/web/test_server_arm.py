"""The browser's arm shell: clamped drags, idle arms not stepped, a played plan measured to the end."""

from __future__ import annotations

import time

import numpy as np
import pytest

import planner
from app.web.arms import WORKSPACE_HIGH, TabSimArm
from planner import load_scenario


@pytest.fixture(scope="module")
def arm():
    return TabSimArm(load_scenario("scenario-1"), in_process=True)  # stepped by the ticks' dt, not wall time


def test_a_wild_drag_is_clamped_and_the_arm_stays_valid(arm):
    arm.reset()
    arm.begin_drag("kinesthetic")
    target = arm.set_hand_target(np.array([9.0, 9.0, -3.0]))
    # clamped to the edge of what the arm reaches gripper-down (the box corner x = 0.9 is beyond it)
    assert np.all(target <= WORKSPACE_HIGH) and target[2] > 0.0
    assert abs(planner.GRIPPER_DOWN_REACH.margin(target[None])[0]) < 1e-3
    for _ in range(30):
        snap = arm.advance(1 / 30)
    assert np.all(np.isfinite(snap.q)) and snap.tcp[2] > 0.0 and snap.q.shape == (8,)


def test_an_arm_at_rest_is_not_stepped(arm):
    arm.reset()  # hold at the start
    times = [arm.advance(1 / 30).time for _ in range(60)]
    assert times[-1] == times[-2]  # at rest: the simulation is no longer advanced
    arm.begin_drag("kinesthetic")
    assert arm.advance(1 / 30).time > times[-1]  # a new drag steps it again


@pytest.mark.parametrize("mode", ["hold", "kinesthetic"])
def test_an_idle_arm_in_its_own_process_rests_in_every_mode_and_keeps_wall_time(mode):
    arm = TabSimArm(load_scenario("scenario-1"))
    try:
        if mode != "hold":
            arm.begin_drag(mode)  # compliant, nobody pulling and nothing recording: idle too
        first, rested, deadline = arm.advance(0.0).time, None, time.monotonic() + 20.0
        while rested is None and time.monotonic() < deadline:  # settles, then is no longer stepped
            before = arm.advance(0.0).time
            time.sleep(0.3)
            rested = before if arm.advance(0.0).time == before else None
        assert rested is not None and rested >= first  # at rest at once is fine: it was never pulled
        arm.start_recording()  # a recording keeps the clock running: its duration is wall time
        started = time.monotonic()
        time.sleep(1.0)
        recorded = arm.stop_recording()["t"][-1]
        assert 0.9 <= recorded <= time.monotonic() - started + 0.05
    finally:
        arm.close()


def test_a_plan_played_in_the_browser_is_measured_to_its_end(arm):
    ctx = arm.context
    plan = planner.plan(ctx, planner.Weights.default()).trajectory
    arm.play(plan, speed=4.0)
    for _ in range(5):
        assert arm.advance(1 / 30).executing
    result = arm.finish_execution()  # the tab closed mid-run: the rest runs headless
    assert arm.execution_finished and arm.mode == "hold"
    assert result.rms_error_m < 0.005 and np.allclose(result.executed.x[-1], ctx.goal, atol=0.01)
