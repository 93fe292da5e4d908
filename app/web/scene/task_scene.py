"""The task scene one participant sees: table, bag of tomatoes, start and goal markers.

Everything here is drawn from a :class:`planner.Context` and redrawn from one when the scene is
edited, so nothing in the browser holds state a reload would lose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import viser

from planner import Context

# Table top: wide enough for every study scenario (y from -0.6 to 0.6 m in front of the robot).
TABLE_SIZE = (1.1, 1.6, 0.04)
TABLE_CENTER_XY = (0.4, 0.0)
WOOD = (196, 164, 120)
TOMATO = (214, 48, 39)
NET = (236, 226, 200)
START_COLOR = (46, 160, 67)
GOAL_COLOR = (40, 110, 220)

# Fixed tomato layout inside a unit bag (fractions of the radius): the same picture on every load.
_TOMATOES = np.array(
    [
        [0.0, 0.0, 0.0],
        [0.45, 0.2, -0.3],
        [-0.4, 0.3, -0.35],
        [0.1, -0.5, -0.3],
        [-0.2, -0.35, 0.25],
        [0.35, -0.15, 0.35],
        [-0.35, 0.25, 0.3],
        [0.15, 0.45, 0.1],
        [-0.5, -0.1, -0.05],
        [0.5, 0.05, 0.0],
    ]
)
_TOMATO_RADIUS = 0.3  # of the bag radius


def camera_pose(context: Context) -> tuple[np.ndarray, np.ndarray]:
    """A camera (position, look-at) in front of the robot, slightly raised, framing the task.

    The user stands across the table from the robot, as in the paper's study, a little to the
    robot's right so the obstacle side (near/far from the base) reads as depth.
    """
    points = np.stack([context.start, context.goal, context.obstacle_center])
    look_at = points.mean(axis=0) * np.array([0.7, 1.0, 0.5])  # pull toward the base: arm in view
    look_at = look_at + np.array([0.0, 0.35, 0.0])  # the control panel covers the right of the page
    position = look_at + np.array([1.25, -0.45, 0.75])
    return position, look_at


def aim_camera(client: viser.ClientHandle, context: Context) -> None:
    """Aim this client's camera at ``context``'s task (see :func:`camera_pose`)."""
    position, look_at = camera_pose(context)
    with client.atomic():  # one batch: the browser never draws the new spot looking at the old task
        client.camera.position = tuple(position)
        client.camera.look_at = tuple(look_at)  # after position, which drags look_at along


@dataclass
class TaskScene:
    """Scene nodes of one task context under ``/task`` in one client's scene.

    The obstacle is drawn as a net bag of tomatoes: a translucent sphere of the context's radius
    (the planner's collision sphere, exactly) with tomatoes inside.

    Example:
        >>> from planner import load_scenario
        >>> scene = TaskScene(client.scene)
        >>> scene.show(load_scenario("scenario-1"))   # start, goal, obstacle and table under /task
    """

    scene: viser.SceneApi

    def show(self, context: Context) -> None:
        """(Re)draw the table, the obstacle and the start and goal markers for ``context``."""
        h = context.table_height
        s = self.scene
        s.add_box(
            "/task/table",
            color=WOOD,
            dimensions=TABLE_SIZE,
            position=(*TABLE_CENTER_XY, h - TABLE_SIZE[2] / 2),
        )
        r = context.obstacle_radius
        s.add_frame("/task/obstacle", show_axes=False, position=context.obstacle_center)
        s.add_icosphere("/task/obstacle/bag", radius=r, color=NET, opacity=0.35, subdivisions=2)
        for i, offset in enumerate(_TOMATOES):
            s.add_icosphere(
                f"/task/obstacle/tomato{i}",
                radius=_TOMATO_RADIUS * r,
                color=TOMATO,
                position=offset * r,
                subdivisions=2,
            )
        for name, point, color in (("start", context.start, START_COLOR), ("goal", context.goal, GOAL_COLOR)):
            s.add_icosphere(f"/task/{name}", radius=0.018, color=color, position=point)
            # A post down to the table shows the marker's height at a glance.
            foot = np.array([point[0], point[1], h])
            s.add_line_segments(f"/task/{name}_post", np.stack([foot, point])[None], color, thickness=0.004)
            # Labelled at the post's foot: clear of the drag handle, which sits on the start marker.
            s.add_label(f"/task/{name}_label", name, position=foot)
