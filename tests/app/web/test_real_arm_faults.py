"""A tab's real arm (TabRealArm on SharedRealArm) when the arm faults, stops or is lost: one message, nothing half-kept.

The connected FrankaArm is replaced by a stand-in that fails the way franky's backend does (its
``advance`` raises the fault its control thread kept, once; a lost link raises on every call and
``alive`` turns False), so these run without franky-sim; tests/app/web/test_real_arm_server.py
drives the real backend.
"""

from __future__ import annotations

import time

import numpy as np
import pytest
import viser

from app.client.connection import ViserConnection
from app.web import wording
from app.web.arms.shared_real_arm import SharedRealArm
from app.web.arms.tab_real_arm import TabRealArm
from app.web.exceptions import ArmInUseError, ArmOfflineError
from planner import Trajectory, load_scenario
from robot.arm import ArmInfo
from robot.exceptions import ConnectionLostError, ReflexError


class StandIn:
    """Records what it is asked; ``fail`` is raised once by the next ``advance`` (``lost``: for ever)."""

    info = ArmInfo(robot="franka", model="fr3", host="127.0.0.9")

    def __init__(self) -> None:
        self.alive, self.recording, self.calls = True, False, []
        self.fail: Exception | None = None
        self.lost = False

    def pose(self):
        return np.array([0.45, 0.5, 0.1]), np.zeros(7), 2.0

    def advance(self, seconds):
        if self.fail is not None:
            fail = self.fail
            self.fail = None if not self.lost else fail
            raise fail

    def __getattr__(self, name):  # hold, stop, begin_kinesthetic, start_recording, ...
        def call(*args):
            self.calls.append(name)
            if name == "start_recording":
                self.recording = True
            if name == "stop_recording":
                self.recording = False
                return Trajectory(t=[0.0, 1.0], x=[[0.45, 0.5, 0.1], [0.45, 0.4, 0.1]])

        return call


class Notes:
    """A viser client's notifications, kept."""

    def __init__(self, client) -> None:
        self.client, self.client_id, self.gui, self.seen = client, client.client_id, client.gui, []

    def add_notification(self, title, body, **_kw):
        self.seen.append((title, body))


@pytest.fixture(scope="module")
def client():
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    conn = ViserConnection(f"http://127.0.0.1:{server.get_port()}").open()
    deadline = time.monotonic() + 30.0
    while not server.get_clients() and time.monotonic() < deadline:  # registered a moment after the handshake
        time.sleep(0.05)
    (handle,) = server.get_clients().values()
    yield handle
    conn.close()
    server.stop()


def _arm(client, tab: int = 1):
    stand_in = StandIn()
    shared = SharedRealArm(lambda: stand_in)
    tab_client = Notes(client)
    return stand_in, shared, TabRealArm(shared, tab_client, load_scenario("scenario-1"), tab=tab), tab_client


def test_a_reflex_while_recording_drops_the_recording_and_says_so_once(client):
    stand_in, shared, arm, notes = _arm(client)
    arm.begin_drag("kinesthetic")
    arm.start_recording()
    stand_in.fail = ReflexError("the arm's controller stopped the motion (cartesian_reflex)")
    for _ in range(3):
        arm.advance(1 / 30)
    assert notes.seen == [
        (
            "Robot arm stopped",
            wording.arm_fault(str(ReflexError("the arm's controller stopped the motion (cartesian_reflex)")), True),
        )
    ]
    assert not arm.recording and arm.mode == "hold" and not stand_in.recording


def test_a_lost_connection_says_offline_and_refuses_until_it_is_back(client):
    stand_in, shared, arm, notes = _arm(client)
    arm.begin_drag("kinesthetic")
    stand_in.alive, stand_in.lost = False, True
    stand_in.fail = ConnectionLostError("no state from the arm for 0.5 s")
    arm.advance(1 / 30)
    arm.advance(1 / 30)
    assert len(notes.seen) == 1 and "no state from the arm" in notes.seen[0][1]
    assert arm.panel.notice.value == wording.arm_notice("this", "no state from the arm for 0.5 s")
    with pytest.raises(ArmOfflineError, match="reconnects"):
        arm.start_recording()
    shared.close()


def test_stop_holds_drops_a_recording_and_tells_the_tab(client):
    stand_in, shared, arm, notes = _arm(client)
    arm.begin_drag("kinesthetic")
    arm.start_recording()
    arm.stop()
    assert stand_in.calls[-3:] == ["stop", "stop_recording", "hold"]
    assert notes.seen == [("Robot arm stopped", wording.arm_stopped(True))]
    assert not arm.recording and arm.mode == "hold"


def test_a_waiting_tab_neither_moves_nor_records_and_is_told_why(client):
    stand_in, shared, mine, _ = _arm(client)
    theirs = TabRealArm(shared, Notes(client), load_scenario("scenario-1"), tab=2)
    mine.begin_drag("kinesthetic")
    theirs.begin_drag("kinesthetic")  # a gizmo drag in the waiting tab does nothing
    assert theirs.mode == "hold" and stand_in.calls == ["begin_kinesthetic"]
    with pytest.raises(ArmInUseError, match="held by another tab"):
        theirs.start_recording()
    with pytest.raises(ArmInUseError):
        theirs.play(Trajectory(t=[0.0, 1.0], x=[[0.45, 0.5, 0.1], [0.45, 0.4, 0.1]]))
    theirs.advance(1 / 30)
    assert theirs.panel.notice.value == wording.arm_notice("other")
    shared.release(1)  # the holding tab closed: halted, held, free
    assert stand_in.calls[-2:] == ["stop", "hold"] and shared.holder is None
    theirs.start_recording()
    assert shared.holder == 2


def test_a_stop_from_a_waiting_tab_halts_the_arm_and_the_holding_tab_is_told(client):
    stand_in, shared, mine, notes = _arm(client)
    theirs = TabRealArm(shared, Notes(client), load_scenario("scenario-1"), tab=2)
    mine.begin_drag("kinesthetic")
    mine.start_recording()
    theirs.stop()  # a safety stop is anyone's
    assert stand_in.calls[-3:] == ["stop", "stop_recording", "hold"]
    mine.advance(1 / 30)
    assert len(notes.seen) == 1 and "pressed in another tab" in notes.seen[0][1] and "dropped" in notes.seen[0][1]
    assert not mine.recording and mine.mode == "hold"
