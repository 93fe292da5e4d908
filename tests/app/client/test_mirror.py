"""The mirror's scene model: effective variants and world poses, from viser's own messages."""

from __future__ import annotations

import numpy as np
import pytest
from viser import _messages

from app.client.mirror import Mirror


def _frame(name: str, owner: str = "", virtual: bool = False) -> _messages.FrameMessage:
    msg = _messages.FrameMessage(
        name,
        _messages.FrameProps(
            show_axes=False, axes_length=0.1, axes_radius=0.01, origin_radius=0.02, origin_color=(0, 0, 0), scale=1.0
        ),
    )
    msg.owner, msg.virtual = owner, virtual
    return msg


def _pose(name: str, owner: str, position=None, wxyz=None) -> list[_messages.Message]:
    out = []
    if position is not None:
        out.append(_messages.SetPositionMessage(name, position))
    if wxyz is not None:
        out.append(_messages.SetOrientationMessage(name, wxyz))
    for m in out:
        m.owner = owner
    return out


def test_real_client_variant_beats_shared_and_virtual_ones():
    mirror = Mirror()
    for msg in (_frame("/a", "", virtual=False), _frame("/a", "3", virtual=True)):
        mirror.apply(msg)
    assert mirror.effective_node("/a").owner == ""  # a real shared node beats a virtual client one
    mirror.apply(_frame("/a", "3"))
    assert mirror.effective_node("/a").owner == "3"
    removal = _messages.RemoveSceneNodeMessage("/a")
    removal.owner = "3"
    mirror.apply(removal)
    assert mirror.effective_node("/a").owner == ""


def test_world_pose_composes_parent_poses():
    mirror = Mirror()
    quarter_turn_z = (np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4))
    mirror.apply(_frame("/demo", "1"))
    mirror.apply(_frame("/demo/handle", "1"))
    for msg in _pose("/demo", "1", (1.0, 0.0, 0.0), quarter_turn_z) + _pose("/demo/handle", "1", (0.2, 0.0, 0.0)):
        mirror.apply(msg)
    rotation, position = mirror.world_pose("/demo/handle")
    assert position == pytest.approx([1.0, 0.2, 0.0])  # the parent's turn carries the child's x onto y
    assert rotation @ np.array([1.0, 0.0, 0.0]) == pytest.approx([0.0, 1.0, 0.0])
