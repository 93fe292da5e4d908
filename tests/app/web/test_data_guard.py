"""Findings 5-10 of the lab-network probe, repeated over viser's protocol (scaled down): a lost
database file, unbounded recordings, forged speeds and ratings, far scene edits, world-readable files.
Each attack now changes nothing or is refused in one plain line, with no traceback in the log."""

from __future__ import annotations

import logging
import os
import stat

import numpy as np
import pytest

from app import ui_labels
from app.client.exceptions import ActionRefusedError
from app.client.headless import HeadlessClient
from app.client.lookups import prefix_matcher
from app.domain.exceptions import DemonstrationRejectedError, InvalidSessionInputError, StoreFileLostError
from app.domain.session import TeachingSession
from app.domain.store import MIGRATIONS, Store
from app.web.scene import TraceView
from app.web.server import TeachingServer
from planner import load_scenario

DEADLINE_S = 60.0  # generous: the page must say so, whenever the loaded machine gets to it


@pytest.fixture
def own_server(tmp_path):
    srv = TeachingServer(tmp_path / "fresh" / "study.sqlite", port=0, max_recording_s=1.5)
    yield srv
    srv.stop()


def test_a_deleted_database_is_told_on_every_page_and_nothing_later_is_confirmed(own_server, caplog, capfd):
    db = own_server.db_path
    caplog.set_level(logging.ERROR, logger="prefteach.store")
    with (
        HeadlessClient(own_server.url, "D-one", timeout=60) as a,
        HeadlessClient(own_server.url, "D-two", timeout=60) as b,
    ):
        for suffix in ("", "-wal", "-shm"):
            if os.path.exists(db + suffix):
                os.remove(db + suffix)
        for client in (a, b):
            client.conn.wait_for(
                lambda m: ui_labels.DATA_NOT_SAVED in m.modals.values(), "the lost-data page", DEADLINE_S
            )
        with pytest.raises(ActionRefusedError, match="data can no longer be saved"):
            a.continue_()  # familiarisation's Continue would commit a step: refused, not confirmed
        assert b.state()["step"] == "familiarisation"
    assert not os.path.exists(db)  # no sign-in or action made a fresh file in its place
    with pytest.raises(StoreFileLostError):
        TeachingSession.open(db, "D-three", create=False)
    assert any(db in r.getMessage() for r in caplog.records)  # the log names the file
    assert "Traceback" not in capfd.readouterr().err


def test_a_forgotten_recording_stops_by_itself_and_says_so(own_server):
    with HeadlessClient(own_server.url, "R-cap", timeout=60) as client:
        client.continue_()
        conn = client.conn
        conn.set_value(conn.read(lambda m: m.find(ui_labels.START_DEMO, "Button")), True)
        conn.wait_for(lambda m: "stopped by itself" in (m.status.latest or ""), "the cap's stop", DEADLINE_S)
        assert conn.read(lambda m: m.find(ui_labels.STOP_DEMO, "Button").disabled)
        assert not next(iter(own_server.participants.values())).arm.recording


def test_a_forged_execution_speed_is_refused_and_the_arm_keeps_its_speed(own_server, capfd):
    with HeadlessClient(own_server.url, "S-forged", timeout=60) as client:
        conn = client.conn
        group = conn.read(lambda m: m.find(prefix_matcher(ui_labels.EXECUTION_SPEED), "ButtonGroup"))
        for forged in ("0", "-5", "1e9", "nan", "500"):
            conn.set_value(group, forged)
            conn.wait_for(lambda m, f=forged: repr(f) in (m.status.latest or ""), f"the refusal of {forged}", 30)
            assert "must be one of 1×, 2×, 4×" in client.status()
        tab = next(iter(own_server.participants.values()))
        assert tab.panel.speed_factor == 1.0 and not client.arm_stopped()
    assert "Traceback" not in capfd.readouterr().err


