"""Every usage example in app/'s docstrings runs, against real servers where it needs one.

Examples that need a browser-side peer use the names this module provides, as a reader would
have them at hand: ``viser_server`` (a plain viser server), ``client`` (a connected tab on it,
a ``viser.ClientHandle``), ``server_url`` (a running teaching app with its own study database)
and ``db_path`` (an empty study database file of its own).
"""

from __future__ import annotations

import pytest
import viser

import app
from app.client.connection import ViserConnection
from app.domain.store import Store
from app.web.server import TeachingServer
from tests.doctests import has_examples, modules_of, run_examples, skips_an_example

MODULES = modules_of(app)


@pytest.fixture(scope="module")
def example_globals(tmp_path_factory):
    viser_server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    conn = ViserConnection(f"http://127.0.0.1:{viser_server.get_port()}").open()
    teaching = TeachingServer(tmp_path_factory.mktemp("examples") / "study.sqlite", port=0)
    db_path = str(tmp_path_factory.mktemp("examples-db") / "study.sqlite")
    Store.open(db_path).close()  # made, as the server makes its file at start: a sign-in creates none
    try:
        (client,) = viser_server.get_clients().values()
        yield {
            "viser_server": viser_server,
            "client": client,
            "server_url": teaching.url,
            "db_path": db_path,
        }
    finally:
        conn.close()
        teaching.stop()
        viser_server.stop()


@pytest.mark.slow  # the fixture starts a viser server and a teaching app
@pytest.mark.parametrize("name", [name for name in MODULES if has_examples(name)])
def test_docstring_examples_run(name, example_globals):
    result = run_examples(name, example_globals)
    assert result.failed == 0, f"{result.failed} example(s) failed in {name}"
    assert result.attempted > 0, f"{name} has examples that were not run"


def test_no_example_is_skipped():
    skipping = [name for name in MODULES if skips_an_example(name)]
    assert not skipping, f"these modules mark an example to be skipped (run it, or drop it): {skipping}"
