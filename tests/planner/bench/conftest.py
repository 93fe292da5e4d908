"""Shared, expensive results of the planner tests: computed once per session."""

import pytest

from planner.bench.corrections import run_corrections


@pytest.fixture(scope="session")
def projected_corrections():
    """planner.bench.corrections for every synthetic person with the default (projected) learner."""
    return run_corrections(quick=False, learners=("projected",))["runs"]["projected"]
