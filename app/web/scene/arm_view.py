"""The Panda in one client's scene: URDF meshes, the carried object, the drag handle.

All clients share one loaded ``yourdfpy.URDF`` (loading costs ≈ 1.5 s); ``ViserUrdf.update_cfg``
mutates it, so every use goes through one lock (≈ 3–4 ms per pose push).
"""

from __future__ import annotations

import threading
from functools import cache
from typing import TYPE_CHECKING

import numpy as np
import viser
from viser.extras import ViserUrdf

from app import ui_labels
from app.exceptions import AppError
from planner import TOOL, ToolPart

if TYPE_CHECKING:
    import yourdfpy

HANDLE_SCALE = 0.15  # gizmo arrows 15 cm long: easy to grab, small next to the arm
CARRIED_COLOR = (250, 200, 40)
_URDF_LOCK = threading.Lock()
_PUSH_TOLERANCE = 1e-4  # rad: smaller joint changes are not worth a pose push


def carried_object() -> ToolPart:
    """The held object exactly as the planner keeps it off the obstacle and the table
    (``planner.TOOL``'s "object" part): what the participant sees is what is planned for."""
    for part in TOOL.parts:
        if part.name == "object":
            return part
    raise AppError("planner.TOOL has no 'object' part: name the held object's box 'object' in planner/model/tool.py")


def carried_center(tcp: np.ndarray) -> np.ndarray:
    """World position (m) of the held object's box centre for a TCP at ``tcp`` (gripper down)."""
    return np.asarray(tcp, dtype=float) + np.array([0.0, 0.0, carried_object().offset])


@cache
def shared_urdf() -> yourdfpy.URDF:
    """The Panda with visual meshes, loaded once per process."""
    from robot.model import load_panda_urdf

    return load_panda_urdf()


class ArmView:
    """Panda meshes under ``/panda``, the carried object at the TCP, and the ``HANDLE_NODE`` gizmo.

    Example:
        >>> from robot import HOME_Q
        >>> view = ArmView(client, base=np.zeros(3))
        >>> q8 = np.append(HOME_Q, 0.04)   # seven joints and the finger opening (m)
        >>> view.show(q8, np.array([0.307, 0.0, 0.487]), move_handle=True)
        True
        >>> view.show(q8, np.array([0.307, 0.0, 0.487]), move_handle=True)   # unchanged: nothing is sent
        False
    """

    def __init__(self, client: viser.ClientHandle, base: np.ndarray) -> None:
        scene = client.scene
        self.scene = scene
        scene.add_frame("/panda", show_axes=False, position=tuple(base))
        with _URDF_LOCK:
            self._urdf = ViserUrdf(client, shared_urdf(), root_node_name="/panda")
        # The carried object is the planner's own box (gripper down: world-aligned at the TCP).
        hx, hy, hz = (2.0 * float(h) for h in carried_object().half)
        size = (hx, hy, hz)
        self.carried = scene.add_box(
            ui_labels.CARRIED_NODE, color=CARRIED_COLOR, dimensions=size, position=(0.0, 0.0, -1.0)
        )
        self.handle = scene.add_transform_controls(
            ui_labels.HANDLE_NODE,
            scale=HANDLE_SCALE,
            disable_rotations=True,
            depth_test=False,
        )
        self._last_q: np.ndarray | None = None

    def show(self, q: np.ndarray, tcp: np.ndarray, *, move_handle: bool) -> bool:
        """Pose the meshes for ``q`` (8 values) and the object at ``tcp``; False when nothing moved."""
        if self._last_q is not None and np.max(np.abs(q - self._last_q)) < _PUSH_TOLERANCE:
            return False
        with _URDF_LOCK:
            self._urdf.update_cfg(q)
        self._last_q = q.copy()
        self.carried.position = tuple(carried_center(tcp))
        if move_handle:
            self.handle.position = tuple(tcp)
        return True
