"""`prefteach execute --robot franka:HOST` against franky-sim: same report as the simulator, tracked, at the goal."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from planner import Trajectory, load_scenario
from robot import execute_plan
from tests.robot.franky_sim import FrankySimProcess

pytestmark = pytest.mark.franka
ROOT = Path(__file__).resolve().parents[2]


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run(
        [sys.executable, "-m", "app.cli.main", *args], cwd=ROOT, env=env, capture_output=True, text=True, timeout=400
    )


def test_execute_on_franky_sim_reports_like_the_simulator_and_ends_at_the_goal():
    ctx = load_scenario("scenario-1")
    with FrankySimProcess() as server:
        wall = time.perf_counter()
        done = _cli("execute", "--robot", f"franka:{server.host}", "--context", "scenario-1", "--json")
        wall = time.perf_counter() - wall
        assert done.returncode == 0, done.stderr[-3000:]
        doc = json.loads(done.stdout)
        sim_keys = set(execute_plan(ctx, Trajectory(t=[0, 1], x=[ctx.start, ctx.start + [0, -0.1, 0]])).to_dict())
        assert set(doc) == sim_keys and doc["robot"] == "franka"
        assert doc["realtime_factor"] is None and doc["contacts"] is None and doc["cpu_realtime_factor"] is None
        print(
            f"franky-sim tracking: rms {doc['rms_error_m'] * 1e3:.2f} mm, max {doc['max_error_m'] * 1e3:.2f} mm, "
            f"final {doc['final_error_m'] * 1e3:.2f} mm; {wall:.0f} s wall; load {os.getloadavg()[0]:.1f}"
        )
        assert doc["rms_error_m"] <= 0.008 and doc["max_error_m"] <= 0.020
        assert doc["joint_limit_violations"] == 0 and doc["max_torque_ratio"] < 1.0
        assert "connected to a Franka fr3" in done.stderr
        import franky

        robot = franky.Robot(server.host, realtime_config=franky.RealtimeConfig.Ignore)
        ee = np.array(robot.current_cartesian_state.pose.end_effector_pose.translation)
        assert np.linalg.norm(ee[:2] - ctx.goal[:2]) < 0.01, ee


def test_a_bad_robot_value_is_one_clear_line():
    done = _cli("execute", "--robot", "franka", "--context", "scenario-1", "--json")
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.strip().splitlines() == [
        "prefteach: error: robot: 'franka' is not a robot; use 'sim' or 'franka:HOST' (e.g. franka:172.16.0.2)"
    ]
