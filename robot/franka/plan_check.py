"""Refuses a plan that a connected real arm cannot run, before anything moves.

A plan for a real arm is checked against (in this order):

1. the frame: the arm's base is the world origin (``context.robot_base`` must be (0, 0, 0));
2. :func:`robot.workspace.check_plan_limits`: duration, table, and speed / acceleration no higher
   than the planner's own bound (``planner.optimise.velocity_optimizer.LIMITS.v_max`` = 0.5 m/s, with
   :data:`PLAN_SPEED_TOLERANCE` for the spline between its samples) nor the arm's Cartesian limits
   (1.7 m/s, 13 m/s², or what franky reports for the connected arm);
3. reach: every point every :data:`REACH_CHECK_PERIOD_S` inside :data:`planner.model.reach.GRIPPER_DOWN_REACH`
   (calibrated on the simulated Panda; the FR3 shares its kinematics but not its joint ranges);
4. the start: gripper-down IK within the connected model's joint ranges
   (:mod:`robot.franka.limits`) must reach it. Only the start is solved for the FR3's ranges: the
   reach model covers the rest, and a joint that runs into its limit mid-plan stops the arm with
   a reflex (:class:`robot.exceptions.ReflexError`), never a half-done success.

Example:
    >>> from planner import Trajectory, load_scenario
    >>> ctx = load_scenario("scenario-1")
    >>> move = Trajectory(t=[0, 2], x=[ctx.start, ctx.start + [0.0, -0.2, 0.05]])
    >>> check_real_plan(ctx, move, model="fr3").duration
    2.0
    >>> behind = Trajectory(t=[0, 6], x=[ctx.start, [-0.5, 0.0, 0.2]])   # 1.1 m in 6 s, round behind the base
    >>> try:
    ...     check_real_plan(ctx, behind, model="fr3")
    ... except UnreachableTargetError as error:
    ...     print(str(error)[:58], error.index)   # refused before anything moves: sample 2650 (2.65 s)
    the plan's point (0.058, 0.294, 0.141) at t = 2.65 s is ou 2650
"""

from __future__ import annotations

import numpy as np

from planner import Context, Trajectory
from planner.model import GRIPPER_DOWN_REACH
from planner.optimise import LIMITS
from robot.exceptions import UnreachableTargetError, WorkspaceError
from robot.franka.limits import MAX_ACCELERATION_M_S2, MAX_SPEED_M_S, joint_limits
from robot.ik import PandaIK
from robot.model import TIMESTEP_S
from robot.reference import TrajectoryReference
from robot.scene import build_scene
from robot.workspace import check_plan_limits

PLAN_SPEED_TOLERANCE = 1.1  # a spline through the planner's samples may overshoot its 0.5 m/s bound a little
REACH_CHECK_PERIOD_S = 0.05


def check_real_plan(
    context: Context,
    trajectory: Trajectory,
    model: str,
    max_speed: float = MAX_SPEED_M_S,
    max_acceleration: float = MAX_ACCELERATION_M_S2,
) -> TrajectoryReference:
    """The plan's 1 kHz reference if ``model`` (``"fr3"``, ``"panda"``) can run it, else the error of the module doc.

    ``max_speed`` (m/s) / ``max_acceleration`` (m/s²): the connected arm's Cartesian limits.
    """
    if np.any(context.robot_base != 0.0):
        raise WorkspaceError(
            "context.robot_base",
            f"is {context.robot_base.tolist()} but a real arm's base is the world origin; "
            "express the task in the robot's base frame",
        )
    ref = TrajectoryReference(trajectory, TIMESTEP_S)
    speed = min(max_speed, LIMITS.v_max * PLAN_SPEED_TOLERANCE)
    who = "plan" if speed < max_speed else model
    check_plan_limits(ref, context.table_height, speed, min(max_acceleration, MAX_ACCELERATION_M_S2), who)
    stride = max(1, int(round(REACH_CHECK_PERIOD_S / ref.dt)))
    ticks = np.unique(np.append(np.arange(0, len(ref), stride), len(ref) - 1))
    margin = GRIPPER_DOWN_REACH.margin(ref.x[ticks])
    if np.any(margin < 0.0):
        k = int(ticks[np.argmax(margin < 0.0)])
        p = ref.x[k]
        raise UnreachableTargetError(
            f"the plan's point ({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) at t = {k * ref.dt:.2f} s",
            float(-margin.min()),
            index=k,
        )
    ik = PandaIK(build_scene(context), joint_limits=joint_limits(model))
    start = ik.solve(ref.x[0])
    if not start.reached:
        p = ref.x[0]
        raise UnreachableTargetError(
            f"the plan's start ({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) within the {model}'s joint ranges",
            start.position_error_m,
            index=0,
        )
    return ref
