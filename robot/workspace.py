"""Checks a plan against what the Panda can do before anything moves.

A plan is refused (the simulator untouched) if its TCP goes below the table, is longer than
:data:`MAX_DURATION_S`, exceeds the Panda's Cartesian limits (1.7 m/s, 13 m/s² — Franka's
datasheet), or passes a point no gripper-down pose reaches. Reachability is checked by warm-started
IK every :data:`IK_CHECK_PERIOD_S` of the plan (and at its end), which also yields the start pose.

Example:
    >>> from planner import Trajectory, load_scenario
    >>> from robot.model import TIMESTEP_S
    >>> from robot.scene import build_scene
    >>> scene = build_scene(load_scenario("scenario-1"))
    >>> move = Trajectory(t=[0, 2], x=[[0.45, 0.3, 0.15], [0.45, 0.1, 0.15]])   # 20 cm in 2 s
    >>> check_plan(scene, PandaIK(scene), TrajectoryReference(move, TIMESTEP_S), table_height=0.0).shape
    (7,)
    >>> dig = Trajectory(t=[0, 2], x=[[0.45, 0.3, 0.15], [0.45, 0.1, -0.05]])
    >>> check_plan(scene, PandaIK(scene), TrajectoryReference(dig, TIMESTEP_S), table_height=0.0)
    Traceback (most recent call last):
    ...
    robot.exceptions.WorkspaceError: x[1]: z = -0.050 m is below the table top (0.000 m); raise the path
"""

from __future__ import annotations

import numpy as np

from planner.arrays import FloatArray
from robot.exceptions import UnreachableTargetError, WorkspaceError
from robot.ik import PandaIK
from robot.reference import TrajectoryReference
from robot.scene import Scene

MAX_SPEED_M_S = 1.7
MAX_ACCELERATION_M_S2 = 13.0
MAX_DURATION_S = 300.0  # a study carry takes seconds; minutes means a unit mistake (ms as s)
IK_CHECK_PERIOD_S = 0.05


def check_plan_limits(
    ref: TrajectoryReference,
    table_height: float,
    max_speed: float = MAX_SPEED_M_S,
    max_acceleration: float = MAX_ACCELERATION_M_S2,
    arm: str = "Panda",
) -> None:
    """The checks that need no kinematics: duration, table, Cartesian speed (m/s) and acceleration (m/s²).

    Raises :class:`WorkspaceError` naming the sample and the limit; ``arm`` names whose limit it is.

    Example:
        >>> from planner import Trajectory
        >>> from robot.model import TIMESTEP_S
        >>> fast = Trajectory(t=[0, 0.5], x=[[0.45, 0.3, 0.15], [0.45, -0.3, 0.15]])
        >>> check_plan_limits(TrajectoryReference(fast, TIMESTEP_S), 0.0, max_speed=0.55, arm="plan")
        Traceback (most recent call last):
        ...
        robot.exceptions.WorkspaceError: t: the plan moves at 1.80 m/s at t = 0.25 s (plan limit 0.55 m/s); slow it down
    """
    traj = ref.trajectory
    if ref.duration > MAX_DURATION_S:
        raise WorkspaceError(
            "t", f"the plan lasts {ref.duration:.1f} s (more than {MAX_DURATION_S:.0f} s); are the times in seconds?"
        )
    low = int(np.argmin(traj.x[:, 2]))
    if traj.x[low, 2] < table_height - 1e-6:
        raise WorkspaceError(
            f"x[{low}]", f"z = {traj.x[low, 2]:.3f} m is below the table top ({table_height:.3f} m); raise the path"
        )
    speed = np.linalg.norm(ref.v, axis=1)
    k = int(np.argmax(speed))
    if speed[k] > max_speed:
        raise WorkspaceError(
            "t",
            f"the plan moves at {speed[k]:.2f} m/s at t = {k * ref.dt:.2f} s "
            f"({arm} limit {max_speed:g} m/s); slow it down",
        )
    accel = np.linalg.norm(ref.a, axis=1)
    k = int(np.argmax(accel))
    if accel[k] > max_acceleration:
        raise WorkspaceError(
            "t",
            f"the plan accelerates at {accel[k]:.1f} m/s² at t = {k * ref.dt:.2f} s "
            f"({arm} limit {max_acceleration:g} m/s²); smooth or slow it",
        )


def check_plan(scene: Scene, ik: PandaIK, ref: TrajectoryReference, table_height: float) -> FloatArray:
    """Raise :class:`WorkspaceError` / :class:`UnreachableTargetError` or return the start joints (7,)."""
    check_plan_limits(ref, table_height)
    stride = max(1, int(round(IK_CHECK_PERIOD_S / ref.dt)))
    ticks = list(range(0, len(ref), stride))
    if ticks[-1] != len(ref) - 1:
        ticks.append(len(ref) - 1)
    q_start = _reach(ik, ref, ticks[0], None)
    q = q_start
    for tick in ticks[1:]:
        q = _reach(ik, ref, tick, q)  # warm-started from the previous point, as the controller moves
    return q_start


def _reach(ik: PandaIK, ref: TrajectoryReference, tick: int, q: FloatArray | None) -> FloatArray:
    """The gripper-down joints (7, rad) reaching the plan at ``tick``, or :class:`UnreachableTargetError`."""
    result = ik.solve(ref.x[tick], q)
    if not result.reached:
        p = ref.x[tick]
        raise UnreachableTargetError(
            f"the plan's point ({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) at t = {tick * ref.dt:.2f} s",
            result.position_error_m,
            index=tick,
        )
    return result.q
