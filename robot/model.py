"""The Franka Panda shipped in ``robot/assets/panda``: asset paths, the yourdfpy URDF and the MuJoCo arm.

The same URDF feeds both the browser (yourdfpy → ``viser.extras.ViserUrdf``) and the simulator
(``mujoco.MjSpec``), so both show the same kinematics. MuJoCo ignores URDF effort limits, so the
arm gets 7 torque motors with the Panda's limits, plus armature and joint damping/friction (a
frictionless arm in gravity compensation would coast on forever after a push).

Example:
    >>> spec = panda_spec()                     # an MjSpec without scene; see robot.scene for the world
    >>> spec.compile().nu                       # 7 torque motors and the finger servo
    8
    >>> urdf = load_panda_urdf()                # yourdfpy.URDF with meshes, for ViserUrdf
    >>> urdf.update_cfg(list(HOME_Q) + [FINGER_OPENING_M])
    >>> len(urdf.actuated_joint_names)          # the 7 arm joints and finger 1 (finger 2 mimics it)
    8
"""

from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from robot.exceptions import ModelError

if TYPE_CHECKING:
    import yourdfpy

JOINT_NAMES: tuple[str, ...] = tuple(f"panda_joint{i}" for i in range(1, 8))
FINGER_JOINT = "panda_finger_joint1"
TCP_BODY = "panda_hand_tcp"
TCP_SITE = "tcp"
# Home posture: TCP at (0.307, 0, 0.487), gripper pointing down, fingers opening along world y.
HOME_Q = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
HOME_Q.setflags(write=False)
# Franka Panda datasheet torque limits (Nm): joints 1-4 and 5-7.
TORQUE_LIMITS = np.array([87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0])
TORQUE_LIMITS.setflags(write=False)
# Each finger 20 mm from the centre: the hand holds a 4 cm object (the carried item is not simulated).
FINGER_OPENING_M = 0.02
# Armature (rotor inertia reflected through the gearbox, kg m²) of the same order as the real Panda's.
ARMATURE = 0.1
# Joint viscous damping (Nm s/rad) and dry friction (Nm): a released, pushed arm settles in < 2 s
# while a hand needs < 1 N at the TCP to start it moving.
JOINT_DAMPING = 1.0
JOINT_FRICTION = 0.05
TIMESTEP_S = 0.001  # 1 kHz physics, like the real arm's control loop
# The gripper's collision envelope around the TCP (gripper down, fingers along world y), measured
# from the collision meshes: (name, z_low, z_high above the TCP, half extent in x, half extent in y), m.
# A planner that keeps only the TCP point off the obstacle can still graze it with the hand.
GRIPPER_ENVELOPE: tuple[tuple[str, float, float, float, float], ...] = (
    ("fingers", -0.010, 0.045, 0.011, 0.046),
    ("hand", 0.037, 0.129, 0.032, 0.104),
    ("wrist", 0.104, 0.158, 0.044, 0.088),
)

# The shipped copy of example-robot-data's panda_description (see its NOTICE); the URDF is unmodified, so
# its meshes keep their package:// names and are mapped here.
ASSET_DIR = Path(__file__).resolve().parent / "assets" / "panda"
_PACKAGE_PREFIX = "package://example-robot-data/robots/panda_description/"
_MESH_REFERENCE = re.compile(r'filename="([^"]+)"')


def _missing(path: Path) -> ModelError:
    return ModelError(
        f"the Panda's file {path} is missing: this prefteach checkout or wheel is incomplete; "
        "restore robot/assets/panda (git checkout -- robot/assets) or reinstall prefteach"
    )


def _asset(relative: str) -> Path:
    """The shipped file ``robot/assets/panda/<relative>``, or a ModelError naming it."""
    path = ASSET_DIR / relative
    if not path.is_file():
        raise _missing(path)
    return path


def panda_description_dir() -> Path:
    """The shipped Panda folder ``robot/assets/panda`` (urdf/, meshes/visual/*.dae, meshes/collision/*.stl)."""
    if not ASSET_DIR.is_dir():
        raise _missing(ASSET_DIR)
    return ASSET_DIR


def panda_urdf_path() -> Path:
    """Path of ``panda.urdf`` (meshes referenced as ``package://example-robot-data/robots/panda_description/...``)."""
    panda_description_dir()
    return _asset("urdf/panda.urdf")


def resolve_package_uri(fname: str) -> str:
    """Map ``package://example-robot-data/robots/panda_description/<rest>`` to the shipped file; others pass unchanged.

    Example:
        >>> uri = "package://example-robot-data/robots/panda_description/meshes/visual/hand.dae"
        >>> resolve_package_uri(uri) == str(ASSET_DIR / "meshes/visual/hand.dae")
        True
    """
    if fname.startswith(_PACKAGE_PREFIX):  # parameter name fixed by yourdfpy (it calls fname=...)
        return str(_asset(fname[len(_PACKAGE_PREFIX) :]))
    return fname


def load_panda_urdf(load_meshes: bool = True) -> yourdfpy.URDF:  # import kept local: trimesh is slow to import
    """The Panda as a ``yourdfpy.URDF`` with visual meshes, for ``viser.extras.ViserUrdf``.

    Each call returns a fresh object (ViserUrdf mutates its URDF; do kinematics on your own copy).
    """
    import yourdfpy

    return yourdfpy.URDF.load(
        str(panda_urdf_path()),
        filename_handler=resolve_package_uri,
        load_meshes=load_meshes,
        build_scene_graph=True,
    )


@lru_cache(maxsize=1)
def _urdf_text_for_mujoco() -> str:
    # strippath is off for URDF import here, so meshdir alone does not help: rewrite each path.
    return _MESH_REFERENCE.sub(lambda m: f'filename="{resolve_package_uri(m.group(1))}"', panda_urdf_path().read_text())


def panda_spec() -> mujoco.MjSpec:
    """A fresh MjSpec of the arm: 1 kHz implicit-fast physics, torque motors, finger position servo, TCP site."""
    spec = mujoco.MjSpec.from_string(_urdf_text_for_mujoco())
    spec.compiler.fusestatic = False  # keep panda_link8 / panda_hand / panda_hand_tcp as named bodies
    spec.option.timestep = TIMESTEP_S
    # implicit-fast integrates joint damping implicitly: stable with stiff impedance at 1 ms
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    joints = {j.name: j for j in spec.joints}
    for i, name in enumerate(JOINT_NAMES):
        joint = joints[name]
        joint.armature = ARMATURE
        joint.damping = [JOINT_DAMPING, 0.0, 0.0]
        joint.frictionloss = JOINT_FRICTION
        motor = spec.add_actuator()
        motor.name = f"tau{i + 1}"
        motor.target = name
        motor.trntype = mujoco.mjtTrn.mjTRN_JOINT
        motor.ctrllimited = True
        motor.ctrlrange = [-TORQUE_LIMITS[i], TORQUE_LIMITS[i]]
    # The URDF's <mimic> already became a joint equality: one servo on finger 1 moves both.
    finger = spec.add_actuator()
    finger.name = "finger"
    finger.target = FINGER_JOINT
    finger.trntype = mujoco.mjtTrn.mjTRN_JOINT
    finger.set_to_position(kp=100.0, kv=1.0)
    finger.ctrllimited = True
    finger.ctrlrange = [0.0, 0.04]
    tcp = next(b for b in spec.bodies if b.name == TCP_BODY)
    site = tcp.add_site()
    site.name = TCP_SITE
    site.size = [0.005, 0.005, 0.005]
    site.rgba = [1.0, 0.6, 0.0, 1.0]
    return spec
