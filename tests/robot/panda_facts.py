"""The built Panda's facts (MuJoCo bodies, joints, geoms, meshes; the browser's visual meshes) as plain JSON.

``tests/robot/panda_model_facts.json`` holds them as they were when the Panda's files came from the
``example-robot-data`` 6.0.0 package; the shipped copy in ``robot/assets/panda`` must build the same arm.
Rewrite the fixture only for a deliberate change of the model::

    PYTHONPATH=. python -m tests.robot.panda_facts > tests/robot/panda_model_facts.json
"""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from robot.model import load_panda_urdf, panda_spec, panda_urdf_path, resolve_package_uri

FIXTURE = Path(__file__).with_name("panda_model_facts.json")


def _floats(values: Any) -> list[float]:
    return [float(v) for v in np.asarray(values).ravel()]


def mujoco_facts(model: mujoco.MjModel) -> dict[str, Any]:
    """Names, masses, inertias, poses, joint ranges, geoms and mesh sizes of a compiled model."""
    bodies = [
        {
            "name": model.body(i).name,
            "mass": float(model.body_mass[i]),
            "inertia": _floats(model.body_inertia[i]),
            "pos": _floats(model.body_pos[i]),
            "quat": _floats(model.body_quat[i]),
        }
        for i in range(model.nbody)
    ]
    joints = [
        {
            "name": model.joint(i).name,
            "type": int(model.jnt_type[i]),
            "range": _floats(model.jnt_range[i]),
            "axis": _floats(model.jnt_axis[i]),
        }
        for i in range(model.njnt)
    ]
    geoms = [
        {
            "body": model.body(int(model.geom_bodyid[i])).name,
            "type": int(model.geom_type[i]),
            "mesh": model.mesh(int(model.geom_dataid[i])).name if model.geom_dataid[i] >= 0 else None,
            "contype": int(model.geom_contype[i]),
            "size": _floats(model.geom_size[i]),
        }
        for i in range(model.ngeom)
    ]
    meshes = [
        {"name": model.mesh(i).name, "nvert": int(model.mesh_vertnum[i]), "nface": int(model.mesh_facenum[i])}
        for i in range(model.nmesh)
    ]
    return {"nq": model.nq, "nv": model.nv, "nu": model.nu, "bodies": bodies, "joints": joints,
            "geoms": geoms, "meshes": meshes}  # fmt: skip


def browser_mesh_facts() -> list[dict[str, Any]]:
    """The visual meshes yourdfpy hands ViserUrdf: name, vertex and face counts, bounds (m)."""
    scene = load_panda_urdf().scene
    return [
        {
            "name": name,
            "nvert": len(mesh.vertices),
            "nface": len(mesh.faces),
            "bounds": _floats(mesh.bounds),
        }
        for name, mesh in sorted(scene.geometry.items())
    ]


def file_hashes() -> dict[str, str]:
    """SHA-256 of ``panda.urdf`` and of every mesh it references, keyed by the URDF's own file name."""
    urdf = panda_urdf_path()
    names = sorted(set(re.findall(r'filename="([^"]+)"', urdf.read_text())))
    hashes = {"panda.urdf": hashlib.sha256(urdf.read_bytes()).hexdigest()}
    for name in names:
        hashes[name] = hashlib.sha256(Path(resolve_package_uri(name)).read_bytes()).hexdigest()
    return hashes


def facts() -> dict[str, Any]:
    """Everything the fixture records: the files' hashes, the arm's MuJoCo model and the browser's meshes."""
    return {
        "files": file_hashes(),
        "mujoco": mujoco_facts(panda_spec().compile()),
        "browser_meshes": browser_mesh_facts(),
    }


if __name__ == "__main__":
    print(json.dumps(facts(), indent=1))
