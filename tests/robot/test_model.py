"""The Panda model: assets shipped in robot/assets/panda, MuJoCo and yourdfpy agree."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

import robot.model
from robot.exceptions import ModelError
from robot.model import (
    HOME_Q,
    JOINT_NAMES,
    TORQUE_LIMITS,
    load_panda_urdf,
    panda_description_dir,
    panda_spec,
    panda_urdf_path,
    resolve_package_uri,
)
from robot.scene import build_model, build_scene


def test_assets_come_from_the_shipped_folder():
    shipped = Path(robot.model.__file__).parent / "assets" / "panda"
    assert panda_description_dir() == shipped.resolve()
    assert panda_urdf_path() == shipped.resolve() / "urdf" / "panda.urdf" and panda_urdf_path().is_file()
    for name in ("LICENSE", "NOTICE"):
        assert (shipped / name).is_file(), name
    assert "Apache License" in (shipped / "LICENSE").read_text()


def test_a_missing_mesh_names_the_file_and_says_the_install_is_incomplete(tmp_path, monkeypatch):
    # a copy of the folder without one collision mesh
    for path in panda_description_dir().rglob("*"):
        if path.is_file() and path.name != "link3.stl":
            target = tmp_path / path.relative_to(panda_description_dir())
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(path.read_bytes())
    monkeypatch.setattr(robot.model, "ASSET_DIR", tmp_path)
    robot.model._urdf_text_for_mujoco.cache_clear()
    try:
        with pytest.raises(ModelError, match=r"collision/link3\.stl is missing: this prefteach checkout or wheel"):
            panda_spec()
        uri = "package://example-robot-data/robots/panda_description/meshes/collision/link3.stl"
        with pytest.raises(ModelError, match="incomplete"):
            resolve_package_uri(uri)
    finally:
        robot.model._urdf_text_for_mujoco.cache_clear()


def test_a_missing_asset_folder_is_a_model_error(tmp_path, monkeypatch):
    monkeypatch.setattr(robot.model, "ASSET_DIR", tmp_path / "panda")
    with pytest.raises(ModelError, match="panda is missing"):
        panda_urdf_path()


def test_mujoco_model_has_torque_motors_with_panda_limits(scenario1):
    m = build_model(scenario1)
    assert m.opt.timestep == pytest.approx(0.001)
    for i, name in enumerate(JOINT_NAMES):
        act = m.actuator(f"tau{i + 1}")
        assert m.joint(int(act.trnid[0])).name == name
        assert act.ctrlrange.tolist() == [-TORQUE_LIMITS[i], TORQUE_LIMITS[i]]
    assert TORQUE_LIMITS.tolist() == [87, 87, 87, 87, 12, 12, 12]
    arm_dofs = [int(m.joint(n).dofadr[0]) for n in JOINT_NAMES]
    assert np.all(m.dof_armature[arm_dofs] > 0) and np.all(m.dof_damping[arm_dofs] > 0)
    assert m.neq == 1  # the URDF's finger <mimic>, not duplicated
    for body in ("panda_link8", "panda_hand", "panda_hand_tcp"):
        assert m.body(body).id > 0


def test_forward_kinematics_agree_between_mujoco_and_yourdfpy(scenario1):
    scene = build_scene(scenario1)
    m, d = scene.model, mujoco.MjData(scene.model)
    urdf = load_panda_urdf(load_meshes=False)
    rng = np.random.default_rng(3)
    joint_ids = [m.joint(n).id for n in JOINT_NAMES]
    low, high = m.jnt_range[joint_ids, 0], m.jnt_range[joint_ids, 1]
    for q in [np.array(HOME_Q)] + [rng.uniform(low, high) for _ in range(5)]:
        d.qpos[scene.arm_qpos] = q
        d.qpos[scene.finger_qpos] = 0.02
        mujoco.mj_kinematics(m, d)
        urdf.update_cfg(np.append(q, 0.02))
        for link in ("panda_link4", "panda_link7", "panda_hand", "panda_hand_tcp", "panda_leftfinger"):
            pose = urdf.get_transform(link, "panda_link0")
            assert np.linalg.norm(pose[:3, 3] - d.xpos[m.body(link).id]) < 1e-3, link
            assert np.allclose(pose[:3, :3], d.xmat[m.body(link).id].reshape(3, 3), atol=1e-3), link


def test_yourdfpy_loads_every_visual_mesh():
    urdf = load_panda_urdf()
    # every link with a visual mesh in the URDF contributes geometry (a guessing handler loads none)
    visual_links = [link.name for link in urdf.robot.links if link.visuals]
    assert len(visual_links) == 11
    assert len(urdf.scene.geometry) >= len(visual_links)
