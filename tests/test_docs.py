"""The usage examples in planner's and robot's docstrings run and say what they show; none is skipped.

(app's examples need running servers: tests/app/test_examples.py runs them.)
"""

import pytest

import planner
import robot
from tests.doctests import has_examples, modules_of, run_examples, skips_an_example

MODULES = modules_of(planner) + modules_of(robot)


@pytest.mark.parametrize("name", [name for name in MODULES if has_examples(name)])
def test_docstring_examples(name):
    result = run_examples(name)
    assert result.attempted > 0 and result.failed == 0, f"{result.failed} example(s) failed in {name}"


@pytest.mark.parametrize("name", MODULES)
def test_no_example_is_skipped(name):
    assert not skips_an_example(name)
