"""A tab is cheap until it signs in: tabs at the sign-in page and a burst of reconnects start no arm
process and get no scene, a signed-in participant goes on working beside them, the seats bound the
arms, and a tab closed while its arm starts has that arm closed and its seat freed."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest
import viser

from app import ui_labels
from app.bench.cpu import process_tree_cpu
from app.bench.load_participant import demonstration_path
from app.client.connection import ViserConnection
from app.client.exceptions import ServerFullError
from app.client.headless import HeadlessClient
from app.client.lookups import first_shown
from app.client.server_process import ServerProcess
from app.domain.store import Store
from app.web.arms import TabSimArm
from app.web.arms.factory import ArmFactory, ArmSlots
from app.web.claims import OpenSessions
from app.web.exceptions import ArmsBusyError
from app.web.tab import ParticipantTab

SEATS = 2


def _below(pid: int) -> set[int]:
    """The processes under the server process (fork server, resource tracker, one per arm)."""
    return set(process_tree_cpu(pid)) - {pid}


def _sign_in_page(url: str) -> ViserConnection:
    """A tab left at the sign-in page."""
    conn = ViserConnection(url, timeout=60).open()
    conn.wait_for(lambda m: first_shown(m, ui_labels.PARTICIPANT_ID), "the sign-in page")
    return conn


def _scene_nodes(conn: ViserConnection) -> list[str]:
    return conn.read(lambda m: [name for name, _owner in m.nodes if name.startswith(("/panda", "/task"))])


@pytest.mark.e2e
def test_unsigned_tabs_and_a_burst_of_reconnects_start_no_arm_and_the_seats_bound_the_arms(tmp_path):
    with ServerProcess(str(tmp_path / "study.sqlite"), extra=("--max-participants", str(SEATS))) as server:
        assert server.proc is not None
        pid = server.proc.pid
        with HeadlessClient(server.url, "C-in", timeout=60) as inside:  # the fork server is up, one arm runs
            with_one_arm = _below(pid)
            tabs = [_sign_in_page(server.url) for _ in range(4)]
            assert all(_scene_nodes(tab) == [] for tab in tabs)  # the sign-in page sends no meshes, no task
            counts: list[int] = []
            done = threading.Event()

            def sample() -> None:
                while not done.is_set():
                    counts.append(len(_below(pid)))
                    time.sleep(0.02)

            sampler = threading.Thread(target=sample, daemon=True)
            sampler.start()
            for _ in range(20):  # a burst of reloads that never sign in
                _sign_in_page(server.url).close()
            assert _below(pid) == with_one_arm, "a tab that did not sign in started a process"
            context = inside.state()["context"]
            path = demonstration_path(np.array(context["start"]), np.array(context["goal"]), 1.0)
            assert inside.demonstrate(path)["status"].startswith("Demonstration recorded")  # still works
            done.set()
            sampler.join()
            assert counts and max(counts) <= len(with_one_arm), counts
            with HeadlessClient(server.url, "C-two", timeout=60):  # a sign-in starts exactly one arm
                assert len(_below(pid)) == len(with_one_arm) + 1
                late = HeadlessClient(server.url, "C-late", timeout=60)
                with pytest.raises(ServerFullError):
                    late.connect()
                late.close()
                assert len(_below(pid)) == len(with_one_arm) + 1  # beyond the seats: no arm
            for tab in tabs:
                tab.close()


@pytest.fixture
def client():
    """One tab (its ``viser.ClientHandle``) on a plain viser server."""
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    conn = ViserConnection(f"http://127.0.0.1:{server.get_port()}").open()
    try:
        deadline = time.monotonic() + 30.0  # viser counts the tab once its first camera message is in
        while not server.get_clients() and time.monotonic() < deadline:
            time.sleep(0.02)
        (handle,) = server.get_clients().values()
        yield handle
    finally:
        conn.close()
        server.stop()


def test_a_tab_closed_while_its_arm_starts_has_the_arm_closed_and_its_seat_freed(client, tmp_path):
    entered, go, arm_closed = threading.Event(), threading.Event(), threading.Event()

    def slow_arm(context, _client):  # an arm process that takes its time to start
        entered.set()
        go.wait(10)
        return TabSimArm(context, in_process=True, on_close=arm_closed.set)

    sessions = OpenSessions(alive=lambda _client_id: True, capacity=1)
    db = str(tmp_path / "study.sqlite")
    Store.open(db).close()  # the server makes the study file at its start
    tab = ParticipantTab(client, db_path=db, scenario="scenario-1", sessions=sessions, arms=ArmFactory(make=slow_arm))
    answers: list[str] = []
    signing_in = threading.Thread(target=lambda: answers.append(tab.sign_in("G-1")))
    signing_in.start()
    assert entered.wait(10)
    tab.close()  # the tab is gone before its arm is up
    go.set()
    signing_in.join(10)
    assert answers == [""] and arm_closed.is_set() and tab.session is None and not hasattr(tab, "live")
    assert sessions.online() == []  # the seat and the ID are free again
    again = ParticipantTab(client, db_path=db, scenario="scenario-1", sessions=sessions)
    try:
        assert again.sign_in("G-1").startswith(ui_labels.signed_in("G-1"))
    finally:
        again.close()


def test_arm_slots_make_a_sign_in_wait_for_a_closing_tab_s_arm_and_refuse_when_none_is_freed():
    slots = ArmSlots(1, wait_s=5.0)
    slots.take()
    threading.Timer(0.2, slots.give_back).start()  # a closing tab's arm is reaped
    started = time.monotonic()
    slots.take()  # waits for it, then gets the slot
    assert 0.1 <= time.monotonic() - started < 5.0 and slots.in_use == 1
    slots.wait_s = 0.05
    with pytest.raises(ArmsBusyError, match="press Sign in again"):
        slots.take()
    assert slots.in_use == 1
