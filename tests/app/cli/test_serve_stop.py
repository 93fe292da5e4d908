"""A service manager's stop (SIGTERM) ends `prefteach serve` as Ctrl-C does: the database is closed cleanly."""

import os

import pytest

from app.client.headless import HeadlessClient
from app.client.server_process import ServerProcess

pytestmark = pytest.mark.e2e


def test_sigterm_closes_the_database_and_exits_cleanly(tmp_path):
    db = tmp_path / "new" / "study.sqlite"  # a folder that does not exist yet, as the default on a fresh machine
    with ServerProcess(str(db)) as server:
        with HeadlessClient(server.url, "P01") as client:
            assert client.state()["step"] == "familiarisation"
        proc = server.proc
    assert proc is not None and proc.returncode == 0
    # the WAL was checkpointed into the file by the last close: a reader (export, a copy) sees everything
    assert sorted(os.listdir(db.parent)) == ["study.sqlite"]
