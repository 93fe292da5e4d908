"""The study's port on a lab's network, attacked over viser's own protocol as the probe did (scaled down):
no public tunnel on request, no stored form messages, no foreign page or Host, no socket beyond the
bound, the security headers on every answer, and one plain log line for each refusal."""

from __future__ import annotations

import contextlib
import http.client
import io
import logging

import pytest
import viser
import viser._viser
import websockets.exceptions
from viser import _messages
from websockets.sync.client import connect

from app import ui_labels
from app.client.connection import ViserConnection, websocket_url
from app.client.wire import SUBPROTOCOL
from app.web.guard import ACCEPTED_CLIENT_MESSAGES, MAX_URL_CHARS, SECURITY_HEADERS, UNUSED_HANDLERS, guarded_viser

# What a plain viser 1.1.1 server acts on: a viser that handles a new kind (or renames one) fails
# here, so someone decides whether the study uses it before it reaches the server.
VISER_HANDLED = {
    "GuiUpdateMessage",
    "GuiButtonHoldMessage",
    "GuiFormSubmitMessage",
    "GuiFormDirtyMessage",
    "FileTransferStartUpload",
    "FileTransferPart",
    "CommandTriggerMessage",
    "TransformControlsUpdateMessage",
    "TransformControlsDragStartMessage",
    "TransformControlsDragEndMessage",
    "SceneNodeClickMessage",
    "SceneNodeDragMessage",
    "ScenePointerMessage",
    "ShareUrlRequest",
    "ShareUrlDisconnect",
}


@pytest.fixture
def quiet():
    with contextlib.redirect_stdout(io.StringIO()):  # viser's banners
        yield


@pytest.fixture
def small(quiet):
    """A guarded plain viser server that allows two websockets and one reverse proxy's origin."""
    guarded = guarded_viser(
        "127.0.0.1", 0, allow_origins=("https://study.lab.example",), max_connections=2, verbose=False
    )
    guarded.handshake.open_doors()
    yield guarded
    guarded.server.stop()


class _TunnelRecorder:
    made: list[tuple] = []

    def __init__(self, *args: object) -> None:
        _TunnelRecorder.made.append(args)


def _get(url: str, path: str = "/", **headers: str) -> http.client.HTTPResponse:
    host, port = url.removeprefix("http://").split(":")
    conn = http.client.HTTPConnection(host, int(port), timeout=30)
    conn.request("GET", path, headers=headers)
    return conn.getresponse()


def _upgrade(url: str, **headers: str) -> http.client.HTTPResponse:
    """A websocket opening request as a browser sends it, with ``headers`` (Host, Origin) of the caller's choice."""
    return _get(
        url,
        Upgrade="websocket",
        Connection="Upgrade",
        **{"Sec-WebSocket-Key": "dGhlIHNhbXBsZSBub25jZQ==", "Sec-WebSocket-Version": "13"},
        **{"Sec-WebSocket-Protocol": SUBPROTOCOL},
        **headers,
    )


def test_the_allow_list_and_the_unregistered_handlers_are_the_pinned_viser_s(quiet):
    assert viser.__version__ == "1.1.1"
    known = _messages.Message._subclass_from_type_string()
    assert ACCEPTED_CLIENT_MESSAGES <= set(known)  # a renamed kind would fail the study's own tabs
    plain = viser.ViserServer(port=0, verbose=False)
    try:
        handled = {cls.__name__ for cls in plain._websock_server._incoming_handlers}
    finally:
        plain.stop()
    assert handled == VISER_HANDLED
    assert {cls.__name__ for cls in UNUSED_HANDLERS} <= handled - ACCEPTED_CLIENT_MESSAGES


def test_a_share_request_from_any_tab_makes_no_tunnel_and_reaches_no_tab(server, monkeypatch, caplog):
    caplog.set_level(logging.WARNING)
    monkeypatch.setattr(viser._viser, "ViserTunnel", _TunnelRecorder)
    _TunnelRecorder.made.clear()
    seen: list[str] = []
    wrong = ui_labels.experimenter_link(server.url, "not-the-secret-0123456789")
    with ViserConnection(server.url, timeout=60) as unsigned, ViserConnection(wrong, timeout=60) as refused:
        for conn in (unsigned, refused):
            conn.add_listener(lambda msg, t: seen.append(type(msg).__name__))
            for _ in range(3):
                conn.send(_messages.ShareUrlRequest())
            conn.send(_messages.ShareUrlDisconnect())
        unsigned.wait_for(lambda m: server.gate.dropped.get("ShareUrlRequest", 0) >= 6 or None, "the drops", 30)
        unsigned.wait_for(lambda m: server.gate.dropped.get("ShareUrlDisconnect", 0) >= 2 or None, "the drops", 30)
        with ViserConnection(server.url, timeout=60) as later:
            assert later.wait_for(lambda m: m.has(ui_labels.PARTICIPANT_ID), "the sign-in page")  # still answers
    assert _TunnelRecorder.made == []
    assert "ShareUrlUpdated" not in seen
    drops = [r.getMessage() for r in caplog.records if "dropped a ShareUrlRequest" in r.getMessage()]
    assert len(drops) == 2  # one line per connection and kind, not one per message
    assert all(r.exc_info is None for r in caplog.records)


