"""execute_plan(): run a timed plan on a fresh simulated Panda, headless or paced for a viewer.

As fast as possible by default (the CLI, the study pipeline); with ``pace`` = 1.0 the loop sleeps
to keep simulated time in step with the wall clock (2.0 = twice as fast), calling ``on_frame`` at
``frame_hz`` of simulated time so an app can push joint angles to the browser.

Example (a 1 s, 20 cm move beside the obstacle; ``robot``'s package example runs a full plan):
    >>> from planner import load_scenario
    >>> move = Trajectory(t=[0, 1], x=[[0.45, 0.5, 0.1], [0.45, 0.3, 0.1]])
    >>> result = execute_plan(load_scenario("scenario-1"), move)
    >>> result.rms_error_m < 0.005, result.contacts, round(result.duration_s, 3)   # plan + 0.5 s settle
    (True, [], 1.5)
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from planner import Context, Trajectory
from robot._validate import as_number
from robot.controller import ImpedanceGains
from robot.sim import SETTLE_S, PandaSim
from robot.tracking import ExecutionResult


def trajectory_from_plan_document(doc: Any) -> Trajectory:
    """A plan JSON: either ``Plan.to_dict()`` (with a ``"trajectory"`` key) or a bare ``{"t", "x", "v"?}``."""
    if isinstance(doc, dict) and "trajectory" in doc:
        return Trajectory.from_dict(doc["trajectory"])
    return Trajectory.from_dict(doc)


def execute_plan(
    context: Context,
    trajectory: Trajectory,
    *,
    gains: ImpedanceGains | None = None,
    settle_s: float = SETTLE_S,
    pace: float | None = None,
    on_frame: Callable[[PandaSim], None] | None = None,
    frame_hz: float = 30.0,
    sim: PandaSim | None = None,
) -> ExecutionResult:
    """Track ``trajectory`` from its first point with the impedance controller and measure it.

    ``sim``: reuse a simulator (its context is set to ``context``); by default a new one is built.
    Raises :class:`WorkspaceError` / :class:`UnreachableTargetError` before moving if the plan
    cannot be executed; ``realtime_factor`` is simulated seconds per wall second of stepping.
    """
    if pace is not None:
        as_number(pace, "pace", 0.05, 100.0)  # a speed-up: 1 = real time
    as_number(frame_hz, "frame_hz", 1.0, 1000.0)  # frames per simulated second
    if sim is None:
        sim = PandaSim(context, gains)
    else:
        if sim.mode == "execute":
            sim.set_mode("hold")
        sim.set_context(context)
        if gains is not None:
            sim.set_gains(gains)
    sim.start_execution(trajectory, settle_s=settle_s)
    # step in whole frames: one Python call per frame keeps the per-tick overhead off the loop
    frame_s = 1.0 / frame_hz if (on_frame is not None or pace is not None) else 0.5
    wall0 = time.perf_counter()
    sim_t0 = sim.time
    while not sim.execution_finished:
        sim.step(min(frame_s, sim.execution_remaining_s))
        if on_frame is not None:
            on_frame(sim)
        if pace is not None:
            ahead = (sim.time - sim_t0) / pace - (time.perf_counter() - wall0)
            if ahead > 0:
                time.sleep(ahead)
    return sim.execution_result()
