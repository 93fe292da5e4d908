"""The usage examples in the planner's docstrings run and say what they show."""

import doctest
import importlib

import pytest

MODULES = [
    "planner.weights",
    "planner.features",
    "planner.path_model",
    "planner.objective",
    "planner.path_optimizer",
    "planner.velocity_optimizer",
    "planner.planning",
    "planner.preprocess",
    "planner.learning",
    "planner.demonstrators",
    "planner.multi_waypoint",
    "planner.tool",
    "planner.reach",
    "planner.arm",
    "planner.dummies",
]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name))
    assert result.attempted > 0 and result.failed == 0
