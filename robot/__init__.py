"""prefteach's Franka arms: the simulated Panda (MuJoCo) and a real FR3 / Panda through franky.

Public API (a contract the app uses; never imports ``app``):

- ``robot.arm.Arm`` (Protocol): one interface for both backends — ``info`` (``ArmInfo``: robot
  "sim" | "franka", model "panda" | "fr3", host), ``mode``, ``hold()``, ``begin_kinesthetic()``,
  ``begin_velocity(start, goal)``, ``set_hand_target(xyz | None)``, ``start_recording()`` /
  ``stop_recording() -> Trajectory``, ``execute(context, trajectory) -> ExecutionResult``,
  ``stop()`` (any thread), ``advance(seconds)``, ``current_tcp()``, ``joint_positions()``, ``close()``.
  ``open_arm("sim" | "franka:HOST", context)`` opens one; ``parse_robot(spec)`` checks a spec.
  Backends: ``SimArm`` (robot.sim_arm, wraps ``PandaSim``) and ``robot.franka.FrankaArm``.

- ``robot.model``: ``panda_description_dir()``, ``panda_urdf_path()``, ``load_panda_urdf()``
  (yourdfpy URDF for ``viser.extras.ViserUrdf``), ``panda_spec()`` (the arm alone), ``HOME_Q``,
  ``TORQUE_LIMITS``, ``JOINT_NAMES``, ``GRIPPER_ENVELOPE`` (the gripper's boxes around the TCP).
- ``robot.scene``: ``build_scene(context) -> Scene`` (compiled MjModel + ids), ``build_model(context)
  -> MjModel`` (also ``robot.build_model``), ``apply_context``.
- ``PandaSim(context, gains=None)``: ``reset(position=None)``, ``set_mode("hold" | "kinesthetic" |
  "velocity" | "execute", trajectory=None)``, ``set_hand_target(xyz | None)``, ``step(seconds)``,
  ``check_trajectory(trajectory)`` (raises if it cannot run), ``start_execution(trajectory)``,
  ``execution_finished``, ``execution_result()``,
  ``start_recording()`` / ``stop_recording() -> Trajectory``, ``set_context(context)``,
  ``set_gains(ImpedanceGains)``, ``apply_external_force(f)``; read-outs ``time``, ``mode``,
  ``tcp_position``, ``tcp_velocity``, ``joint_positions``, ``viewer_configuration()`` (8 values),
  ``contacts()``, ``execution_remaining_s``; ``recorder.snapshot()`` (the recording so far).
- ``execute_plan(context, trajectory, *, gains, settle_s, pace, on_frame, frame_hz, sim) ->
  ExecutionResult`` (``.to_dict()``: rms_error_m, max_error_m, final_error_m, realtime_factor,
  max_torque_ratio, joint_limit_violations, contacts [{with, t, depth_m}], executed {t, x},
  duration_s, cpu_realtime_factor, min_gripper_clearance_m, robot). ``pace`` = 1.0 runs at real time
  calling ``on_frame(sim)``. A real arm reports the same keys with ``robot`` = "franka" and
  realtime_factor, contacts and cpu_realtime_factor ``None``.
- ``gripper_clearance(points, center, radius)``: per TCP point, the gripper's (not only the TCP's)
  distance to the obstacle sphere, conservative boxes of ``robot.model.GRIPPER_ENVELOPE``.
- ``PandaIK(scene).solve(xyz, q_init=None) -> IKResult`` (q, reached, position_error_m, ...).
- ``ImpedanceGains(stiffness, rotational_stiffness, damping_ratio, nullspace_stiffness)``.
- errors in ``robot.exceptions`` (all subclass ``RobotError``).

Example:
    >>> from planner import load_scenario, plan
    >>> ctx = load_scenario("scenario-1")
    >>> execute_plan(ctx, plan(ctx).trajectory).to_dict()["rms_error_m"] < 0.005
    True
"""

from robot.arm import Arm, ArmInfo
from robot.clearance import gripper_clearance
from robot.connect import open_arm, parse_robot
from robot.controller import ImpedanceController, ImpedanceGains
from robot.exceptions import (
    InvalidGainsError,
    InvalidRobotInputError,
    ModeError,
    ModelError,
    ReflexError,
    RobotError,
    RobotSpecError,
    SimulationError,
    StopRequestedError,
    UnreachableTargetError,
    WorkspaceError,
    WorkspaceExitError,
)
from robot.execute import execute_plan, trajectory_from_plan_document
from robot.ik import IKResult, PandaIK
from robot.model import HOME_Q, JOINT_NAMES, TORQUE_LIMITS, load_panda_urdf, panda_description_dir, panda_urdf_path
from robot.modes import MODES
from robot.scene import Scene, build_model, build_scene
from robot.sim import PandaSim
from robot.sim_arm import SimArm
from robot.tracking import ExecutionResult

__all__ = [
    "Arm",
    "ArmInfo",
    "SimArm",
    "open_arm",
    "parse_robot",
    "PandaSim",
    "MODES",
    "execute_plan",
    "gripper_clearance",
    "trajectory_from_plan_document",
    "ExecutionResult",
    "ImpedanceGains",
    "ImpedanceController",
    "PandaIK",
    "IKResult",
    "Scene",
    "build_scene",
    "build_model",
    "load_panda_urdf",
    "panda_description_dir",
    "panda_urdf_path",
    "HOME_Q",
    "JOINT_NAMES",
    "TORQUE_LIMITS",
    "RobotError",
    "InvalidRobotInputError",
    "InvalidGainsError",
    "ModeError",
    "ModelError",
    "UnreachableTargetError",
    "WorkspaceError",
    "SimulationError",
    "RobotSpecError",
    "BackendUnavailableError",
    "ArmConnectionError",
    "ArmFaultError",
    "ReflexError",
    "ConnectionLostError",
    "StopRequestedError",
    "WorkspaceExitError",
]
