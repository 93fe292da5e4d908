"""Experiment 2 never gets stuck: the arm accepts every dummy the session may show."""

from __future__ import annotations

import numpy as np
import pytest

from app.domain.protocol import DUMMY_SOURCES
from planner import load_scenario, scenario_names
from planner.reward.dummies import dummy_trajectory
from planner.synthetic.demonstrators import Demonstrator, mean_demonstration
from robot import PandaSim


@pytest.mark.parametrize("height, clearance", [(0.26, 0.08), (0.40, 0.15), (0.55, 0.25)])
def test_the_arm_accepts_every_dummy_for_low_to_very_high_interpretations(height, clearance):
    person = Demonstrator(side="close", height_m=height, clearance_m=clearance)
    sim = PandaSim(load_scenario("scenario-1"))
    for name in scenario_names():
        ctx = load_scenario(name)
        truth = mean_demonstration([person.demonstrate(ctx, np.random.default_rng(i)) for i in range(4)])
        sim.set_context(ctx)
        for kind in DUMMY_SOURCES.values():
            dummy = dummy_trajectory(ctx, kind, reference=truth)
            sim.start_execution(dummy)  # checks every point first: raises if one is out of reach
            assert sim.mode == "execute", (name, kind)
            assert np.linalg.norm(sim.tcp_position - dummy.x[0]) < 0.005, (name, kind)  # placed at its start
            sim.set_mode("hold")
