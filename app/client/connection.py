"""One websocket to a viser server, kept in sync with a :class:`Mirror` by a reader thread.

Handshake as a browser does it: subprotocol ``viser-v<version>``, then a camera message (viser
counts a client as connected only after its first camera message), then wait for
``ReplayDoneMessage``, which ends the replay of the shared scene. Every later frame updates the
mirror under one condition variable, so callers block in :meth:`ViserConnection.wait_for` until
the model shows what they wait for.

Example (``server_url``: a running ``prefteach serve``):
    >>> from app import ui_labels
    >>> with ViserConnection(server_url) as conn:
    ...     field = conn.wait_for(lambda m: m.candidates(ui_labels.PARTICIPANT_ID), "the sign-in page")[0]
    ...     field.kind
    'Text'
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Any, TypeVar
from urllib.parse import parse_qs, urlsplit

import websockets.exceptions
from viser import _messages
from websockets.sync.client import ClientConnection, connect
from websockets.typing import Subprotocol

from app.client.elements import GuiElement
from app.client.exceptions import ClientTimeoutError, ConnectionLostError, WireFormatError
from app.client.mirror import Mirror
from app.client.wire import SUBPROTOCOL, decode_server_frame, encode_client_message

T = TypeVar("T")


def websocket_url(url: str) -> str:
    """``http://h:p`` / ``ws://h:p`` (optionally with a path) → the websocket URL viser serves.

    A page address with a ``websocket`` parameter (the experimenter link) connects where that
    parameter points, as viser's browser client does.

    Example:
        >>> websocket_url("http://127.0.0.1:8080/?websocket=ws://127.0.0.1:8080/experimenter/abc")
        'ws://127.0.0.1:8080/experimenter/abc'
    """
    pointed = parse_qs(urlsplit(url.strip()).query).get("websocket")
    if pointed:
        url = pointed[0]
    parts = urlsplit(url.strip())
    scheme = {"http": "ws", "ws": "ws", "https": "wss", "wss": "wss"}.get(parts.scheme)
    if scheme is None or not parts.hostname:
        raise WireFormatError(f"url: {url!r} is not http://host:port or ws://host:port")
    try:
        port = parts.port
    except ValueError:
        raise WireFormatError(f"url: {url!r} has an invalid port") from None
    netloc = parts.hostname if port is None else f"{parts.hostname}:{port}"
    return f"{scheme}://{netloc}{parts.path}"


class ViserConnection:
    """A browser-equivalent viser connection: connect, mirror, send GUI and gizmo messages.

    ``timeout`` (s) bounds the handshake and is the default for every wait.

    Example (``viser_server``: a plain viser server; an input edited here reaches its handle):
        >>> with ViserConnection(f"http://127.0.0.1:{viser_server.get_port()}") as conn:
        ...     gain = viser_server.gui.add_slider("Gain", min=0.0, max=1.0, step=0.1, initial_value=0.2)
        ...     slider = conn.wait_for(lambda m: m.candidates("Gain", "Slider"), "the slider")[0]
        ...     conn.set_value(slider, 0.7)   # as a browser does when the participant moves it
        ...     conn.wait_for(lambda m: gain.value == 0.7, "the server to see 0.7")   # re-checked every 0.2 s
        ...     gain.remove()
        True
    """

    def __init__(self, url: str, timeout: float = 30.0) -> None:
        self.url = websocket_url(url)
        self.timeout = timeout
        self.mirror = Mirror()
        self.frames = 0
        self._cond = threading.Condition()
        self._send_lock = threading.Lock()
        self._ws: ClientConnection | None = None
        self._reader: threading.Thread | None = None
        self._closed_reason: str | None = None
        self._listeners: list[Callable[[_messages.Message, float], None]] = []
        self._send_listeners: list[Callable[[_messages.Message, float], None]] = []

    # -- lifecycle ---------------------------------------------------------------------------
    def open(self) -> ViserConnection:
        try:
            self._ws = connect(
                self.url,
                subprotocols=[Subprotocol(SUBPROTOCOL)],
                max_size=None,
                compression=None,
                open_timeout=self.timeout,
            )
        except (OSError, websockets.exceptions.WebSocketException, TimeoutError) as exc:
            raise ConnectionLostError(f"cannot connect to {self.url}: {exc}") from None
        self._reader = threading.Thread(target=self._read_loop, name=f"viser-client {self.url}", daemon=True)
        self._reader.start()
        self.send(camera_message())
        self.wait_for(lambda m: m.replay_done, "the end of the initial scene replay")
        return self

    def close(self) -> None:
        if self._ws is not None:
            self._ws.close()
        if self._reader is not None and self._reader is not threading.current_thread():
            self._reader.join(timeout=5.0)

    def __enter__(self) -> ViserConnection:
        return self.open()

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def connected(self) -> bool:
        return self._ws is not None and self._closed_reason is None

    def add_listener(self, listener: Callable[[_messages.Message, float], None], *, sent: bool = False) -> None:
        """Call ``listener(message, perf_counter_time)`` for every message received (on the reader
        thread) or, with ``sent=True``, for every message this client sent."""
        (self._send_listeners if sent else self._listeners).append(listener)

    def _read_loop(self) -> None:
        assert self._ws is not None
        reason = "closed by the client"
        try:
            for data in self._ws:
                arrived = time.perf_counter()
                if isinstance(data, str):
                    continue  # viser never sends text frames
                frame = decode_server_frame(data)
                with self._cond:
                    for message in frame.messages:
                        self.mirror.apply(message)
                    self.frames += 1
                    self._cond.notify_all()
                for message in frame.messages:
                    for listener in self._listeners:
                        listener(message, arrived)
            if self._ws.close_code not in (None, 1000):
                reason = f"server closed the connection ({self._ws.close_code}: {self._ws.close_reason or 'no reason'})"
        except websockets.exceptions.ConnectionClosed as exc:
            reason = f"connection lost ({exc})"
        except WireFormatError as exc:
            reason = str(exc)
        finally:
            with self._cond:
                self._closed_reason = reason
                self._cond.notify_all()

    # -- sending -----------------------------------------------------------------------------
    def send(self, message: _messages.Message) -> None:
        """Send one client message; raises :class:`ConnectionLostError` if the socket is gone."""
        if self._ws is None or self._closed_reason is not None:
            raise ConnectionLostError(f"not connected to {self.url}: {self._closed_reason or 'never opened'}")
        try:
            with self._send_lock:
                self._ws.send(encode_client_message(message))
        except websockets.exceptions.ConnectionClosed as exc:
            raise ConnectionLostError(f"connection to {self.url} lost while sending: {exc}") from None
        now = time.perf_counter()
        for listener in self._send_listeners:
            listener(message, now)

    def set_value(self, element: GuiElement, value: Any) -> None:
        """What a browser sends when an input changes (a button press is ``value=True``)."""
        self.send(_messages.GuiUpdateMessage(element.uuid, {"value": value}))
        with self._cond:
            if element.kind != "Button":  # the browser shows its own edit at once
                element.value = value

    # -- waiting -----------------------------------------------------------------------------
    def wait_for(self, predicate: Callable[[Mirror], T | None], waiting_for: str, timeout: float | None = None) -> T:
        """Block until ``predicate(mirror)`` is truthy and return it; time-out or loss raise."""
        limit = self.timeout if timeout is None else timeout
        deadline = time.monotonic() + limit
        with self._cond:
            while True:
                result = predicate(self.mirror)
                if result:
                    return result
                if self._closed_reason is not None:
                    raise ConnectionLostError(f"{self._closed_reason} while waiting for {waiting_for}")
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    raise ClientTimeoutError(waiting_for, limit, self.mirror.status.latest)
                self._cond.wait(min(remaining, 0.2))  # also re-check predicates on outside state

    def read(self, fn: Callable[[Mirror], T]) -> T:
        """Evaluate ``fn(mirror)`` under the lock (a consistent snapshot)."""
        with self._cond:
            return fn(self.mirror)


def camera_message(
    position: tuple[float, float, float] = (1.5, 0.0, 1.0),
    look_at: tuple[float, float, float] = (0.4, 0.0, 0.1),
    fov: float = 0.9,
    size: tuple[int, int] = (1280, 720),
) -> _messages.ViewerCameraMessage:
    """The browser's camera as viser's client reports it (world frame, z up; ``fov`` in rad,
    ``size`` in pixels, width × height). viser needs one before it counts a client as connected;
    the default looks at the table as a 1280×720 page would."""
    return _messages.ViewerCameraMessage(
        wxyz=(1.0, 0.0, 0.0, 0.0),
        position=position,
        fov=fov,
        near=0.01,
        far=100.0,
        image_height=size[1],
        image_width=size[0],
        look_at=look_at,
        up_direction=(0.0, 0.0, 1.0),
    )
