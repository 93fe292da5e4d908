"""What the page holds, as the client mirrors it: GUI elements, scene nodes, and text logs.

Example:
    >>> status = GuiElement("s1", "Markdown", "root", {"label": "Status"}, value="Ready.")
    >>> status.label, status.value
    ('Status', 'Ready.')
"""

from __future__ import annotations

import dataclasses
from typing import Any

_IDENTITY_WXYZ = (1.0, 0.0, 0.0, 0.0)


@dataclasses.dataclass
class GuiElement:
    """One GUI input or container: ``kind`` is viser's class name without ``Gui``/``Message``.

    Example (``props`` as viser sent them; one it never sent takes viser's default):
        >>> plan = GuiElement("b1", "Button", "root", {"label": "Plan", "disabled": True}, value=False)
        >>> plan.label, plan.visible, plan.disabled
        ('Plan', True, True)
    """

    uuid: str
    kind: str
    container_uuid: str
    props: dict[str, Any]
    value: Any = None
    seq: int = 0  # creation order: among equal labels the newest wins

    @property
    def label(self) -> str | None:
        return self.props.get("label")

    @property
    def visible(self) -> bool:
        return bool(self.props.get("visible", True))

    @property
    def disabled(self) -> bool:
        return bool(self.props.get("disabled", False))


@dataclasses.dataclass
class SceneNode:
    """One scope's variant of a scene node; pose is ``T_parent_local`` (wxyz quaternion, metres).

    ``owner`` is ``""`` (shared scene) or a client id; ``T_world_node = T_world_parent · T_parent_node``.

    Example (a hand 0.2 m along an arm at x = 1 m that is turned a quarter turn about z):
        >>> from app.client.mirror import Mirror
        >>> mirror, turn_z = Mirror(), (0.5**0.5, 0.0, 0.0, 0.5**0.5)
        >>> mirror.nodes[("/arm", "")] = SceneNode("/arm", "", "Frame", {}, position=(1.0, 0.0, 0.0), wxyz=turn_z)
        >>> mirror.nodes[("/arm/hand", "")] = SceneNode("/arm/hand", "", "Frame", {}, position=(0.2, 0.0, 0.0))
        >>> mirror.world_pose("/arm/hand")[1].round(3).tolist()   # the arm's turn carries the hand's x onto y
        [1.0, 0.2, 0.0]
    """

    name: str
    owner: str
    kind: str
    props: dict[str, Any]
    virtual: bool = False
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    wxyz: tuple[float, float, float, float] = _IDENTITY_WXYZ
    visible: bool = True


@dataclasses.dataclass
class TextLog:
    """Every value a text element took, in order; ``seq`` counts changes so waiters notice repeats.

    Example:
        >>> status = TextLog(["Scene switched to scenario-2."])
        >>> status.values.append("Scene switched to scenario-2.")   # the same answer again
        >>> status.latest, status.seq   # the text alone would hide the second answer
        ('Scene switched to scenario-2.', 2)
    """

    values: list[str] = dataclasses.field(default_factory=list)

    @property
    def seq(self) -> int:
        return len(self.values)

    @property
    def latest(self) -> str | None:
        return self.values[-1] if self.values else None
