"""The usage examples in planner's and robot's docstrings run and say what they show; none is skipped.

(app's examples need running servers: tests/app/test_examples.py runs them.)
"""

import pytest

import planner
import robot
from tests.doctests import has_examples, modules_of, run_examples, skips_an_example

MODULES = modules_of(planner) + modules_of(robot)
SLOW_EXAMPLES = {"robot.bench"}  # its example runs the robot's quick benchmark


@pytest.mark.parametrize(
    "name",
    [pytest.param(name, marks=[pytest.mark.slow] * (name in SLOW_EXAMPLES)) for name in MODULES if has_examples(name)],
)
def test_docstring_examples(name):
    result = run_examples(name)
    assert result.attempted > 0 and result.failed == 0, f"{result.failed} example(s) failed in {name}"


@pytest.mark.parametrize("package", [planner, robot], ids=lambda package: package.__name__)
def test_no_example_is_skipped(package):
    skipping = [name for name in modules_of(package) if skips_an_example(name)]
    assert not skipping, f"these modules mark an example to be skipped (run it, or drop it): {skipping}"
