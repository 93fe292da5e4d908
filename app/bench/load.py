"""Load benchmark: many headless participants dragging at once; gizmo → arm pose latency, no lost record.

Each participant signs in, and ``demos`` times: Start demonstration, drags the gizmo at the
browser's 20 Hz for ``drag_s`` seconds, Stop, Learn (in familiarisation the session stores it as
practice). Latency of one gizmo update = arrival of the next arm pose message (a node under
``/panda`` in this client's scope) − the time the update was sent; the median is over every
update of every participant. Afterwards each participant's own session state must list every
demonstration it had confirmed: ``lost`` counts the ones missing. Demonstrations the server
rejects (the arm lagged too far behind the hand) are counted in ``rejected_by_server``.

Run it with ``prefteach bench --only app`` (part ``client``): its figures are benchmarks, not tests.
"""

from __future__ import annotations

import os
import tempfile
import threading
import time
from typing import Any

import numpy as np
from viser import _messages

from app.client.exceptions import ActionRefusedError
from app.client.headless import HeadlessClient
from app.client.server_process import ServerProcess
from app.client.side_by_side import side_by_side
from app.exceptions import AppError

ARM_PREFIX = "/panda"  # the app's URDF root: a pose message under it means the arm moved
LATENCY_GOAL_MS = 100.0  # median target (ms) with 8 participants on 2 cores
_POSE_MESSAGES = (_messages.SetPositionMessage, _messages.SetOrientationMessage)


class _LatencyProbe:
    """Pairs each sent gizmo update with the next arm pose message that arrives for this client."""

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


def _participant(url: str, pid: str, demos: int, drag_s: float, timeout: float, out: dict[str, Any]) -> None:
    probe = _LatencyProbe()
    out.update(confirmed=0, rejected=0, stored=0, error=None, probe=probe)
    try:
        with HeadlessClient(url, pid, timeout=timeout) as client:
            conn = client.connection
            conn.add_listener(probe.on_message)
            conn.add_listener(probe.on_send, sent=True)
            context = client.state()["context"]
            start, goal = np.asarray(context["start"]), np.asarray(context["goal"])
            for _ in range(demos):
                t = np.linspace(0.0, drag_s, max(2, int(drag_s * 20)))
                s = 0.5 - 0.5 * np.cos(np.pi * t / drag_s)  # start and end at rest
                lift = 0.12 * np.sin(np.pi * s)[:, None] * np.array([0.0, 0.0, 1.0])
                try:
                    client.demonstrate(
                        {"t": t.tolist(), "x": (start + s[:, None] * (goal - start) + lift).tolist()}, "path"
                    )
                except ActionRefusedError:
                    out["rejected"] += 1  # the arm did not follow well enough: nothing to learn, nothing stored
                    continue
                client.learn("path")
                out["confirmed"] += 1
            out["stored"] = len(client.state().get("demonstrations") or [])
    except AppError as exc:
        out["error"] = f"{type(exc).__name__}: {exc}"


def run_load(
    url: str,
    participants: int = 8,
    *,
    demos: int = 2,
    drag_s: float = 4.0,
    timeout: float = 120.0,
    prefix: str = "load",
) -> dict[str, Any]:
    """Run the load against a running server; returns latency statistics and record counts."""
    outs: list[dict[str, Any]] = [{} for _ in range(participants)]
    tag = f"{prefix}-{int(time.time())}"
    elapsed = side_by_side(
        participants, lambda i: _participant(url, f"{tag}-{i + 1}", demos, drag_s, timeout, outs[i]), "load"
    )
    latencies = np.concatenate([np.asarray(o["probe"].latencies) for o in outs]) * 1000.0
    sent = sum(len(o["probe"].sent) for o in outs)
    return {
        "participants": participants,
        "elapsed_s": round(elapsed, 2),
        "gizmo_updates_sent": sent,
        "latency_ms": {
            "median": _r(np.median(latencies)),
            "p90": _r(np.percentile(latencies, 90)),
            "max": _r(latencies.max()),
            "n": int(latencies.size),
            "goal_median": LATENCY_GOAL_MS,
        }
        if latencies.size
        else {"n": 0},
        "confirmed": sum(o["confirmed"] for o in outs),
        "rejected_by_server": sum(o["rejected"] for o in outs),
        "stored": sum(o["stored"] for o in outs),
        "lost": sum(max(0, o["confirmed"] - o["stored"]) for o in outs),
        "errors": [o["error"] for o in outs if o["error"]],
    }


def load_benchmark(quick: bool = False) -> dict[str, Any]:
    """Start ``prefteach serve`` on a free port with a temporary database and run :func:`run_load` on it."""
    with tempfile.TemporaryDirectory(prefix="prefteach-load-") as tmp:
        with ServerProcess(os.path.join(tmp, "study.sqlite")) as server:
            return run_load(server.url, 8, demos=1 if quick else 3, drag_s=3.0 if quick else 5.0)


def _r(value: float) -> float:
    return round(float(value), 1)
