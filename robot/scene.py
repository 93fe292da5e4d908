"""The simulated world of one task context: table, obstacle sphere, start/goal markers, the Panda.

Collision filtering (MuJoCo: two geoms collide if ``contype₁ & conaffinity₂ or contype₂ & conaffinity₁``):
moving robot links have contype 1, the table and the obstacle have conaffinity 1, so the arm touches
the world but the world does not touch itself; the robot base (``panda_link0``) sits on the table and
is excluded. Robot links also carry bit 2 in both fields for self-contact, minus the pairs that
touch by construction (adjacent links, and those in contact at the home posture).

A context edit (dragged obstacle, new start) changes the compiled model's numbers in place
(:func:`apply_context`) instead of recompiling: positions and sizes of existing geoms and sites.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from planner import Context
from planner.arrays import BoolArray, IntArray
from robot.model import FINGER_OPENING_M, HOME_Q, JOINT_NAMES, TCP_SITE, panda_spec

TABLE_HALF_SIZE = np.array([0.8, 1.0, 0.02])  # m: x from -0.5 to 1.1, y ±1.0 around the base
TABLE_CENTER_X = 0.3
MARKER_RADIUS = 0.015
_ROBOT_BIT, _SELF_BIT = 1, 2


@dataclass(frozen=True)
class Scene:
    """A compiled MuJoCo model of the Panda in one context, with the ids the controller needs.

    Example:
        >>> from planner import load_scenario
        >>> scene = build_scene(load_scenario("scenario-1"))
        >>> float(scene.model.geom_size[scene.obstacle_geom][0])   # the obstacle's radius (m)
        0.12
    """

    model: mujoco.MjModel
    tcp_site: int
    table_geom: int
    obstacle_geom: int
    start_site: int
    goal_site: int
    base_body: int
    mocap: dict[str, int]  # "table" / "obstacle" / "start" / "goal" -> mocap index
    arm_qpos: IntArray  # qpos addresses of the 7 arm joints
    arm_dof: IntArray  # dof addresses of the 7 arm joints
    finger_qpos: int
    robot_geoms: BoolArray  # per geom: belongs to a robot link

    def classify(self, geom: int) -> str | None:
        """``"table"``, ``"obstacle"``, ``"robot"`` or None for a geom id."""
        if geom == self.table_geom:
            return "table"
        if geom == self.obstacle_geom:
            return "obstacle"
        return "robot" if self.robot_geoms[geom] else None


def build_scene(context: Context) -> Scene:
    """Compile the Panda with table, obstacle and markers placed for ``context``."""
    spec = panda_spec()
    spec.option.gravity = [0.0, 0.0, -9.81]
    world = spec.worldbody
    # Each world object sits on its own mocap body: MuJoCo bakes the poses of geoms attached to the
    # world body at compile time, while mocap poses can move at run time (a dragged obstacle).
    table = _mocap(world, "table_body").add_geom()
    table.name = "table"
    table.type = mujoco.mjtGeom.mjGEOM_BOX
    table.size = TABLE_HALF_SIZE
    table.rgba = [0.55, 0.45, 0.35, 1.0]
    obstacle = _mocap(world, "obstacle_body").add_geom()
    obstacle.name = "obstacle"
    obstacle.type = mujoco.mjtGeom.mjGEOM_SPHERE
    obstacle.size = [0.1, 0.0, 0.0]
    obstacle.rgba = [0.8, 0.2, 0.15, 1.0]
    for geom in (table, obstacle):
        geom.contype, geom.conaffinity = 0, _ROBOT_BIT
    for name, rgba in (("start_marker", [0.1, 0.8, 0.2, 0.6]), ("goal_marker", [0.1, 0.3, 0.9, 0.6])):
        site = _mocap(world, name + "_body").add_site()
        site.name = name
        site.type = mujoco.mjtGeom.mjGEOM_SPHERE
        site.size = [MARKER_RADIUS, 0.0, 0.0]
        site.rgba = rgba
    base = next(b for b in spec.bodies if b.name == "panda_link0")
    base.pos = context.robot_base  # the base is static: its pose is fixed at compile time
    for body in spec.bodies:
        for geom in body.geoms:
            if body.name.startswith("panda_"):
                geom.contype = 0 if body.name == "panda_link0" else _ROBOT_BIT | _SELF_BIT
                geom.conaffinity = _SELF_BIT
    scene = _index(spec.compile())
    _exclude_resting_self_contacts(spec, scene)
    scene = _index(spec.compile())
    apply_context(scene, context)
    return scene


def build_model(context: Context) -> mujoco.MjModel:
    """The compiled MuJoCo model of the Panda in ``context``'s world (:func:`build_scene` without the ids)."""
    return build_scene(context).model


