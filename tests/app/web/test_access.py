"""Who gets what, over viser's own protocol: a participant's tab has no experimenter function and no
other participant's data; the experimenter link lists everyone, creates IDs, skips and exports; a
wrong secret gets nothing; one tab per participant ID."""

from __future__ import annotations

import contextlib
import csv
import io
import json
import zipfile

import pytest
from viser import _messages

from app import ui_labels
from app.client.connection import ViserConnection
from app.client.exceptions import ActionRefusedError, ScriptError
from app.client.experimenter import ExperimenterClient
from app.client.headless import HeadlessClient
from app.web.server import TeachingServer

EXPERIMENTER_LABELS = {
    ui_labels.FREE_PLAY,
    ui_labels.DASHBOARD_TAB,
    ui_labels.FREE_PLAY_TAB,
    ui_labels.DASHBOARD_STATE,
    ui_labels.DASHBOARD_STATUS,
    ui_labels.NEW_IDS_COUNT,
    ui_labels.NEW_IDS_PREFIX,
    ui_labels.NEW_IDS_TRAINING,
    ui_labels.CREATE_IDS,
    ui_labels.SKIP_WHO,
    ui_labels.SKIP_STEP,
    ui_labels.EXPORT_ALL,
    ui_labels.RUN_ANALYSIS,
}


def _everything_sent(conn: ViserConnection) -> str:
    """Every label, value, text, notification and modal title the tab holds, as one string."""
    return conn.read(
        lambda m: json.dumps(
            [[e.props, e.value] for e in m.gui.values()]
            + [list(m.modals.values()), list(m.notifications.values()), m.state],
            default=str,
        )
    )


def _labels(conn: ViserConnection) -> set[str]:
    return conn.read(lambda m: {e.label for e in m.gui.values() if e.label})


def test_a_participant_tab_has_no_experimenter_function_and_no_one_elses_data(server):
    files: list = []
    with (
        HeadlessClient(server.url, "acc-alice", timeout=60) as alice,
        HeadlessClient(server.url, "acc-bob", timeout=60) as bob,
    ):
        alice.connection.add_listener(
            lambda msg, t: files.append(msg) if isinstance(msg, _messages.FileTransferStartDownload) else None
        )
        bob.continue_()
        assert not _labels(alice.connection) & EXPERIMENTER_LABELS
        assert alice.connection.read(lambda m: m.dashboard) is None
        assert alice.state()["participant"] == "acc-alice"
        with ExperimenterClient(server.experimenter_url, timeout=60) as desk:  # the experimenter acts meanwhile
            desk.create_ids(1, prefix="accX")
            desk.skip("acc-alice")
            alice.connection.wait_for(lambda m: m.state["step"] == "e1-scenario-1-path", "the skip", 30)
        sent = _everything_sent(alice.connection)
        assert "acc-bob" not in sent and "accX01" not in sent  # nobody else's ID, step or data
        assert "acc-alice" in sent
    assert files == []
    with pytest.raises(ScriptError, match="experimenter link"):
        HeadlessClient(server.url, "acc-free", free_play=True)  # a participant address cannot open free play


def test_the_sign_in_page_of_a_participant_offers_no_free_play(server):
    with ViserConnection(server.url, timeout=60) as conn:
        conn.wait_for(lambda m: m.has(ui_labels.PARTICIPANT_ID), "the sign-in page")
        assert not _labels(conn) & EXPERIMENTER_LABELS


def test_the_experimenter_link_lists_everyone_skips_and_exports(server):
    with HeadlessClient(server.url, "acc-carol", timeout=60) as carol:
        with ExperimenterClient(server.experimenter_url, timeout=60) as desk:
            new = desk.create_ids(2, prefix="accY", training_scenario="scenario-3")
            listed = {p["participant"]: p for p in desk.participants()}
            assert {"acc-carol", *new} <= set(listed)
            assert listed["acc-carol"]["step"] == "familiarisation" and listed["acc-carol"]["step_number"] == 1
            assert listed[new[0]]["mode"] is None and listed[new[0]]["training_scenario"] == "scenario-3"
            assert "acc-carol" in desk.online()
            after = desk.skip("acc-carol")
            assert after["step"] == "e1-scenario-1-path" and after["step_number"] == 2
            status = carol.connection.wait_for(
                lambda m: m.status.latest if "moved you on" in (m.status.latest or "") else None, "the news", 30
            )
            assert "Now step 2 of 13: Experiment 1 · scenario 1 of 3 · show the path you like." in status
            with pytest.raises(ActionRefusedError, match="cannot be skipped"):
                desk.skip("acc-carol")  # a demonstration step ends with the participant's demonstration
            archive = zipfile.ZipFile(io.BytesIO(desk.export()))
    assert "participants.csv" in archive.namelist() and "likert.csv" in archive.namelist()
    rows = list(csv.DictReader(io.TextIOWrapper(archive.open("participants.csv"), encoding="utf-8")))
    assert "acc-carol" in {r["participant"] for r in rows}


def test_a_wrong_secret_gets_a_page_saying_so_and_nothing_else(server):
    wrong = ui_labels.experimenter_link(server.url, "not-the-secret-0123456789")
    with pytest.raises(ActionRefusedError, match="does not accept this secret"):
        ExperimenterClient(wrong, timeout=30).connect()
    with ViserConnection(wrong, timeout=30) as conn:
        conn.wait_for(lambda m: ui_labels.INVALID_LINK in m.modals.values(), "the refusal page")
        assert conn.read(lambda m: [e.kind for e in m.gui.values()]) == ["Markdown"]  # no field, no button
        assert conn.read(lambda m: m.effective_node(ui_labels.HANDLE_NODE)) is None  # no arm either
        assert conn.read(lambda m: m.dashboard) is None


def test_an_open_id_is_refused_in_a_second_tab_and_a_reload_resumes(server):
    with HeadlessClient(server.url, "acc-dave", timeout=60) as first:
        first.continue_()
        with pytest.raises(ActionRefusedError, match="already open in another tab"):
            HeadlessClient(server.url, "acc-dave", timeout=60).connect()
        assert first.reconnect()["step"] == "e1-scenario-1-path"  # the old connection closed: the reload resumes


def test_a_server_can_require_the_ids_the_experimenter_created(tmp_path):
    with contextlib.redirect_stdout(io.StringIO()):  # viser's banner
        strict = TeachingServer(tmp_path / "study.sqlite", port=0, require_created_ids=True)
    try:
        with pytest.raises(ActionRefusedError, match="not one of the participant IDs"):
            HeadlessClient(strict.url, "P01", timeout=60).connect()
        with ExperimenterClient(strict.experimenter_url, timeout=60) as desk:
            (pid,) = desk.create_ids(1)
        with HeadlessClient(strict.url, pid, timeout=60) as client:
            assert client.state()["participant"] == pid == "P01"
    finally:
        strict.stop()


@pytest.mark.slow  # the analysis of a whole study database, its figures drawn, through the dashboard
def test_the_experimenter_runs_the_analysis_and_downloads_its_report(server):
    with HeadlessClient(server.url, "acc-dora", timeout=60):
        with ExperimenterClient(server.experimenter_url, timeout=120) as desk:
            archive = zipfile.ZipFile(io.BytesIO(desk.analyze()))
    names = archive.namelist()
    assert "report.md" in names and "analysis.json" in names and any(n.endswith(".png") for n in names)
    result = json.loads(archive.read("analysis.json"))
    # nobody here finished an experiment: each signed-in participant is listed as left out, with a reason
    assert result["participants"]["total"] >= 1
    assert "acc-dora" in {e["participant"] for e in result["participants"]["excluded"]}
