"""The numbers of a context the features need, as plain values or as casadi symbols.

Passing the scene as symbols lets one compiled casadi function serve every context (the app moves
the obstacle between plans), instead of rebuilding the expression graph for each new scene.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from planner.context import Context

SCENE_SIZE = 17  # start 3, goal 3, centre 3, radius, table, side normal 2, start–goal distance, base 3


@dataclass(frozen=True)
class Scene:
    """start, goal, obstacle centre (3 values each), radius, table height, side normal (2), span, base (3)."""

    start: tuple[Any, Any, Any]
    goal: tuple[Any, Any, Any]
    center: tuple[Any, Any, Any]
    radius: Any
    table: Any
    normal: tuple[Any, Any]
    span: Any  # ‖goal − start‖, the paper's D(p_g)
    base: tuple[Any, Any, Any] = (0.0, 0.0, 0.0)  # robot base: the reach model is relative to it

    @classmethod
    def from_vector(cls, v: Any) -> Scene:
        """Unpack a length-17 vector (numpy array or casadi SX) in :func:`scene_vector` order."""
        e = [v[i] for i in range(SCENE_SIZE)]
        return cls(tuple(e[0:3]), tuple(e[3:6]), tuple(e[6:9]), e[9], e[10], (e[11], e[12]), e[13], tuple(e[14:17]))


def side_normal(context: Context) -> np.ndarray:
    """Unit horizontal normal of the side plane, pointing to the side far from the robot base.

    The plane is vertical, through the obstacle centre, parallel to start→goal (the paper's
    obstacle-side plane); the close side is the one nearer the robot base.
    """
    along = (context.goal - context.start)[:2]
    away = (context.obstacle_center - context.robot_base)[:2]
    if np.linalg.norm(along) < 1e-6:  # vertical start→goal: the plane faces the robot
        n = away if np.linalg.norm(away) > 1e-6 else np.array([1.0, 0.0])
    else:
        n = np.array([-along[1], along[0]])
        if n @ away < 0:
            n = -n
    return n / np.linalg.norm(n)


def scene_vector(context: Context) -> np.ndarray:
    """The 17 numbers of :class:`Scene` for a context."""
    return np.concatenate(
        [
            context.start,
            context.goal,
            context.obstacle_center,
            [context.obstacle_radius, context.table_height],
            side_normal(context),
            [context.start_goal_distance],
            context.robot_base,
        ]
    )


def numeric_scene(context: Context) -> Scene:
    return Scene.from_vector(scene_vector(context))
