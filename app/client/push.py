"""A participant's push on the moving arm: the gizmo held a constant spring stretch ahead of the hand.

A drag of the arrows during Execute pulls the hand with a spring, F = k_h (target − x)
(:func:`robot.modes.push_force`, k_h = :data:`robot.modes.HAND_STIFFNESS`). To push with a force
``force_n`` the client keeps the gizmo at x + F/k_h as the hand moves: x is read from the carried
object (drawn at the hand on every tick, also while the gizmo is held) and extrapolated by its
velocity over the age of the reading plus half a send period (the gizmo then sits still for one),
so a push across the motion is not read as holding the arm back.

Example:
    >>> ahead(np.array([0.4, 0.1, 0.3]), np.array([0.0, -0.2, 0.0]), 0.05, np.array([0.0, 0.0, 15.0]), 300.0)
    [0.4, 0.09, 0.35]
"""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np
from viser import _messages

from app import ui_labels
from app.client.connection import ViserConnection
from app.client.gizmo import release_gizmo


def ahead(tcp: np.ndarray, velocity: np.ndarray, lead_s: float, force_n: np.ndarray, stiffness: float) -> list[float]:
    """Where the gizmo goes (m): the hand ``lead_s`` seconds on, stretched by F/k."""
    return np.round(tcp + velocity * lead_s + force_n / stiffness, 9).tolist()


def push_on_gizmo(
    conn: ViserConnection, start: float, at_s: float, duration_s: float, force_n: np.ndarray, rate_hz: float
) -> int:
    """From ``at_s`` s after ``start`` (perf_counter) push with ``force_n`` (N, world) for ``duration_s`` s
    through gizmo updates at ``rate_hz``; returns how many were sent."""
    from robot.modes import HAND_STIFFNESS  # the server's own spring: a light import only when pushing

    handle = conn.wait_for(lambda m: m.effective_node(ui_labels.HANDLE_NODE), "the gizmo")
    parent = ui_labels.HANDLE_NODE.rsplit("/", 1)[0]
    time.sleep(max(0.0, start + at_s - time.perf_counter()))
    rotation, origin = conn.read(lambda m: m.world_pose(parent))
    # the handle sits at the hand until grabbed; from then on the carried object moves with the hand
    hand0 = conn.read(lambda m: m.world_pose(ui_labels.HANDLE_NODE)[1])
    carried0 = conn.read(lambda m: m.world_pose(ui_labels.CARRIED_NODE)[1])
    seen, seen_at, velocity = carried0, time.perf_counter(), np.zeros(3)
    period = 1.0 / rate_hz
    conn.send(_messages.TransformControlsDragStartMessage(ui_labels.HANDLE_NODE, owner=handle.owner))
    sent, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < duration_s:
        now = time.perf_counter()
        carried = conn.read(lambda m: m.world_pose(ui_labels.CARRIED_NODE)[1])
        if np.linalg.norm(carried - seen) > 1e-6:  # a new reading: the hand's velocity since the last one
            velocity, seen, seen_at = (carried - seen) / max(now - seen_at, 1e-3), carried, now
        target = ahead(hand0 + seen - carried0, velocity, now - seen_at + period / 2, force_n, HAND_STIFFNESS)
        local = rotation.T @ (np.asarray(target) - origin)  # viser poses are T_parent_local
        position = (float(local[0]), float(local[1]), float(local[2]))
        conn.send(
            _messages.TransformControlsUpdateMessage(ui_labels.HANDLE_NODE, handle.wxyz, position, owner=handle.owner)
        )
        sent += 1
        time.sleep(max(0.0, t0 + sent * period - time.perf_counter()))
    release_gizmo(conn, handle.owner)
    return sent


@contextmanager
def pushing(
    conn: ViserConnection, at_s: float, duration_s: float, force_n: np.ndarray, rate_hz: float
) -> Iterator[None]:
    """Push (:func:`push_on_gizmo`) from ``at_s`` s after entering, on a thread of its own, while the body
    presses Execute and waits; on leaving, wait for the push to end and raise what it raised."""
    failed: list[BaseException] = []
    start = time.perf_counter()

    def push() -> None:
        try:
            push_on_gizmo(conn, start, at_s, duration_s, force_n, rate_hz)
        except Exception as exc:  # noqa: BLE001 - raised again on the caller's thread
            failed.append(exc)

    pusher = threading.Thread(target=push, name="prefteach-push", daemon=True)
    pusher.start()
    yield
    pusher.join()
    if failed:
        raise failed[0]
