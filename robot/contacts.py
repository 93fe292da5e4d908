"""Contact episodes between the arm and the world (obstacle, table) or itself, from MuJoCo contacts.

An *episode* is a run of steps with at least one penetrating contact of one kind, gaps shorter than
:data:`EPISODE_GAP_S` included (a grazing hand bounces in and out of contact every few ms); it is
reported once, at the time it began, with its deepest penetration and the arm's links that touched
(e.g. ``panda_link5``, the forearm: the planner keeps the gripper clear, not the whole arm). A
strong "stay close to the obstacle" preference can plan a brief graze: the episode list is what
tells the user.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco

from robot.scene import Scene

KINDS = ("obstacle", "table", "self")
EPISODE_GAP_S = 0.05


@dataclass
class ContactEvent:
    """One contact episode: with what, when it started (s), deepest penetration (m), the arm's links.

    Example:
        >>> ContactEvent("table", 0.5, 0.0021, links={"panda_rightfinger", "panda_leftfinger"}).to_dict()
        {'with': 'table', 't': 0.5, 'depth_m': 0.0021, 'links': ['panda_leftfinger', 'panda_rightfinger']}
    """

    kind: str
    t: float
    depth_m: float
    last_t: float = 0.0  # when it was last in contact (s)
    links: set[str] = field(default_factory=set)  # robot bodies that touched, e.g. {"panda_link5"}

    def to_dict(self) -> dict[str, object]:
        """The JSON shape ``{"with", "t", "depth_m", "links"}`` of the execute contract (links sorted)."""
        return {
            "with": self.kind,
            "t": round(self.t, 4),
            "depth_m": round(self.depth_m, 6),
            "links": sorted(self.links),
        }


def current_contacts(scene: Scene, data: mujoco.MjData) -> list[tuple[str, float, list[float], list[str]]]:
    """(kind, depth m, world position, robot link names) of every penetrating robot contact right now."""
    model = scene.model
    out = []
    for c in data.contact[: data.ncon]:
        if c.dist > 0.0:
            continue
        a, b = scene.classify(int(c.geom1)), scene.classify(int(c.geom2))
        if a == "robot" and b == "robot":
            kind = "self"
        elif a == "robot" and b is not None:
            kind = b
        elif b == "robot" and a is not None:
            kind = a
        else:  # not the arm's, or with a geom that is neither table nor obstacle (the scene has none)
            continue
        links = [
            model.body(int(model.geom_bodyid[g])).name
            for g, k in ((int(c.geom1), a), (int(c.geom2), b))
            if k == "robot"
        ]
        out.append((kind, float(-c.dist), [float(v) for v in c.pos], links))
    return out


class ContactMonitor:
    """Turns per-step contacts into :class:`ContactEvent` episodes (one open episode per kind).

    Example (the TCP placed 5 mm above the table: the fingertips, 1 cm below the TCP, dig in):
        >>> from planner import load_scenario
        >>> from robot.ik import PandaIK
        >>> from robot.model import FINGER_OPENING_M
        >>> from robot.scene import build_scene
        >>> scene = build_scene(load_scenario("scenario-1"))
        >>> data = mujoco.MjData(scene.model)
        >>> data.qpos[scene.arm_qpos] = PandaIK(scene).solve([0.45, 0.45, 0.005]).q
        >>> data.qpos[scene.finger_qpos] = FINGER_OPENING_M
        >>> mujoco.mj_forward(scene.model, data)
        >>> monitor = ContactMonitor(scene)
        >>> monitor.update(data, t=0.5)        # every physics step
        >>> [(e.kind, e.t, sorted(e.links)) for e in monitor.events]
        [('table', 0.5, ['panda_leftfinger', 'panda_rightfinger'])]
    """

    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        self.events: list[ContactEvent] = []
        self._open: dict[str, ContactEvent] = {}

    def update(self, data: mujoco.MjData, t: float) -> None:
        """Account for this step's contacts (cheap when there are none)."""
        if data.ncon == 0:
            return
        for kind, depth, _, links in current_contacts(self.scene, data):
            event = self._open.get(kind)
            if event is None or t - event.last_t > EPISODE_GAP_S:
                event = ContactEvent(kind, t, depth, t)
                self._open[kind] = event
                self.events.append(event)
            else:
                event.depth_m = max(event.depth_m, depth)
                event.last_t = t
            event.links.update(links)
