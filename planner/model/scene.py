"""The numbers of a context the features need, as plain values or as casadi symbols.

Passing the scene as symbols lets one compiled casadi function serve every context (the app moves
the obstacle between plans), instead of rebuilding the expression graph for each new scene.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from planner.arrays import FloatArray
from planner.model.context import Context

# start 3, goal 3, centre 3, radius, table, side normal 2, start–goal distance, base 3, start velocity 3
SCENE_SIZE = 20


@dataclass(frozen=True)
class NumericScene:
    """The numbers of a context that the features and constraints read, as floats or casadi symbols.

    World frame, metres: ``start``, ``goal``, obstacle ``center`` and robot ``base`` (3 values
    each), obstacle ``radius``, ``table`` height, the unit horizontal ``normal`` n of the side
    plane (:func:`side_normal`, 2 values, dimensionless), ``span`` = ‖goal − start‖ and the start
    ``velocity`` (m/s, 3 values; zero at rest). Not the
    simulated world (that is ``robot.scene.Scene``): one casadi function built over these symbols
    serves every context.

    Example:
        >>> from planner import load_scenario
        >>> scene = numeric_scene(load_scenario("scenario-1"))
        >>> round(float(scene.span), 2), float(scene.radius)
        (1.08, 0.12)
    """

    start: tuple[Any, Any, Any]
    goal: tuple[Any, Any, Any]
    center: tuple[Any, Any, Any]
    radius: Any
    table: Any
    normal: tuple[Any, Any]
    span: Any  # ‖goal − start‖, the paper's D(p_g)
    base: tuple[Any, Any, Any] = (0.0, 0.0, 0.0)  # robot base: the reach model is relative to it
    velocity: tuple[Any, Any, Any] = (0.0, 0.0, 0.0)  # TCP velocity at the start: the spline's start tangent

    @classmethod
    def from_vector(cls, v: Any) -> NumericScene:
        """Unpack a length-SCENE_SIZE vector (numpy array or casadi SX) in :func:`scene_vector` order."""
        e = [v[i] for i in range(SCENE_SIZE)]
        return cls(
            (e[0], e[1], e[2]),
            (e[3], e[4], e[5]),
            (e[6], e[7], e[8]),
            e[9],
            e[10],
            (e[11], e[12]),
            e[13],
            (e[14], e[15], e[16]),
            (e[17], e[18], e[19]),
        )


def side_normal(context: Context) -> FloatArray:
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


def scene_vector(context: Context) -> FloatArray:
    """The SCENE_SIZE numbers of :class:`NumericScene` for a context."""
    return np.concatenate(
        [
            context.start,
            context.goal,
            context.obstacle_center,
            [context.obstacle_radius, context.table_height],
            side_normal(context),
            [context.start_goal_distance],
            context.robot_base,
            context.start_velocity,
        ]
    )


def numeric_scene(context: Context) -> NumericScene:
    """The :class:`NumericScene` of a context, as floats (what the numpy backend reads)."""
    return NumericScene.from_vector(scene_vector(context))
