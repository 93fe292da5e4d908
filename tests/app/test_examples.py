"""Every usage example in app/'s docstrings runs, against real servers where it needs one.

Examples that need a browser-side peer use the names this module provides, as a reader would
have them at hand: ``viser_server`` (a plain viser server), ``client`` (a connected tab on it,
a ``viser.ClientHandle``), ``server_url`` (a running teaching app with its own study database)
and ``db_path`` (an empty study database file of its own).
"""

from __future__ import annotations

import doctest
import importlib
import pkgutil
from pathlib import Path

import pytest
import viser

import app
from app.client.connection import ViserConnection
from app.web.server import TeachingServer

ROOT = Path(__file__).resolve().parents[2]
MODULES = sorted(m.name for m in pkgutil.walk_packages(app.__path__, "app."))
FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


@pytest.fixture(scope="module")
def example_globals(tmp_path_factory):
    viser_server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    conn = ViserConnection(f"http://127.0.0.1:{viser_server.get_port()}").open()
    teaching = TeachingServer(tmp_path_factory.mktemp("examples") / "study.sqlite", port=0)
    try:
        (client,) = viser_server.get_clients().values()
        yield {
            "viser_server": viser_server,
            "client": client,
            "server_url": teaching.url,
            "db_path": str(tmp_path_factory.mktemp("examples-db") / "study.sqlite"),
        }
    finally:
        conn.close()
        teaching.stop()
        viser_server.stop()


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_run(name, example_globals):
    module = importlib.import_module(name)
    globs = {**vars(module), **example_globals}
    finder, runner = doctest.DocTestFinder(), doctest.DocTestRunner(optionflags=FLAGS)
    for test in finder.find(module, name, globs=globs):
        test.globs = {**globs}
        runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} example(s) failed in {name}"
    has_examples = ">>>" in Path(module.__file__ or "").read_text(encoding="utf-8")
    assert result.attempted > 0 or not has_examples, f"{name} has examples that were not run"


def test_no_example_is_skipped():
    # an example marked to be skipped shows nothing: it must run, or be a test instead
    marker = "doctest: +" + "SKIP"
    skipped = [
        str(path.relative_to(ROOT))
        for package in ("app", "planner", "robot")
        for path in (ROOT / package).rglob("*.py")
        if marker in path.read_text(encoding="utf-8")
    ]
    assert skipped == []
