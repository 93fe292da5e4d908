"""The server's log: time, participant and step in each record, no experimenter secret, a 0600 file.

A fault in one participant's action is logged once with its traceback, and the participant's page
says what it said before the log existed (``ui_labels.failed_unexpectedly``).
"""

from __future__ import annotations

import logging
import os
import re
import stat
import subprocess
import sys

import pytest

from app import ui_labels
from app.client.exceptions import ActionRefusedError
from app.client.headless import HeadlessClient
from app.domain.session import TeachingSession
from app.web.logs import LOGGERS, ScrubbingFormatter, configure_logging, participant_context

TOKEN = "s3cret-token-abcdefghij"


@pytest.fixture()
def log_file(tmp_path):
    """The server's log configured as ``prefteach serve --log-file`` does, removed afterwards."""
    path = tmp_path / "server.log"
    handler = configure_logging(level="info", log_file=str(path), secrets=(TOKEN,))
    yield path
    for name in LOGGERS:
        logging.getLogger(name).removeHandler(handler)
    handler.close()


def test_the_log_file_is_owner_only_and_records_time_participant_and_step(log_file):
    assert stat.S_IMODE(os.stat(log_file).st_mode) == 0o600
    with participant_context("P07", "e1-scenario-2-review"):
        logging.getLogger("app.web.tab").warning("something worth knowing")
    logging.getLogger("app.web.server").info("nobody's")
    first, second = log_file.read_text().splitlines()
    assert re.match(r"\d{4}-\d\d-\d\d \d\d:\d\d:\d\d,\d{3} WARNING app.web.tab ", first)
    assert first.endswith("[participant=P07 step=e1-scenario-2-review] something worth knowing")
    assert second.endswith("[participant=- step=-] nobody's")


def test_an_existing_log_file_is_narrowed_to_0600(tmp_path):
    path = tmp_path / "old.log"
    path.write_text("earlier\n")
    os.chmod(path, 0o644)
    handler = configure_logging(log_file=str(path))
    try:
        assert stat.S_IMODE(os.stat(path).st_mode) == 0o600 and path.read_text() == "earlier\n"
    finally:
        for name in LOGGERS:
            logging.getLogger(name).removeHandler(handler)
        handler.close()


def test_the_secret_and_any_experimenter_path_are_scrubbed_tracebacks_included(log_file):
    log = logging.getLogger("websockets.server")
    log.info("GET /experimenter/%s HTTP/1.1", TOKEN)
    log.info("GET /experimenter/a-wrong-guess-123?x=1 HTTP/1.1")
    try:
        raise ValueError(f"token {TOKEN} in a message")
    except ValueError:
        logging.getLogger("app.web.server").exception("failed")
    text = log_file.read_text()
    assert TOKEN not in text and "a-wrong-guess-123" not in text
    assert "GET /experimenter/*** HTTP/1.1" in text and "/experimenter/***?x=1" in text
    assert "ValueError: token *** in a message" in text
    assert ScrubbingFormatter("%(message)s", secrets=("",)).format(logging.makeLogRecord({"msg": "kept"})) == "kept"


def test_a_fault_in_one_participant_s_action_is_logged_once_and_the_page_says_what_it_said(
    server, log_file, monkeypatch
):
    def broken(self):
        raise RuntimeError("a bug in advance")

    with HeadlessClient(server.url, "T-log", timeout=60) as client:
        monkeypatch.setattr(TeachingSession, "advance", broken)
        with pytest.raises(ActionRefusedError):
            client.continue_()
        assert ui_labels.failed_unexpectedly("Advance", RuntimeError("a bug in advance")) in client.status()
    text = log_file.read_text()
    assert text.count("Traceback (most recent call last)") == 1
    assert text.count("RuntimeError: a bug in advance") == 1
    failure = next(line for line in text.splitlines() if " ERROR " in line)
    assert failure.endswith("[participant=T-log step=familiarisation] Advance failed")
    assert "[participant=T-log step=familiarisation] signed in (study)" in text


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--log-level", "loud"], "argument --log-level: invalid choice: 'LOUD'"),
        (["--log-file", "/nonexistent-folder/server.log"], "--log-file: cannot open '/nonexistent-folder/server.log'"),
    ],
)
def test_serve_refuses_a_bad_log_option_with_one_clear_line(tmp_path, argv, message):
    db = tmp_path / "s.sqlite"
    proc = subprocess.run(
        [sys.executable, "-m", "app.cli.main", "serve", "--port", "0", "--db", str(db), *argv],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2 and message in proc.stderr.splitlines()[-1]
    assert "Traceback" not in proc.stderr and not db.exists()


def test_a_stderr_replaced_after_configuration_gets_the_records_and_no_logging_error(capsys):
    """The server's stderr handler writes to sys.stderr as it is at each record (a test's capture, a
    console closed and reopened), and a second configuration replaces the first handler."""
    import io
    import logging
    import sys

    from app.web.logs import LOGGERS, configure_logging

    first = configure_logging(level="INFO")
    handler = configure_logging(level="INFO")
    log = logging.getLogger("app.web.tab")
    try:
        handlers = logging.getLogger("app").handlers  # the tab's records reach it through "app"
        assert first not in handlers and handlers.count(handler) == 1
        saved, sys.stderr = sys.stderr, io.StringIO()  # the stream the handler was made with is no longer it
        replacement = sys.stderr
        log.info("after the redirect")
        sys.stderr = saved
        assert "after the redirect" in replacement.getvalue() and "Logging error" not in replacement.getvalue()
    finally:
        for name in LOGGERS:
            logging.getLogger(name).removeHandler(handler)
