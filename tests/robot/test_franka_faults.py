"""Faults on the Franka backend against franky-sim: a vanished server, a user's stop, a push off the path, a bad plan.

Each ends in one specific RobotError with a clear message, never a half-done result.
"""

from __future__ import annotations

import os
import threading
import time

import mujoco
import numpy as np
import pytest

from planner import Context, Trajectory
from robot.exceptions import (
    ConnectionLostError,
    ReflexError,
    StopRequestedError,
    UnreachableTargetError,
    WorkspaceExitError,
)
from robot.franka import FrankaArm
from tests.robot.franky_sim import FrankySimProcess, embedded_sim
from tests.robot.helpers import min_jerk

pytestmark = pytest.mark.franka
GOAL = np.array([0.45, -0.30, 0.30])


def _task(arm: FrankaArm, seconds: float = 5.0) -> tuple[Context, Trajectory]:
    """A move from where franky-sim's arm starts (no approach needed) to GOAL, obstacle out of the way."""
    start = arm.current_tcp()
    ctx = Context(start=start, goal=GOAL, obstacle_center=[0.3, 0.5, 0.1], obstacle_radius=0.05)
    return ctx, min_jerk(start, GOAL, seconds)


def _execute_in_thread(arm: FrankaArm, ctx: Context, traj: Trajectory) -> tuple[threading.Thread, list[object]]:
    outcome: list[object] = []

    def run() -> None:
        try:
            outcome.append(arm.execute(ctx, traj))
        except Exception as exc:  # the test inspects what came out
            outcome.append(exc)

    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    return thread, outcome


def _wait_robot_time(arm: FrankaArm, seconds: float, timeout: float = 60.0) -> None:
    t0, wall = arm._loop.t_robot, time.perf_counter()
    while arm._loop.t_robot - t0 < seconds and time.perf_counter() - wall < timeout:
        time.sleep(0.005)


def test_a_killed_server_is_a_lost_connection_and_a_new_arm_connects_after_a_restart():
    server = FrankySimProcess().start()
    try:
        arm = FrankaArm(server.host)
        ctx, traj = _task(arm)
        thread, outcome = _execute_in_thread(arm, ctx, traj)
        _wait_robot_time(arm, 1.0)
        killed = time.perf_counter()
        server.kill()
        thread.join(30)
        noticed = time.perf_counter() - killed
        assert len(outcome) == 1 and isinstance(outcome[0], ConnectionLostError), outcome
        print(f"connection loss noticed after {noticed:.2f} s: {outcome[0]}")
        assert noticed < 3.0 and "connect again" in str(outcome[0])
        assert outcome[0].tcp is not None
        with pytest.raises(ConnectionLostError):  # the arm stays unusable: no silent reconnect
            arm.current_tcp()
        arm.close()
        server = FrankySimProcess(server.host).start()  # the controller is back on the same address
        again = FrankaArm(server.host)
        assert np.linalg.norm(again.current_tcp() - [0.554, 0.0, 0.521]) < 0.01
        again.close()
    finally:
        server.stop()


def test_stop_halts_the_arm_within_half_a_second():
    with FrankySimProcess() as server:
        arm = FrankaArm(server.host)
        try:
            ctx, traj = _task(arm, seconds=4.0)
            thread, outcome = _execute_in_thread(arm, ctx, traj)
            _wait_robot_time(arm, 1.5)  # mid-move: the minimum-jerk blend is near its top speed
            moving = arm.tcp_speed()
            t_stop = arm._loop.t_robot
            arm.stop()
            thread.join(30)
            assert len(outcome) == 1 and isinstance(outcome[0], StopRequestedError), outcome
            _wait_robot_time(arm, 0.5 - (arm._loop.t_robot - t_stop))
            speeds = []
            for _ in range(20):  # 20 states over the next ~20 ms of robot time
                speeds.append(arm.tcp_speed())
                _wait_robot_time(arm, 0.001)
            after = float(np.median(speeds))
            print(f"speed {moving:.3f} m/s before stop(), {after * 1e3:.2f} mm/s 0.5 s (robot time) after")
            assert moving > 0.1 and after < 0.005
            assert arm.mode == "hold"
            held = arm.current_tcp()
            arm.advance(0.3)
            assert np.linalg.norm(arm.current_tcp() - held) < 0.002  # it holds where it stopped
        finally:
            arm.close()


def test_a_reflex_mid_execution_is_a_reflex_error_and_the_arm_holds_again():
    import franky

    with FrankySimProcess() as server:
        arm = FrankaArm(server.host)
        try:
            ctx, traj = _task(arm)
            tracker = arm._loop._tracker
            real_tick = tracker.tick
            calls = [0]

            def tick():  # the controller's reflex, as libfranka reports it, after ~1 s of tracking
                calls[0] += 1
                if calls[0] == 400:
                    raise franky.ControlException(
                        'libfranka: Move command aborted: motion aborted by reflex! ["cartesianReflex"]'
                    )
                return real_tick()

            tracker.tick = tick
            thread, outcome = _execute_in_thread(arm, ctx, traj)
            thread.join(60)
            assert len(outcome) == 1 and isinstance(outcome[0], ReflexError), outcome
            assert "cartesianReflex" in str(outcome[0]) and "run again" in str(outcome[0])
            assert arm.mode == "hold" and arm._loop._tracker is not tracker  # a fresh hold after recovery
            held = arm.current_tcp()
            arm.advance(0.3)
            assert np.linalg.norm(arm.current_tcp() - held) < 0.003
        finally:
            arm.close()


def test_a_plan_out_of_reach_is_refused_before_the_arm_moves():
    with FrankySimProcess() as server:
        arm = FrankaArm(server.host)
        try:
            before = arm.current_tcp()
            ctx, _ = _task(arm)
            behind = Trajectory(t=[0.0, 8.0], x=[before, [-0.45, 0.1, 0.3]])
            with pytest.raises(UnreachableTargetError, match="out of the Panda's gripper-down reach"):
                arm.execute(ctx, behind)
            arm.advance(0.3)
            assert np.linalg.norm(arm.current_tcp() - before) < 0.001 and arm.mode == "hold"
        finally:
            arm.close()


def test_a_push_far_off_the_path_stops_in_a_hold():
    with embedded_sim() as (host, sim):
        arm = FrankaArm(host)
        try:
            ctx, traj = _task(arm)
            body = sim.model.body("robot0_hand").id
            thread, outcome = _execute_in_thread(arm, ctx, traj)
            _wait_robot_time(arm, 1.0)
            sim.data.xfrc_applied[body, :3] = [0.0, 0.0, 150.0]  # someone lifts the hand hard
            thread.join(60)
            sim.data.xfrc_applied[body] = 0.0
            assert len(outcome) == 1 and isinstance(outcome[0], WorkspaceExitError), outcome
            assert "off its plan" in str(outcome[0]) and arm.mode == "hold"
            mujoco.mj_forward(sim.model, sim.data)
        finally:
            arm.close()
    print(f"load average {os.getloadavg()[0]:.1f}")
