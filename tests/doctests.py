"""Running a package's docstring examples: every module is searched, none may be skipped.

Used by tests/test_docs.py (planner, robot) and tests/app/test_examples.py (app), so an example
added anywhere is run, and an example marked to be skipped (one nobody checks) fails.
"""

from __future__ import annotations

import doctest
import importlib
import pkgutil
from pathlib import Path
from types import ModuleType
from typing import Any

FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
SKIP_MARKER = "doctest: +" + "SKIP"  # split so this file does not mark itself


def modules_of(package: ModuleType) -> list[str]:
    """The package and every module below it, by dotted name."""
    return [package.__name__, *sorted(m.name for m in pkgutil.walk_packages(package.__path__, package.__name__ + "."))]


def run_examples(name: str, extra_globals: dict[str, Any] | None = None) -> doctest.TestResults:
    """Run module ``name``'s examples (with ``extra_globals`` beside the module's own names)."""
    module = importlib.import_module(name)
    globs = {**vars(module), **(extra_globals or {})}
    finder, runner = doctest.DocTestFinder(), doctest.DocTestRunner(optionflags=FLAGS)
    for test in finder.find(module, name, globs=globs):
        test.globs = dict(globs)
        runner.run(test)
    return runner.summarize(verbose=False)


def has_examples(name: str) -> bool:
    """Whether module ``name``'s source holds a docstring example at all."""
    return ">>>" in Path(importlib.import_module(name).__file__ or "").read_text(encoding="utf-8")


def skips_an_example(name: str) -> bool:
    """Whether module ``name`` marks an example to be skipped."""
    return SKIP_MARKER in Path(importlib.import_module(name).__file__ or "").read_text(encoding="utf-8")