def _mocap(world: mujoco.MjsBody, name: str) -> mujoco.MjsBody:
    body = world.add_body()
    body.name = name
    body.mocap = True
    return body


def _index(model: mujoco.MjModel) -> Scene:
    robot = np.zeros(model.ngeom, dtype=bool)
    for g in range(model.ngeom):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, model.geom_bodyid[g]) or ""
        robot[g] = name.startswith("panda_")
    joints = [model.joint(n) for n in JOINT_NAMES]
    return Scene(
        model=model,
        tcp_site=model.site(TCP_SITE).id,
        table_geom=model.geom("table").id,
        obstacle_geom=model.geom("obstacle").id,
        start_site=model.site("start_marker").id,
        goal_site=model.site("goal_marker").id,
        base_body=model.body("panda_link0").id,
        mocap={
            key: int(model.body_mocapid[model.body(f"{name}_body").id])
            for key, name in (
                ("table", "table"),
                ("obstacle", "obstacle"),
                ("start", "start_marker"),
                ("goal", "goal_marker"),
            )
        },
        arm_qpos=np.array([int(j.qposadr[0]) for j in joints]),
        arm_dof=np.array([int(j.dofadr[0]) for j in joints]),
        finger_qpos=int(model.joint("panda_finger_joint1").qposadr[0]),
        robot_geoms=robot,
    )


def _exclude_resting_self_contacts(spec: mujoco.MjSpec, scene: Scene) -> None:
    # Links whose collision meshes overlap by construction (e.g. link6-link8, hand-fingers) would
    # report "self" contact forever: exclude every body pair touching at the home posture.
    model = scene.model
    data = mujoco.MjData(model)
    data.qpos[scene.arm_qpos] = HOME_Q
    data.qpos[scene.finger_qpos] = FINGER_OPENING_M
    mujoco.mj_forward(model, data)
    pairs = set()
    for c in data.contact[: data.ncon]:
        b1, b2 = sorted((int(model.geom_bodyid[c.geom1]), int(model.geom_bodyid[c.geom2])))
        if scene.robot_geoms[c.geom1] and scene.robot_geoms[c.geom2]:
            pairs.add((b1, b2))
    for b1, b2 in sorted(pairs):
        exclude = spec.add_exclude()
        exclude.bodyname1 = model.body(b1).name
        exclude.bodyname2 = model.body(b2).name


def set_obstacle_solid(scene: Scene, solid: bool) -> None:
    """Let the arm collide with the obstacle (the default) or pass through it."""
    scene.model.geom_conaffinity[scene.obstacle_geom] = _ROBOT_BIT if solid else 0


def apply_context(scene: Scene, context: Context, data: mujoco.MjData | None = None) -> None:
    """Move table, obstacle and markers to ``context`` in place (no recompilation).

    Writes the model's mocap defaults (used by ``mj_resetData``) and, if given, ``data.mocap_pos``.
    The robot base cannot move in place: :class:`robot.PandaSim` rebuilds the scene for that.
    """
    m = scene.model
    base = context.robot_base
    h = context.table_height
    r = context.obstacle_radius
    m.geom_size[scene.obstacle_geom] = [r, 0.0, 0.0]
    m.geom_rbound[scene.obstacle_geom] = r  # broad phase uses the bounding radius and box
    m.geom_aabb[scene.obstacle_geom] = [0.0, 0.0, 0.0, r, r, r]
    positions = {
        "table": [base[0] + TABLE_CENTER_X, base[1], h - TABLE_HALF_SIZE[2]],
        "obstacle": context.obstacle_center,
        "start": context.start,
        "goal": context.goal,
    }
    for key, pos in positions.items():
        index = scene.mocap[key]
        m.body_pos[np.flatnonzero(m.body_mocapid == index)[0]] = pos
        if data is not None:
            data.mocap_pos[index] = pos
