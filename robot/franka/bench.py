"""Figures of the Franka backend against franky-sim for ``prefteach bench`` (when franky and franky-sim are installed).

``franka_figures(quick)`` starts ``franky-sim --simulator mujoco`` on a loopback address, then:

- ``tracking``: a :class:`robot.franka.FrankaArm` executes scenario 1's default plan (after its
  approach): RMS / max / final error (mm) and ``clock_ratio``, robot seconds per wall second
  (franky-sim's 1 kHz loop falls behind the wall clock on a loaded machine; a real arm is 1.0);
- ``latency_ms``: set target → state seen, median and 95th percentile of :data:`TRIALS` steps:
  ``command_echo`` (a new Cartesian target until the robot's state reports a changed commanded
  torque τ_J,d: the network round trip plus franky's control cycle), in wall and robot
  milliseconds, and ``motion`` (a 5 mm target step under 2000 N/m until the measured end effector
  has moved 0.5 mm toward it: the round trip plus the arm's response), in robot milliseconds;
- ``load_average``: the 1-minute load when the figures were taken (they depend on it).

Returns ``{"skipped": reason}`` when franky or franky-sim is missing.

Example (the figures take a minute; ``prefteach bench`` prints them):
    >>> TRIALS, STEP_M
    (20, 0.005)
"""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

from planner import Weights, load_scenario, plan
from robot.franka.arm import FrankaArm
from robot.franka.connection import import_franky

TRIALS = 20
STEP_M = 0.005  # the target's step for the latency (m)
MOVED_M = 0.0005  # ... seen once the TCP has moved this far toward it
READY = re.compile(r"Connect to the server using '([0-9.]+)'")


def _start_server() -> tuple[subprocess.Popen[str], str]:
    """franky-sim on the first free loopback address (it prints which), and that address."""
    exe = Path(sys.executable).with_name("franky-sim")
    cmd = str(exe) if exe.exists() else (shutil.which("franky-sim") or "franky-sim")
    proc = subprocess.Popen([cmd, "--simulator", "mujoco"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert proc.stdout is not None
    for line in proc.stdout:
        match = READY.search(line)
        if match:
            # keep reading what it prints so its pipe never fills
            threading.Thread(target=proc.stdout.read, daemon=True).start()
            return proc, match.group(1)
    raise RuntimeError("franky-sim exited before serving")


def _latency(franky: Any, host: str) -> dict[str, float]:
    """Step the target ±STEP_M in z under a 2000 N/m tracker; time the torque echo and the first motion."""
    robot = franky.Robot(host, realtime_config=franky.RealtimeConfig.Ignore)
    tracker = franky.CartesianImpedanceTracker(robot, translational_stiffness=2000.0)
    echo_wall, echo_robot, motion_robot = [], [], []
    try:
        pose = robot.current_pose.end_effector_pose
        x0, quat = np.array(pose.translation, dtype=float), np.array(pose.quaternion, dtype=float)
        for k in range(TRIALS):
            time.sleep(0.3)  # at rest at the last target
            before = robot.state
            tau0, t0 = np.array(before.tau_J_d, dtype=float), float(before.time.to_sec())
            z0 = float(before.O_T_EE.translation[2])
            sign = 1.0 - 2.0 * (k % 2)
            wall0 = time.perf_counter()
            tracker.set_target(franky.Affine(x0 + [0.0, 0.0, sign * STEP_M * (k % 2 == 0)], quat))
            echoed = False
            while time.perf_counter() - wall0 < 2.0:
                state = robot.state
                t = float(state.time.to_sec())
                if not echoed and np.max(np.abs(np.array(state.tau_J_d, dtype=float) - tau0)) > 0.05:
                    echoed = True
                    echo_wall.append((time.perf_counter() - wall0) * 1e3)
                    echo_robot.append((t - t0) * 1e3)
                if sign * (float(state.O_T_EE.translation[2]) - z0) >= MOVED_M:
                    motion_robot.append((t - t0) * 1e3)
                    break
    finally:
        tracker.stop()

    def stats(name: str, ms: list[float]) -> dict[str, float]:
        return {f"{name}_median": float(np.median(ms)), f"{name}_p95": float(np.percentile(ms, 95))}

    return {
        **stats("command_echo_wall", echo_wall),
        **stats("command_echo_robot", echo_robot),
        **stats("motion_robot", motion_robot),
    }


def franka_figures(quick: bool) -> dict[str, Any]:
    """The Franka backend's figures (module doc); ``quick`` skips the full plan's tracking."""
    if importlib.util.find_spec("franky") is None or importlib.util.find_spec("franky_sim") is None:
        return {"skipped": "franky-control and franky-sim are not installed (pip install -e '.[test]')"}
    franky = import_franky()
    server, host = _start_server()
    try:
        figures: dict[str, Any] = {"latency_ms": _latency(franky, host)}
        arm = FrankaArm(host)
        try:
            if not quick:
                ctx = load_scenario("scenario-1")
                result = arm.execute(ctx, plan(ctx, Weights()).trajectory)
                figures["tracking"] = {
                    "rms_error_mm": result.rms_error_m * 1e3,
                    "max_error_mm": result.max_error_m * 1e3,
                    "final_error_mm": result.final_error_m * 1e3,
                    "clock_ratio": arm.last_clock_ratio,
                }
        finally:
            arm.close()
        figures["load_average"] = os.getloadavg()[0]
        return figures
    finally:
        server.terminate()
        server.wait(10)
