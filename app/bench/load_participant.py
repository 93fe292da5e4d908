"""One participant of the load bench, in a process of its own as a real person's browser is.

It signs in (or is refused because the server is full), waits for the start signal so every
participant works at once, then gives ``demos`` path demonstrations dragging the gizmo at the
browser's 20 Hz for ``drag_s`` seconds each, pressing Learn after each. It reports:

- every gizmo update's latency: arrival of the next arm pose message (a node under ``/panda`` in
  this client's scope) − the time the update was sent;
- per demonstration the wall time the recording was held (Start's answer → Stop) and the
  duration the server recorded, or that the server rejected it (the arm lagged the hand);
- the session's wall time from the start signal to the last Learn, and the CPU this client used
  meanwhile (on one machine the clients take cores from the server).
"""

from __future__ import annotations

import threading
import time
from typing import Any

import numpy as np
from viser import _messages

from app.client.exceptions import ActionRefusedError, ServerFullError
from app.client.headless import HeadlessClient

ARM_PREFIX = "/panda"  # the app's URDF root: a pose message under it means the arm moved
_POSE_MESSAGES = (_messages.SetPositionMessage, _messages.SetOrientationMessage)


class LatencyProbe:
    """Pairs each sent gizmo update with the next arm pose message that arrives for this client.

    Example:
        >>> probe = LatencyProbe()
        >>> probe.on_send(_messages.TransformControlsUpdateMessage("/h", (1, 0, 0, 0), (0, 0, 0), "o"), 1.0)
        >>> probe.on_message(_messages.SetPositionMessage("/panda/link1", (0, 0, 0)), 1.25)
        >>> probe.latencies
        [0.25]
    """

    def __init__(self) -> None:
        self.sent: list[float] = []
        self.latencies: list[float] = []
        self._lock = threading.Lock()
        self._next = 0

    def on_send(self, message: _messages.Message, sent: float) -> None:
        if isinstance(message, _messages.TransformControlsUpdateMessage):
            with self._lock:
                self.sent.append(sent)

    def on_message(self, message: _messages.Message, arrived: float) -> None:
        if not isinstance(message, _POSE_MESSAGES) or not message.name.startswith(ARM_PREFIX):
            return
        with self._lock:
            answered = [t for t in self.sent[self._next :] if t <= arrived]
            # one pose answers every update sent before it (the server keeps the latest hand target)
            self.latencies.extend(arrived - t for t in answered)
            self._next += len(answered)


def demonstration_path(start: np.ndarray, goal: np.ndarray, drag_s: float) -> dict[str, list]:
    """A hand moving start → goal in ``drag_s`` s over a 12 cm arc, at rest at both ends, 20 Hz samples."""
    t = np.linspace(0.0, drag_s, max(2, int(drag_s * 20)))
    s = 0.5 - 0.5 * np.cos(np.pi * t / drag_s)
    lift = 0.12 * np.sin(np.pi * s)[:, None] * np.array([0.0, 0.0, 1.0])
    return {"t": t.tolist(), "x": (start + s[:, None] * (goal - start) + lift).tolist()}


def participant(url: str, pid: str, demos: int, drag_s: float, timeout: float, signals: Any) -> dict:
    """The whole participant (run in its own process). ``signals``: ``signed.put`` says whether it signed
    in, ``go.wait()`` is the common start, ``done.put`` says the work is over and ``leave.wait()``
    keeps the tab open until the server's CPU was read; returns the figures (module docstring)."""
    signed, go, done, leave = signals
    probe = LatencyProbe()
    out: dict[str, Any] = {"pid": pid, "signed_in": False, "full": False, "error": None, "demos": []}
    told = False  # the bench waits for one word on `signed` and, once signed in, one on `done`
    try:
        with HeadlessClient(url, pid, timeout=timeout) as client:
            out["signed_in"] = told = True
            signed.put(True)
            go.wait(timeout)
            conn = client.connection
            conn.add_listener(probe.on_message)
            conn.add_listener(probe.on_send, sent=True)
            context = client.state()["context"]
            path = demonstration_path(np.asarray(context["start"]), np.asarray(context["goal"]), drag_s)
            started, cpu_started = time.perf_counter(), time.process_time()
            for _ in range(demos):
                try:
                    shown = client.demonstrate(path, "path")
                except ActionRefusedError:  # the arm did not follow well enough: nothing to learn, nothing stored
                    out["demos"].append({"rejected": True})
                    continue
                recorded = client.learn("path")["demonstrations"][-1]["duration_s"]
                out["demos"].append({"rejected": False, "held_s": shown["held_s"], "recorded_s": recorded})
            out["session_s"] = time.perf_counter() - started
            out["cpu"] = (time.process_time() - cpu_started) / out["session_s"]  # this client's share of a core
            done.put(pid)
            leave.wait(timeout)
    except ServerFullError:
        out["full"] = True
    except Exception as exc:  # noqa: BLE001 - any failure is a figure of the bench, not its end
        out["error"] = f"{type(exc).__name__}: {exc}"
    if not told:
        signed.put(False)
    elif "session_s" not in out:
        done.put(pid)
    out["latencies"] = probe.latencies
    out["updates_sent"] = len(probe.sent)
    return out
