"""A participant's hand on the gizmo: dragged through samples at the browser's rate, then held.

The browser sends gizmo updates at most every 50 ms (:data:`BROWSER_DRAG_RATE_HZ`) and a hand
moves between samples, so a drag fills gaps longer than that linearly and then sends samples at
least 50 ms apart: denser updates would test a load no participant produces.

Example:
    >>> import numpy as np
    >>> times, points = continuous(np.array([0.0, 0.2]), np.array([[0.0, 0, 0], [0.2, 0, 0]]), 0.05)
    >>> times.round(2).tolist(), paced(times, 0.05)
    ([0.0, 0.05, 0.1, 0.15, 0.2], [0, 1, 2, 3, 4])
"""

from __future__ import annotations

import time

import numpy as np
from viser import _messages

from app import ui_labels
from app.client.connection import ViserConnection
from app.client.exceptions import ClientTimeoutError
from app.client.mirror import Mirror

BROWSER_DRAG_RATE_HZ = 20.0
SETTLE_TOLERANCE_M = 0.01  # before "Stop demonstration", wait until the arm is this close to the hand ...
SETTLE_MAX_S = 3.0  # ... but no longer than this


def drag_gizmo(
    conn: ViserConnection,
    points: np.ndarray,
    times: np.ndarray | float,
    owner: str,
    rate_hz: float,
    release: bool = True,
) -> int:
    """Drag the gizmo through ``points`` (world frame, m) at ``times`` (s from now, or a total duration);
    ``owner`` echoes the node's owner as viser requires. With ``release=False`` the hand stays on the
    gizmo at the last point until :func:`release_gizmo`. Returns the number of updates sent."""
    points = np.asarray(points, dtype=float)
    times = (
        np.linspace(0.0, float(times), len(points))
        if isinstance(times, int | float)
        else np.asarray(times, dtype=float)
    )
    times, points = continuous(times, points, 1.0 / rate_hz)
    rotation, origin = conn.read(lambda m: m.world_pose(ui_labels.HANDLE_NODE.rsplit("/", 1)[0]))
    wxyz = conn.wait_for(lambda m: m.effective_node(ui_labels.HANDLE_NODE), "the gizmo").wxyz
    keep = paced(times, 1.0 / rate_hz)
    conn.send(_messages.TransformControlsDragStartMessage(ui_labels.HANDLE_NODE, owner=owner))
    t0 = time.perf_counter()
    for k in keep:
        delay = t0 + times[k] - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
        local = rotation.T @ (points[k] - origin)  # viser poses are T_parent_local
        position = (float(local[0]), float(local[1]), float(local[2]))
        conn.send(_messages.TransformControlsUpdateMessage(ui_labels.HANDLE_NODE, wxyz, position, owner=owner))
    if release:
        release_gizmo(conn, owner)
    return len(keep)


def release_gizmo(conn: ViserConnection, owner: str) -> None:
    """Let go of the gizmo (ends the drag :func:`drag_gizmo` began with ``release=False``)."""
    conn.send(_messages.TransformControlsDragEndMessage(ui_labels.HANDLE_NODE, owner=owner))


def settle(conn: ViserConnection, target: np.ndarray) -> None:
    """Let the compliant arm, which trails the hand, arrive at ``target`` before "Stop" (as a person waits)."""

    def arrived(m: Mirror) -> bool:
        return bool(np.linalg.norm(m.world_pose(ui_labels.HANDLE_NODE)[1] - target) <= SETTLE_TOLERANCE_M)

    time.sleep(0.1)  # the handle follows the arm again once the drag ended
    try:
        conn.wait_for(arrived, "the arm to reach the last point", SETTLE_MAX_S)
    except ClientTimeoutError:
        pass  # the server judges the demonstration; a far end is its to reject


def continuous(times: np.ndarray, points: np.ndarray, period: float) -> tuple[np.ndarray, np.ndarray]:
    """A hand moves between samples: fill gaps longer than ``period`` linearly, keeping every given sample."""
    steps = np.maximum(1, np.ceil(np.diff(times) / period).astype(int))
    if steps.max() == 1:
        return times, points
    t = np.concatenate(
        [np.linspace(times[k], times[k + 1], n, endpoint=False) for k, n in enumerate(steps)] + [times[-1:]]
    )
    return t, np.stack([np.interp(t, times, points[:, i]) for i in range(3)], axis=-1)


def paced(times: np.ndarray, period: float) -> list[int]:
    """Indices to send: samples at least ``period`` apart (browser throttling), always the first and the last."""
    keep = [0]
    for k in range(1, len(times)):
        if times[k] - times[keep[-1]] >= period - 1e-9 or k == len(times) - 1:  # 1e-9: float-even spacing counts
            keep.append(k)
    return keep
