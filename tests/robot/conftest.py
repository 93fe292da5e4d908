"""Shared fixtures for the simulated-Panda tests."""

from __future__ import annotations

import numpy as np
import pytest

from planner import Trajectory, load_scenario


@pytest.fixture
def scenario1():
    return load_scenario("scenario-1")


def min_jerk(start, goal, duration: float, lift: float = 0.0, samples: int = 60) -> Trajectory:
    """A minimum-jerk straight move, optionally lifted by ``lift`` m mid-way (sin² bump: at rest at both ends)."""
    t = np.linspace(0.0, duration, samples)
    s = t / duration
    blend = 10 * s**3 - 15 * s**4 + 6 * s**5
    x = np.asarray(start) + np.outer(blend, np.asarray(goal) - np.asarray(start))
    x[:, 2] += lift * np.sin(np.pi * blend) ** 2
    return Trajectory(t=t, x=x)
