"""Many participants at once: each keeps their arm's clock, a dead arm process takes only its
participant down (who resumes by signing in again), and a sign-in beyond capacity gets the "full" page."""

from __future__ import annotations

import os
import signal

import numpy as np
import pytest

from app import ui_labels
from app.bench.load import run_load
from app.bench.load_participant import demonstration_path
from app.client.exceptions import ServerFullError
from app.client.headless import HeadlessClient
from app.client.server_process import ServerProcess
from app.web.server import TeachingServer


def _demonstrate(client: HeadlessClient, drag_s: float) -> tuple[float, float]:
    """One path demonstration learned from; (wall seconds held, seconds the server recorded)."""
    context = client.state()["context"]
    shown = client.demonstrate(demonstration_path(np.array(context["start"]), np.array(context["goal"]), drag_s))
    return shown["held_s"], client.learn("path")["demonstrations"][-1]["duration_s"]


@pytest.mark.e2e
def test_four_participants_at_once_each_record_as_long_as_they_demonstrated(tmp_path):
    with ServerProcess(str(tmp_path / "study.sqlite")) as server:  # each client in its own process, as a browser
        figures = run_load(server.url, 4, demos=1, drag_s=3.0, prefix="M")
    assert figures["participants"] == 4 and not figures["errors"]
    assert figures["recorded"] == 4, figures  # none rejected: every arm kept up with its hand
    assert figures["distorted"] == 0, figures["duration_error"]  # each within 10 % of the time it was held


@pytest.mark.slow  # kills an arm process and waits for the resumed sign-in
def test_a_killed_arm_process_stops_only_its_participant_who_resumes_by_signing_in_again(server):
    with HeadlessClient(server.url, "K-lost", timeout=60) as lost, HeadlessClient(server.url, "K-other") as other:
        _demonstrate(lost, 1.0)  # confirmed: stored before the page said so
        tab = server.participants[server.sessions.holder("K-lost")]
        os.kill(tab.arm.pid, signal.SIGKILL)
        lost.connection.wait_for(lambda m: ui_labels.ARM_STOPPED in m.modals.values(), "the arm-stopped page", 20)
        assert lost.arm_stopped() and not other.arm_stopped()
        held, recorded = _demonstrate(other, 1.0)  # the other participant's arm goes on as before
        assert abs(recorded / held - 1.0) <= 0.25
        assert server.sessions.holder("K-lost") is None  # the ID is free to sign in again
        state = lost.reconnect()
        assert len(state["demonstrations"]) == 1 and state["step"] == "familiarisation"
        _demonstrate(lost, 1.0)  # with a new arm process
        assert len(lost.state()["demonstrations"]) == 2


def test_a_sign_in_beyond_capacity_gets_the_full_page_and_the_one_signed_in_goes_on(tmp_path):
    server = TeachingServer(tmp_path / "study.sqlite", port=0, max_participants=1)
    try:
        with HeadlessClient(server.url, "F-in", timeout=60) as inside:
            late = HeadlessClient(server.url, "F-late", timeout=60)
            with pytest.raises(ServerFullError, match=ui_labels.SERVER_FULL):
                late.connect()
            late.connection.wait_for(lambda m: ui_labels.SERVER_FULL in m.modals.values(), "the 'full' page", 20)
            late.close()
            _demonstrate(inside, 1.0)
        with HeadlessClient(server.url, "F-late", timeout=60) as later:  # room again once the first left
            assert later.state()["participant"] == "F-late"
    finally:
        server.stop()
