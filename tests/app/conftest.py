"""Shared fixtures of the app tests."""

from __future__ import annotations

import pytest

from app.web.server import TeachingServer


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """The teaching app on a free port with its own study database, one per test module."""
    srv = TeachingServer(tmp_path_factory.mktemp("serve") / "study.sqlite", port=0)
    yield srv
    srv.stop()
