"""The client's wire layer against a tiny viser server started in-process on a free port."""

from __future__ import annotations

import importlib.metadata
import threading
import tomllib
from pathlib import Path

import numpy as np
import pytest
import viser
from viser import _messages

from app.client.connection import ViserConnection, websocket_url
from app.client.exceptions import ConnectionLostError, ElementNotFoundError, WireFormatError
from app.client.wire import SUBPROTOCOL, VISER_VERSION, decode_server_frame, encode_server_frame


@pytest.fixture(scope="module")
def server():
    srv = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    yield srv
    srv.stop()


def test_client_and_server_speak_the_same_viser_version():
    assert SUBPROTOCOL == f"viser-v{viser.__version__}"
    assert VISER_VERSION == importlib.metadata.version("viser")
    pyproject = tomllib.loads((Path(__file__).parents[3] / "pyproject.toml").read_text())
    pins = [d for d in pyproject["project"]["dependencies"] if d.replace(" ", "").startswith("viser")]
    assert pins == [f"viser=={VISER_VERSION}"]  # pinned exactly: the wire protocol changes between versions


def test_server_frames_decode_with_aligned_binary_buffers():
    points = np.arange(9, dtype=np.float32).reshape(3, 3)
    colors = np.array([1, 2, 3], dtype=np.uint8)  # 3 bytes: the next buffer must be re-aligned

    def cloud(pts: np.ndarray) -> _messages.PointCloudProps:
        return _messages.PointCloudProps(
            points=pts,
            colors=colors,
            point_size=0.1,
            point_shape="square",
            precision="float32",
            scale=1.0,
            point_shading="flat",
        )

    odd, props = cloud(np.ones((1, 3), np.float32)), cloud(points)
    frame = encode_server_frame([_messages.PointCloudMessage("/a", odd), _messages.PointCloudMessage("/b", props)])
    decoded = decode_server_frame(frame).messages
    assert [m.name for m in decoded] == ["/a", "/b"]
    np.testing.assert_array_equal(decoded[1].props["points"].reshape(3, 3), points)
    np.testing.assert_array_equal(decoded[1].props["colors"], colors.ravel())


def test_truncated_frames_raise_a_clear_error():
    frame = encode_server_frame([_messages.ResetGuiMessage()])
    with pytest.raises(WireFormatError, match="truncated"):
        decode_server_frame(frame[:-3])
    with pytest.raises(WireFormatError, match="too short"):
        decode_server_frame(b"\x00" * 5)


def test_urls_accept_http_and_ws_and_reject_others():
    assert websocket_url("http://127.0.0.1:8080") == "ws://127.0.0.1:8080"
    assert websocket_url("ws://localhost:9") == "ws://localhost:9"
    with pytest.raises(WireFormatError, match="url"):
        websocket_url("ftp://x:1")


def test_a_wrong_version_is_refused_by_the_server(server, monkeypatch):
    monkeypatch.setattr("app.client.connection.SUBPROTOCOL", "viser-v0.0.1")
    with pytest.raises(ConnectionLostError, match="ersion mismatch"):
        ViserConnection(f"http://127.0.0.1:{server.get_port()}", timeout=5).open()


def test_mirror_button_text_and_gizmo_round_trip(server):
    pressed = threading.Event()
    samples: list[tuple[str, tuple]] = []
    button = server.gui.add_button("Press me")
    text = server.gui.add_text("Readout", initial_value="hello", disabled=True)
    gizmo = server.scene.add_transform_controls("/demo/handle", position=(0.3, 0.0, 0.4))
    server.scene.add_frame("/demo", position=(0.1, 0.0, 0.0), show_axes=False)
    button.on_click(lambda _: pressed.set())

    @gizmo.on_update
    async def _(event) -> None:
        samples.append((event.phase, tuple(np.round(gizmo.position, 6))))

    with ViserConnection(f"ws://127.0.0.1:{server.get_port()}", timeout=10) as conn:
        assert conn.read(lambda m: m.find("Readout").value) == "hello"
        conn.set_value(conn.read(lambda m: m.find("Press me")), True)
        assert pressed.wait(5)
        text.value = "changed"
        conn.wait_for(lambda m: m.find("Readout").value == "changed", "the new text")
        node = conn.read(lambda m: m.effective_node("/demo/handle"))
        assert node.owner == "" and node.position == pytest.approx((0.3, 0.0, 0.4))
        _, world = conn.read(lambda m: m.world_pose("/demo/handle"))
        assert world == pytest.approx([0.4, 0.0, 0.4])
        conn.send(_messages.TransformControlsDragStartMessage("/demo/handle", owner=""))
        conn.send(_messages.TransformControlsUpdateMessage("/demo/handle", (1, 0, 0, 0), (0.2, 0.1, 0.3), owner=""))
        conn.send(
            _messages.TransformControlsUpdateMessage("/demo/handle", (1, 0, 0, 0), (0.2, 0.1, 0.3), owner="7")
        )  # wrong owner: ignored
        conn.send(_messages.TransformControlsDragEndMessage("/demo/handle", owner=""))
        conn.wait_for(lambda m: len(samples) >= 3, "gizmo callbacks")
        with pytest.raises(ElementNotFoundError, match="Readout"):
            conn.read(lambda m: m.find("No such button"))
    assert [s[0] for s in samples] == ["start", "update", "end"]
    assert samples[1][1] == pytest.approx((0.2, 0.1, 0.3))


def test_a_server_that_never_answers_times_out_naming_what_was_awaited(server):
    from app.client.exceptions import ClientTimeoutError
    from app.client.headless import HeadlessClient

    with pytest.raises(ClientTimeoutError, match="sign-in page"):
        HeadlessClient(f"http://127.0.0.1:{server.get_port()}", "P1", timeout=0.5).connect()


def test_per_client_nodes_shadow_shared_ones_and_modals_cover_the_page(server):
    @server.on_client_connect
    def _(client) -> None:
        client.scene.add_frame("/shadowed", position=(0.0, 0.0, 1.0), show_axes=False)
        with client.gui.add_modal("Page"):
            client.gui.add_button("Next")

    server.scene.add_frame("/shadowed", position=(5.0, 0.0, 0.0), show_axes=False)
    server.gui.add_button("Next")
    with ViserConnection(f"http://127.0.0.1:{server.get_port()}", timeout=10) as conn:
        conn.wait_for(
            lambda m: (
                m.modals and ("/shadowed", "") in m.nodes and len([n for n in m.nodes if n[0] == "/shadowed"]) == 2
            ),
            "both variants",
        )
        node = conn.read(lambda m: m.effective_node("/shadowed"))
        assert node.owner != "" and node.position == pytest.approx((0.0, 0.0, 1.0))
        assert conn.read(lambda m: m.in_top_modal(m.find("Next")))
