"""The task context C: start, goal, a spherical obstacle, the table and the robot base."""

from __future__ import annotations

import json
from dataclasses import dataclass
from importlib import resources
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from planner._validate import as_array, as_float, check_keys
from planner.arrays import FloatArray
from planner.exceptions import InvalidContextError

_KEYS = ("start", "goal", "obstacle", "table_height", "robot_base")
_OPTIONAL = ("name", "start_velocity")


@dataclass(frozen=True, init=False)
class Context:
    """Start, goal and obstacle of one carrying task, in the world frame (metres).

    World frame: robot base on the table top at the origin, x forward, y left, z up. The
    obstacle is a sphere ``(obstacle_center, obstacle_radius)``; its *close side* is the one
    nearer the robot base. ``start_velocity`` (m/s) is the TCP's velocity at the start: zero (at
    rest, every study scenario) unless the motion is re-planned while the arm moves
    (:func:`planner.replan`). Construction validates: start ≠ goal, neither inside the obstacle nor
    below the table, every number finite.

    Example:
        >>> ctx = Context.from_dict({"start": [0.45, 0.5, 0.1], "goal": [0.45, -0.56, 0.32],
        ...     "obstacle": {"center": [0.5, -0.02, 0.12], "radius": 0.12},
        ...     "table_height": 0.0, "robot_base": [0, 0, 0]})
        >>> round(ctx.start_goal_distance, 2)
        1.08
    """

    start: FloatArray
    goal: FloatArray
    obstacle_center: FloatArray
    obstacle_radius: float
    table_height: float
    robot_base: FloatArray
    name: str | None
    start_velocity: FloatArray

    def __init__(
        self,
        start: ArrayLike,
        goal: ArrayLike,
        obstacle_center: ArrayLike,
        obstacle_radius: float,
        table_height: float = 0.0,
        robot_base: ArrayLike = (0.0, 0.0, 0.0),
        name: str | None = None,
        start_velocity: ArrayLike = (0.0, 0.0, 0.0),
    ) -> None:
        points = {
            "start": start,
            "goal": goal,
            "obstacle_center": obstacle_center,
            "robot_base": robot_base,
            "start_velocity": start_velocity,
        }
        for attr, value in points.items():
            arr = as_array(value, _FIELD[attr], (3,), InvalidContextError)
            arr.setflags(write=False)
            object.__setattr__(self, attr, arr)
        r = as_float(obstacle_radius, "obstacle.radius", InvalidContextError)
        h = as_float(table_height, "table_height", InvalidContextError)
        object.__setattr__(self, "obstacle_radius", r)
        object.__setattr__(self, "table_height", h)
        object.__setattr__(self, "name", name)
        if r <= 0:
            raise InvalidContextError("obstacle.radius", f"must be positive, got {r}")
        if np.linalg.norm(self.goal - self.start) < 1e-3:
            raise InvalidContextError("goal", "coincides with start (they must be at least 1 mm apart)")
        for attr in ("start", "goal"):
            p = getattr(self, attr)
            if p[2] < h:
                raise InvalidContextError(attr, f"is below the table (z = {p[2]:.3f} < table_height = {h:.3f})")
            if np.linalg.norm(p - self.obstacle_center) <= r:
                raise InvalidContextError(attr, "lies inside the obstacle sphere; move it or shrink the obstacle")

    @property
    def start_goal_distance(self) -> float:
        """‖goal − start‖ in metres (the normaliser of the paper's distance error)."""
        return float(np.linalg.norm(self.goal - self.start))

    @classmethod
    def from_dict(cls, doc: Any) -> Context:
        """Build from the JSON shape; raises :class:`InvalidContextError` naming the bad field."""
        check_keys(doc, "", _KEYS, _OPTIONAL, InvalidContextError)
        obstacle = check_keys(doc["obstacle"], "obstacle", ("center", "radius"), (), InvalidContextError)
        name = doc.get("name")
        if name is not None and not isinstance(name, str):
            raise InvalidContextError("name", "must be a string")
        return cls(
            start=doc["start"],
            goal=doc["goal"],
            obstacle_center=obstacle["center"],
            obstacle_radius=obstacle["radius"],
            table_height=doc["table_height"],
            robot_base=doc["robot_base"],
            name=name,
            start_velocity=doc.get("start_velocity", (0.0, 0.0, 0.0)),
        )

    def to_dict(self) -> dict[str, Any]:
        """The JSON shape (``name`` only when set, ``start_velocity`` only when moving)."""
        out: dict[str, Any] = {
            "start": self.start.tolist(),
            "goal": self.goal.tolist(),
            "obstacle": {"center": self.obstacle_center.tolist(), "radius": self.obstacle_radius},
            "table_height": self.table_height,
            "robot_base": self.robot_base.tolist(),
        }
        if self.name is not None:
            out["name"] = self.name
        if np.any(self.start_velocity):
            out["start_velocity"] = self.start_velocity.tolist()
        return out

    @property
    def moving(self) -> bool:
        """Whether the motion starts with a non-zero velocity (a re-plan while the arm moves)."""
        return bool(np.any(self.start_velocity))

    def replace(self, **changes: Any) -> Context:
        """A validated copy with some fields changed (e.g. a dragged obstacle)."""
        values = {k: getattr(self, k) for k in self.__dataclass_fields__}
        values.update(changes)
        return Context(**values)


_FIELD = {
    "start": "start",
    "goal": "goal",
    "obstacle_center": "obstacle.center",
    "robot_base": "robot_base",
    "start_velocity": "start_velocity",
}


def scenario_names() -> list[str]:
    """Names of the paper's study scenarios shipped with the package."""
    return sorted(k for k in _scenarios() if not k.startswith("_"))


def load_scenario(name: str) -> Context:
    """One of the paper's three study scenarios (``"scenario-1"`` … ``"scenario-3"``)."""
    table = _scenarios()
    if name not in table or name.startswith("_"):
        raise InvalidContextError("scenario", f"unknown scenario {name!r} (known: {', '.join(scenario_names())})")
    return Context.from_dict({**table[name], "name": name})


def _scenarios() -> dict[str, Any]:
    text = resources.files("planner").joinpath("scenarios.json").read_text()
    table: dict[str, Any] = json.loads(text)
    return table
