"""The shipped Panda files build the same arm and the same browser meshes as example-robot-data 6.0.0 did."""

from __future__ import annotations

import json
import math
from typing import Any

import pytest

from robot.model import panda_spec
from tests.robot.panda_facts import FIXTURE, browser_mesh_facts, file_hashes, mujoco_facts

RECORDED: dict[str, Any] = json.loads(FIXTURE.read_text())


def _assert_same(now: Any, then: Any, where: str = "") -> None:
    """Structural equality; floats equal to 1e-9 relative (the compile is deterministic, the JSON round-trips)."""
    if isinstance(then, dict):
        assert isinstance(now, dict) and now.keys() == then.keys(), where
        for key in then:
            _assert_same(now[key], then[key], f"{where}.{key}")
    elif isinstance(then, list):
        assert isinstance(now, list) and len(now) == len(then), where
        for i, (a, b) in enumerate(zip(now, then, strict=True)):
            _assert_same(a, b, f"{where}[{i}]")
    elif isinstance(then, float):
        assert math.isclose(now, then, rel_tol=1e-9, abs_tol=1e-12), f"{where}: {now} != {then}"
    else:
        assert now == then, f"{where}: {now!r} != {then!r}"


def test_the_shipped_files_are_byte_for_byte_the_recorded_ones():
    assert file_hashes() == RECORDED["files"]
    assert len(RECORDED["files"]) == 20  # panda.urdf, 10 visual .dae, 9 collision .stl


def test_the_mujoco_model_is_the_recorded_one():
    _assert_same(mujoco_facts(panda_spec().compile()), RECORDED["mujoco"], "mujoco")


def test_the_browser_meshes_are_the_recorded_ones():
    _assert_same(browser_mesh_facts(), RECORDED["browser_meshes"], "browser_meshes")


def test_a_changed_model_would_be_caught():
    # the comparison is not vacuous: one perturbed mass or one missing joint fails it
    changed = json.loads(json.dumps(RECORDED["mujoco"]))
    changed["bodies"][3]["mass"] *= 1 + 1e-6
    with pytest.raises(AssertionError, match="mass"):
        _assert_same(changed, RECORDED["mujoco"], "mujoco")
    changed = json.loads(json.dumps(RECORDED["mujoco"]))
    changed["joints"].pop()
    with pytest.raises(AssertionError):
        _assert_same(changed, RECORDED["mujoco"], "mujoco")
