"""Impedance gains: validated ranges, and that the stiffness really is a stiffness."""

from __future__ import annotations

import numpy as np
import pytest

from robot import ImpedanceGains, PandaSim
from robot.exceptions import InvalidGainsError, InvalidRobotInputError


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"stiffness": float("nan")}, "gains.stiffness"),
        ({"stiffness": -5.0}, "gains.stiffness"),
        ({"stiffness": 0.0}, "gains.stiffness"),
        ({"stiffness": 1e6}, "gains.stiffness"),
        ({"rotational_stiffness": 5000.0}, "gains.rotational_stiffness"),
        ({"damping_ratio": 0.0}, "gains.damping_ratio"),
        ({"nullspace_stiffness": "10"}, "gains.nullspace_stiffness"),
        ({"stiffness": True}, "gains.stiffness"),
    ],
)
def test_absurd_gains_are_refused_naming_the_field(kwargs, field):
    with pytest.raises(InvalidGainsError, match=field):
        ImpedanceGains(**kwargs)


def test_hold_stiffness_matches_the_configured_spring(scenario1):
    # a 10 N push on a 2000 N/m spring holds the TCP 5 mm off its set point (K = F / Δx)
    sim = PandaSim(scenario1, ImpedanceGains(stiffness=2000.0))
    sim.reset([0.5, 0.0, 0.25])
    sim.apply_external_force([0.0, 10.0, 0.0])
    sim.step(1.5)
    offset = sim.tcp_position - np.array([0.5, 0.0, 0.25])
    assert offset[1] == pytest.approx(0.005, rel=0.1)
    assert abs(offset[0]) < 1e-3 and abs(offset[2]) < 1e-3
    sim.set_gains(ImpedanceGains(stiffness=1000.0))
    sim.step(1.5)
    assert sim.tcp_position[1] == pytest.approx(0.010, rel=0.1)


def test_set_gains_refuses_other_types(scenario1):
    sim = PandaSim(scenario1)
    with pytest.raises(InvalidRobotInputError, match="gains"):
        sim.set_gains({"stiffness": 100})
    sim.step(0.05)
