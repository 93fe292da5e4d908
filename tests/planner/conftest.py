"""Shared, expensive results of the planner tests: computed once per session."""

import pytest

from planner.corrections import run_corrections


@pytest.fixture(scope="session")
def projected_corrections():
    """planner.corrections for every synthetic person with the default (projected) learner."""
    return run_corrections(quick=False, learners=("projected",))["runs"]["projected"]
