"""The client's model of what a browser would show: GUI elements, modals, notifications, scene nodes.

Built only from the server's messages (viser's own message classes), so it holds exactly what a
browser tab holds. GUI elements are found by *label*, never by uuid, so the client survives
layout changes; scene nodes are keyed by ``(name, owner)`` because viser keeps one variant per
scope (``""`` shared scene, ``str(client_id)`` per-client) and shows the effective one:
real client > real shared > virtual client > virtual shared.

Example:
    >>> mirror = Mirror()
    >>> mirror.apply(_messages.GuiModalMessage(order=0.0, uuid="m1", title="Questionnaire"))
    >>> mirror.modals
    {'m1': 'Questionnaire'}
"""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation
from viser import _messages

from app.client.elements import GuiElement, SceneNode, TextLog
from app.client.exceptions import ElementNotFoundError
from app.ui_labels import DASHBOARD_STATE, DASHBOARD_STATUS, SESSION_STATE, STATUS


class Mirror:
    """Applies server messages in arrival order; not thread-safe by itself (the connection locks).

    Example (``viser_server``: a plain viser server, seen through a connection's mirror):
        >>> from app.client.connection import ViserConnection
        >>> with ViserConnection(f"http://127.0.0.1:{viser_server.get_port()}") as conn:
        ...     ring = viser_server.gui.add_button("Ring", disabled=True)
        ...     _ = conn.wait_for(lambda m: m.has("Ring", "Button"), "the button")
        ...     ring.disabled = False   # an update of the element the mirror finds by its label
        ...     enabled = conn.wait_for(lambda m: not m.find("Ring").disabled, "the button to be enabled")
        ...     ring.remove()
        ...     enabled, conn.wait_for(lambda m: not m.has("Ring"), "the button to go")
        (True, True)
    """

    def __init__(self) -> None:
        self.gui: dict[str, GuiElement] = {}
        self.modals: dict[str, str] = {}  # uuid -> title, in opening order
        self.notifications: dict[str, dict[str, Any]] = {}
        self.nodes: dict[tuple[str, str], SceneNode] = {}
        self.status = TextLog()
        self.notes: list[tuple[int, str]] = []  # (element seq, text) a modal page's markdown changed to
        self.state: dict[str, Any] | None = None  # parsed "Session state"
        self.state_seq = 0
        self.dashboard: dict[str, Any] | None = None  # parsed "Dashboard state" (experimenter tab only)
        self.dashboard_status = TextLog()  # every "Last dashboard action" text
        self.replay_done = False
        self.camera: dict[str, np.ndarray] = {}  # "position", "look_at": where the server last aimed it
        self.created = 0  # GUI elements created so far (the next one gets seq created + 1)

    # -- applying messages -------------------------------------------------------------------
    def apply(self, message: _messages.Message) -> None:
        """Update the model with one server message (unknown kinds are ignored, as a browser would)."""
        handler = _HANDLERS.get(type(message))
        if handler is not None:
            handler(self, message)
        elif isinstance(message, _messages._CreateGuiComponentMessage):
            self._add_gui(message)
        elif isinstance(message, _messages._CreateSceneNodeMessage):
            self._add_node(message)

    def _add_gui(self, message: Any) -> None:
        kind = type(message).__name__.removeprefix("Gui").removesuffix("Message")
        props = dict(message.props) if isinstance(message.props, dict) else dict(vars(message.props))
        self.created += 1
        element = GuiElement(
            message.uuid,
            kind,
            getattr(message, "container_uuid", ""),
            props,
            getattr(message, "value", None),
            self.created,
        )
        self.gui[message.uuid] = element
        self._track_text(element)

    def _update_gui(self, message: _messages.GuiUpdateMessage) -> None:
        element = self.gui.get(message.uuid)
        if element is None:
            return
        for key, value in message.updates.items():
            if key == "value":
                element.value = value
            else:
                element.props[key] = value
        if "value" in message.updates:
            self._track_text(element)
        # a page's markdown change may be a message to the participant (e.g. why Next was refused);
        # viser also fills every new markdown by an update, so readers compare the element's seq
        if element.kind == "Markdown" and message.updates.get("_markdown") and self._root(element) in self.modals:
            self.notes.append((element.seq, str(message.updates["_markdown"])))

    def _track_text(self, element: GuiElement) -> None:
        if element.kind != "Text":
            return
        if element.label in (STATUS, DASHBOARD_STATUS):
            if element.value:  # the app blanks a status before repeating it: the blank is no answer
                (self.status if element.label == STATUS else self.dashboard_status).values.append(str(element.value))
        elif element.label in (SESSION_STATE, DASHBOARD_STATE):
            try:
                doc = json.loads(element.value) if element.value else None
            except json.JSONDecodeError:
                return  # a half-built state text is not a state; keep the last good one
            if element.label == DASHBOARD_STATE:
                self.dashboard = doc
                return
            self.state = doc
            self.state_seq += 1

    def _add_node(self, message: Any) -> None:
        props = message.props if isinstance(message.props, dict) else vars(message.props)
        kind = type(message).__name__.removesuffix("Message")
        self.nodes[(message.name, message.owner)] = SceneNode(
            message.name, message.owner, kind, dict(props), message.virtual
        )

    def _node(self, message: Any) -> SceneNode | None:
        return self.nodes.get((message.name, message.owner))

    def _set_position(self, message: _messages.SetPositionMessage) -> None:
        if (node := self._node(message)) is not None:
            x, y, z = (float(v) for v in message.position)
            node.position = (x, y, z)

    def _set_orientation(self, message: _messages.SetOrientationMessage) -> None:
        if (node := self._node(message)) is not None:
            w, x, y, z = (float(v) for v in message.wxyz)
            node.wxyz = (w, x, y, z)

    def _set_visibility(self, message: _messages.SetSceneNodeVisibilityMessage) -> None:
        if (node := self._node(message)) is not None:
            node.visible = bool(message.visible)

    def _update_node(self, message: _messages.SceneNodeUpdateMessage) -> None:
        if (node := self._node(message)) is not None:
            node.props.update(message.updates)

    def _remove_node(self, message: _messages.RemoveSceneNodeMessage) -> None:
        self.nodes.pop((message.name, message.owner), None)

    def _remove_gui(self, message: _messages.GuiRemoveMessage) -> None:
        self.gui.pop(message.uuid, None)

    def _reset_gui(self, message: _messages.ResetGuiMessage) -> None:
        self.gui.clear()

    def _open_modal(self, message: _messages.GuiModalMessage) -> None:
        self.modals[message.uuid] = message.title

    def _close_modal(self, message: _messages.GuiCloseModalMessage) -> None:
        self.modals.pop(message.uuid, None)

    def _show_notification(self, message: Any) -> None:
        self.notifications[message.uuid] = (
            dict(message.props) if isinstance(message.props, dict) else dict(vars(message.props))
        )

    def _remove_notification(self, message: _messages.RemoveNotificationMessage) -> None:
        self.notifications.pop(message.uuid, None)

    def _set_camera(self, message: Any) -> None:
        key = "position" if isinstance(message, _messages.SetCameraPositionMessage) else "look_at"
        self.camera[key] = np.array(getattr(message, key), dtype=float)

    def _replay_done(self, message: _messages.ReplayDoneMessage) -> None:
        self.replay_done = True

    # -- queries -----------------------------------------------------------------------------
    def candidates(self, label: str | Callable[[str], bool], kind: str | None = None) -> list[GuiElement]:
        """Elements with this label (or whose label passes ``label(text)``) a participant sees now, best first.

        Best = inside the most recently opened modal (a modal covers the page), then visible
        along its whole container chain, then newest.
        """
        matches = label if callable(label) else label.__eq__
        found = [
            e
            for e in self.gui.values()
            if e.label is not None and matches(e.label) and (kind is None or e.kind == kind)
        ]
        top_modal = next(reversed(self.modals), None)
        if top_modal is not None:
            in_modal = [e for e in found if self._root(e) == top_modal]
            found = in_modal or [e for e in found if self._root(e) not in self.modals]
        found = [e for e in found if self.shown(e)]
        return sorted(found, key=lambda e: -e.seq)

    def find(self, label: str | Callable[[str], bool], kind: str | None = None) -> GuiElement:
        """The element a participant would use for ``label``; raises if none is shown."""
        found = self.candidates(label, kind)
        if not found:
            shown = sorted({e.label for e in self.gui.values() if e.label and self.shown(e)})
            raise ElementNotFoundError(label if isinstance(label, str) else getattr(label, "__doc__", "?"), kind, shown)
        return found[0]

    def has(self, label: str | Callable[[str], bool], kind: str | None = None) -> bool:
        return bool(self.candidates(label, kind))

    def effective_node(self, name: str) -> SceneNode | None:
        """The variant a browser renders: real client > real shared > virtual client > virtual shared."""
        variants = [n for (node_name, _), n in self.nodes.items() if node_name == name]
        if not variants:
            return None
        return min(variants, key=lambda n: (n.virtual, n.owner == ""))

    def world_pose(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """(R, p) of node ``name`` in the world: its pose composed with every ancestor's."""
        rotation, position = np.eye(3), np.zeros(3)
        parts = [p for p in name.split("/") if p]
        for depth in range(len(parts), 0, -1):
            node = self.effective_node("/" + "/".join(parts[:depth]))
            if node is None:
                continue
            r = _rotation(node.wxyz)
            rotation, position = r @ rotation, r @ position + np.asarray(node.position)
        return rotation, position

    def _root(self, element: GuiElement) -> str:
        """The top-level container (a modal uuid, a panel, or "root")."""
        seen = set()
        while element.container_uuid in self.gui and element.container_uuid not in seen:
            seen.add(element.container_uuid)
            element = self.gui[element.container_uuid]
        return element.container_uuid

    def news_since(self, marks: tuple[int, int, int]) -> list[str]:
        """Status texts and page notes that arrived after ``marks`` (from :meth:`marks`), in order
        (notes only from elements that already existed then: a new page's own text is no news)."""
        status, notes, created = marks
        return self.status.values[status:] + [text for seq, text in self.notes[notes:] if seq <= created]

    def marks(self) -> tuple[int, int, int]:
        """Where the status log, the notes and the element count stand now."""
        return (self.status.seq, len(self.notes), self.created)

    def in_top_modal(self, element: GuiElement) -> bool:
        """True when ``element`` sits in the most recently opened modal."""
        return bool(self.modals) and self._root(element) == next(reversed(self.modals))

    def busy(self) -> bool:
        """The app is working: a progress bar is shown, or the status ends with an ellipsis."""
        if any(e.kind == "ProgressBar" and self.shown(e) for e in self.gui.values()):
            return True
        latest = (self.status.latest or "").rstrip()
        return latest.endswith("...") or latest.endswith("…")

    def shown(self, element: GuiElement) -> bool:
        """Visible itself and along its whole container chain."""
        seen = set()
        while True:
            if not element.visible:
                return False
            parent = self.gui.get(element.container_uuid)
            if parent is None or parent.uuid in seen:
                return True
            seen.add(parent.uuid)
            element = parent


def _rotation(wxyz: tuple[float, float, float, float]) -> np.ndarray:
    w, x, y, z = wxyz
    return Rotation.from_quat([x, y, z, w]).as_matrix()  # scipy takes the scalar last; normalises


_HANDLERS = {
    _messages.GuiUpdateMessage: Mirror._update_gui,
    _messages.SetCameraPositionMessage: Mirror._set_camera,
    _messages.SetCameraLookAtMessage: Mirror._set_camera,
    _messages.GuiRemoveMessage: Mirror._remove_gui,
    _messages.ResetGuiMessage: Mirror._reset_gui,
    _messages.GuiModalMessage: Mirror._open_modal,
    _messages.GuiCloseModalMessage: Mirror._close_modal,
    _messages.NotificationShowMessage: Mirror._show_notification,
    _messages.NotificationUpdateMessage: Mirror._show_notification,
    _messages.RemoveNotificationMessage: Mirror._remove_notification,
    _messages.SetPositionMessage: Mirror._set_position,
    _messages.SetOrientationMessage: Mirror._set_orientation,
    _messages.SetSceneNodeVisibilityMessage: Mirror._set_visibility,
    _messages.SceneNodeUpdateMessage: Mirror._update_node,
    _messages.RemoveSceneNodeMessage: Mirror._remove_node,
    _messages.ReplayDoneMessage: Mirror._replay_done,
}