def test_form_messages_are_neither_stored_nor_replayed(server):
    replayed: list[str] = []
    with ViserConnection(server.url, timeout=60) as unsigned:
        before = server.gate.dropped.get("GuiFormDirtyMessage", 0)
        for n in range(3):
            unsigned.send(_messages.GuiFormDirtyMessage(uuid=f"form-{n}-" + "x" * 100_000))
        unsigned.wait_for(
            lambda m: server.gate.dropped.get("GuiFormDirtyMessage", 0) >= before + 3 or None, "the drops", 30
        )
    stored = server.viser._websock_server._broadcast_buffer.message_from_id.values()
    assert not [m for m in stored if isinstance(m, _messages.GuiFormDirtyMessage)]
    later = ViserConnection(server.url, timeout=60)
    later.add_listener(lambda msg, t: replayed.append(type(msg).__name__))
    with later:
        later.wait_for(lambda m: m.has(ui_labels.PARTICIPANT_ID), "the sign-in page")
    assert "GuiFormDirtyMessage" not in replayed and "ReplayDoneMessage" in replayed


def test_a_page_of_another_site_gets_nothing_and_the_study_s_own_page_connects(server):
    with pytest.raises(websockets.exceptions.InvalidStatus) as refused:
        connect(websocket_url(server.url), origin="http://evil.example", subprotocols=[SUBPROTOCOL]).close()
    assert refused.value.response.status_code == 403
    assert b"evil.example" in refused.value.response.body and b"Participant" not in refused.value.response.body
    elsewhere = f"http://localhost:{server.port + 1}"  # another program's page on this machine
    assert _upgrade(server.url, Origin=elsewhere).status == 403
    with connect(websocket_url(server.url), origin=f"http://localhost:{server.port}", subprotocols=[SUBPROTOCOL]):
        pass  # the page's own origin (and no origin at all: every ViserConnection here) is accepted


def test_a_foreign_host_dns_rebinding_gets_403_for_the_page_and_the_websocket(server):
    rebound = f"evil.example:{server.port}"
    page = _get(server.url, Host=rebound)
    assert page.status == 403 and b"<html" not in page.read()
    assert _upgrade(server.url, Host=rebound).status == 403
    assert _get(server.url, Host=f"localhost:{server.port}").status == 200


def test_an_allowed_origin_behind_a_proxy_connects_and_sockets_beyond_the_bound_are_refused(small):
    url = f"http://127.0.0.1:{small.server.get_port()}"
    proxied = _upgrade(url, Origin="https://study.lab.example", Host="study.lab.example")
    assert proxied.status == 101
    proxied.close()
    with ViserConnection(url, timeout=30) as first:
        first.wait_for(lambda m: small.handshake.open_connections <= 1 or None, "the proxied socket to close", 30)
        with ViserConnection(url, timeout=30):
            full = _upgrade(url)
            assert full.status == 503 and b"--max-connections" in full.read()
            assert small.handshake.open_connections == 2
        first.wait_for(lambda m: small.handshake.open_connections == 1 or None, "the count to drop", 30)
        with ViserConnection(url, timeout=30) as again:
            assert again.connected


def test_every_answer_carries_the_headers_and_a_long_url_gets_414(server):
    for response in (_get(server.url), _get(server.url, "/no-such-file"), _get(server.url, Host="evil.example")):
        assert {name: response.getheader(name) for name in SECURITY_HEADERS} == SECURITY_HEADERS
    assert _get(server.url).status == 200
    assert _get(server.url, "/" + "a" * 8000).status == 414
    assert _get(server.url, "/" + "a" * 300).status == 404  # a name no file system holds: not a 500
    assert _get(server.url, "/?websocket=" + "a" * (MAX_URL_CHARS - 20)).status == 200


def test_a_malformed_frame_closes_its_connection_with_one_log_line(server, caplog):
    caplog.set_level(logging.INFO)
    for frame in (b"\x81\xa4type\xa3Foo", b"not msgpack at all"):
        with connect(websocket_url(server.url), subprotocols=[SUBPROTOCOL]) as ws:
            ws.send(frame)
            with pytest.raises(websockets.exceptions.ConnectionClosed):
                while True:
                    ws.recv(timeout=30)
    lines = [r for r in caplog.records if "no viser message" in r.getMessage()]
    assert len(lines) == 2 and all(r.exc_info is None for r in lines)
    assert not [r for r in caplog.records if r.getMessage() == "connection handler failed"]
    with ViserConnection(server.url, timeout=60) as conn:  # the server is unharmed
        assert conn.wait_for(lambda m: m.has(ui_labels.PARTICIPANT_ID), "the sign-in page")