def test_oversized_demonstrations_are_refused_before_the_session_lock(tmp_path):
    s = TeachingSession.open(str(tmp_path / "s.sqlite"), "P01", mode="free")
    ctx = load_scenario("scenario-1")
    huge = {"t": np.linspace(0.0, 10.0, 10**5).tolist(), "x": np.tile(ctx.start, (10**5, 1)).tolist()}
    with s._lock:  # held by another thread's action: the refusal must not wait for it
        with pytest.raises(DemonstrationRejectedError, match="samples; a recording makes at most"):
            s.add_demonstration(huge, "path")
        with pytest.raises(DemonstrationRejectedError, match="a recording stops by itself at 120 s"):
            s.add_demonstration({"t": [0.0, 3600.0], "x": [ctx.start.tolist(), ctx.goal.tolist()]}, "path")
    assert s.state()["demonstrations"] == []


@pytest.mark.parametrize(
    "obstacle, field", [([1e6, 0.0, 0.1], "obstacle"), ([0.5, 0.2, -10.0], "obstacle")], ids=["far", "buried"]
)
def test_a_far_or_buried_scene_edit_is_not_stored(tmp_path, obstacle, field):
    s = TeachingSession.open(str(tmp_path / "s.sqlite"), "P01", mode="free")
    far = load_scenario("scenario-1").replace(obstacle_center=np.array(obstacle), name="scenario-1-edited")
    with pytest.raises(InvalidSessionInputError, match=f"^{field}: must"):
        s.set_scenario(far)
    assert s.state()["scenario"] == "scenario-1"


def test_a_page_of_ratings_is_stored_whole_or_not_at_all(tmp_path):
    s = TeachingSession.open(str(tmp_path / "s.sqlite"), "P01", mode="free")
    s.plan()
    plan_id = s.execute()["plan_id"]
    statements = s.state()["statements"]
    bad = {statements[0]: 5, statements[1]: "abc"}
    with pytest.raises(InvalidSessionInputError, match="from 1 to 7, got 'abc'"):
        s.rate_all(plan_id, bad)
    with pytest.raises(InvalidSessionInputError, match="got '3.5'"):
        s.rate_all(plan_id, {statements[0]: "3.5"})
    assert s.state()["rated"] == []  # the good answer was not stored either: the page can be sent again
    s.rate_all(plan_id, {st: 5 for st in statements})
    assert sorted(s.state()["rated"]) == sorted(statements)


def test_the_live_trace_sends_only_new_segments():
    sent: list[int] = []

    class _Scene:
        def add_line_segments(self, name, segments, color, thickness):
            sent.append(len(segments))
            return type("Handle", (), {"remove": lambda self: None})()

        def add_frame(self, name, show_axes):
            pass

    view = TraceView(_Scene())  # type: ignore[arg-type]
    trace = np.cumsum(np.full((100, 3), 0.001), axis=0)
    for n in (10, 40, 41, 100):
        view.extend_trace("demo", trace[:n])
    assert sent == [9, 30, 1, 59]  # each point once: 99 segments in all, never the whole line again


def test_the_database_its_wal_shm_and_backups_are_private(tmp_path):
    old = tmp_path / "old.sqlite"
    Store.open(str(old), migrations=MIGRATIONS[:1]).close()
    store = Store.open(str(old))  # migrates, keeping old.sqlite.v1.bak
    with store.transaction() as conn:
        conn.execute("INSERT INTO roster (participant, created_at) VALUES ('P01', 0)")
    for name in ("old.sqlite", "old.sqlite-wal", "old.sqlite-shm", "old.sqlite.v1.bak"):
        assert stat.S_IMODE(os.stat(tmp_path / name).st_mode) == 0o600, name
    store.close()


def test_a_folder_prefteach_makes_is_private_and_a_chosen_one_is_left(tmp_path, own_server):
    assert stat.S_IMODE(os.stat(tmp_path / "fresh").st_mode) == 0o700
    chosen = tmp_path / "chosen"
    chosen.mkdir(mode=0o755)
    os.chmod(chosen, 0o755)
    server = TeachingServer(chosen / "study.sqlite", port=0)
    server.stop()
    assert stat.S_IMODE(os.stat(chosen).st_mode) == 0o755
