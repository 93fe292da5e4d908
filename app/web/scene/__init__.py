"""What one tab's 3-D scene shows, drawn from a :class:`planner.Context` and redrawn from one.

- :mod:`~app.web.scene.task_scene`: the table, the bag of tomatoes, the start and goal markers, the camera;
- :mod:`~app.web.scene.arm_view`: the Panda's meshes, the carried object, the drag handle;
- :mod:`~app.web.scene.traces`: the plan coloured by speed with time markers, and the live traces;
- :mod:`~app.web.scene.editing`: gizmos on start, goal and obstacle, and the live plan preview.

Nothing in the browser holds state a reload would lose: the scene follows the session's context.

Example:
    >>> from app.web.scene import TraceView, camera_pose
    >>> TraceView.__name__, callable(camera_pose)
    ('TraceView', True)
"""

from __future__ import annotations

from app.web.scene.arm_view import ArmView
from app.web.scene.editing import EDITED_SUFFIX, SceneEditor
from app.web.scene.task_scene import TaskScene, aim_camera, camera_pose
from app.web.scene.traces import TraceView

__all__ = ["EDITED_SUFFIX", "ArmView", "SceneEditor", "TaskScene", "TraceView", "aim_camera", "camera_pose"]
