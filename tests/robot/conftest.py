"""Shared fixtures for the simulated-Panda tests."""

from __future__ import annotations

import pytest

from planner import load_scenario


@pytest.fixture
def scenario1():
    return load_scenario("scenario-1")
