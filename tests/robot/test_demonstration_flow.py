"""A demonstration dragged on the simulator is one the planner learns from (browser → robot → planner)."""

from __future__ import annotations

import numpy as np
import pytest

from planner import Weights, learn, validate_demonstration
from robot import PandaSim


def _drag(sim: PandaSim, waypoints: np.ndarray, seconds: float) -> None:
    # the browser's gizmo: a new hand target every 50 ms (20 Hz), moving along the waypoints
    frames = int(seconds * 20)
    s = np.linspace(0.0, 1.0, frames)
    knots = np.linspace(0.0, 1.0, len(waypoints))
    for k in range(frames):
        target = np.array([np.interp(s[k], knots, waypoints[:, i]) for i in range(3)])
        sim.set_hand_target(target)
        sim.step(0.05)


@pytest.mark.slow  # drags a whole demonstration through the 1 kHz simulation, then learns and plans
def test_a_dragged_path_demonstration_teaches_the_planner(scenario1):
    sim = PandaSim(scenario1)
    sim.set_mode("kinesthetic")
    sim.start_recording()
    c = scenario1.obstacle_center
    over = np.array([c[0], c[1], c[2] + scenario1.obstacle_radius + 0.12])  # high over the obstacle
    _drag(sim, np.stack([scenario1.start, over, scenario1.goal]), seconds=5.0)
    sim.step(1.0)  # the hand lets the arm settle at the goal
    demo = sim.stop_recording()
    clean = validate_demonstration(scenario1, demo)
    assert clean.x.shape == (80, 3) and np.max(clean.x[:, 2]) > 0.3
    before = Weights()
    after = learn(scenario1, demo.to_dict(), before, part="path")
    assert after.to_dict()["path"] != before.to_dict()["path"]
    assert after.to_dict()["velocity"] == before.to_dict()["velocity"]


def test_a_velocity_demonstration_stays_on_the_line_and_teaches_speed(scenario1):
    sim = PandaSim(scenario1)
    sim.set_mode("velocity")
    sim.start_recording()
    line = np.stack([scenario1.start, scenario1.goal])
    _drag(sim, line, seconds=3.0)
    sim.step(1.0)
    demo = sim.stop_recording()
    u = (scenario1.goal - scenario1.start) / np.linalg.norm(scenario1.goal - scenario1.start)
    rel = demo.x - scenario1.start
    off_line = np.linalg.norm(rel - np.outer(rel @ u, u), axis=1)
    assert off_line.max() < 3e-3
    after = learn(scenario1, demo, Weights(), part="velocity")
    assert after.to_dict()["velocity"] != Weights().to_dict()["velocity"]


def test_the_obstacle_is_solid_again_after_a_velocity_demonstration(scenario1):
    sim = PandaSim(scenario1)
    inside = scenario1.start + [0.0, 0.0, 0.16]
    sim.set_mode("velocity")
    sim.set_context(scenario1.replace(obstacle_center=inside))
    assert sim.contacts() == []  # the line's arm passes through the obstacle
    sim.set_mode("kinesthetic")
    assert {c["with"] for c in sim.contacts()} == {"obstacle"}
