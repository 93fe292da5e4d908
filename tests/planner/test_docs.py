"""The usage examples in the planner's docstrings run and say what they show.

Every module of the package is searched, so an example added anywhere is run here; none may be
skipped (a skipped example is one nobody checks).
"""

import doctest
import importlib
import pathlib
import pkgutil

import pytest

import planner

MODULES = ["planner", *sorted(m.name for m in pkgutil.walk_packages(planner.__path__, "planner."))]
WITH_EXAMPLES = [
    name for name in MODULES if any(t.examples for t in doctest.DocTestFinder().find(importlib.import_module(name)))
]


@pytest.mark.parametrize("name", WITH_EXAMPLES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name))
    assert result.attempted > 0 and result.failed == 0


@pytest.mark.parametrize("name", MODULES)
def test_no_example_is_skipped(name):
    source = pathlib.Path(importlib.import_module(name).__file__).read_text()
    assert "doctest: +SKIP" not in source
