"""One arm interface for every backend: the MuJoCo simulator (:class:`robot.SimArm`) and a real
Franka arm through franky (:class:`robot.franka.FrankaArm`).

The web layer (one browser tab holds the arm) drives either through :class:`Arm`; both record the
same :class:`planner.Trajectory` (``stop_recording``) and report the same
:class:`robot.ExecutionResult` (``execute``; ``to_dict()`` has the same keys, ``"robot"`` says
which backend, and keys that mean nothing on a real arm, such as a simulated real-time factor or
contacts with the virtual obstacle, are ``None`` there).

Frames and units: the world frame is the robot's base frame (base at the origin on the table top,
z up, x forward, y left); positions in metres, times in seconds, the gripper always pointing down.

Modes (as :data:`robot.MODES`): ``"hold"`` (stiff at the current point), ``"kinesthetic"`` (the arm
is transparent: a person's hand, or :meth:`Arm.set_hand_target`'s virtual hand, moves it),
``"velocity"`` (compliant only along the start→goal line, stiff across it) and ``"execute"`` (a
plan tracked under impedance; :meth:`Arm.execute` blocks until it is over). Nothing moves a real
arm on its own: only :meth:`Arm.execute` commands motion (and a real arm's ``move_to_start``, its
approach alone), everything else only changes compliance.

Example (the simulator backend; a real arm is opened with ``open_arm("franka:HOST", ctx)``):
    >>> from planner import load_scenario
    >>> from robot import open_arm
    >>> arm = open_arm("sim", load_scenario("scenario-1"))
    >>> arm.info.robot, arm.info.model, arm.mode
    ('sim', 'panda', 'hold')
    >>> arm.begin_kinesthetic(); arm.start_recording()
    >>> arm.set_hand_target([0.45, 0.4, 0.1]); arm.advance(1.0)
    >>> demo = arm.stop_recording()
    >>> bool(abs(arm.current_tcp()[1] - 0.4) < 0.01), demo.x.shape[1]
    (True, 3)
    >>> arm.close()
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal, Protocol, runtime_checkable

from planner import Context, Trajectory
from planner.arrays import FloatArray
from robot.modes import Mode
from robot.tracking import ExecutionResult

RobotKind = Literal["sim", "franka"]
Point = Sequence[float] | FloatArray  # x, y, z (m, world = robot base frame)


@dataclass(frozen=True)
class ArmInfo:
    """What an arm is: backend, model and where it is reached (for the UI and the report).

    ``model``: ``"panda"`` or ``"fr3"`` as the backend tells it (franky: the robot's own URDF),
    ``"unknown"`` if it does not say. ``host``: the FCI address (``None`` for the simulator).
    ``tcp_offset_m``: how far the TCP lies below franky's end-effector frame along the tool axis.

    Example:
        >>> ArmInfo(robot="franka", model="fr3", host="172.16.0.2", tcp_offset_m=0.0).to_dict()["model"]
        'fr3'
    """

    robot: RobotKind
    model: str
    host: str | None = None
    tcp_offset_m: float = 0.0
    realtime_kernel: bool | None = None  # None: not applicable (the simulator)

    def to_dict(self) -> dict[str, object]:
        """JSON shape: ``{"robot", "model", "host", "tcp_offset_m", "realtime_kernel"}``."""
        return {
            "robot": self.robot,
            "model": self.model,
            "host": self.host,
            "tcp_offset_m": self.tcp_offset_m,
            "realtime_kernel": self.realtime_kernel,
        }


@runtime_checkable
class Arm(Protocol):
    """A gripper-down arm that can hold, be guided, record a demonstration and execute a plan.

    Methods raise :class:`robot.RobotError` subclasses; a fault during a real arm's motion raises an
    :class:`robot.exceptions.ArmFaultError` subclass after the arm was left in a safe hold. Use an
    arm from one thread at a time, except :meth:`stop`, which any thread may call.
    """

    @property
    def info(self) -> ArmInfo:
        """Backend, model and host."""
        ...

    @property
    def mode(self) -> Mode:
        """The current mode (module docstring)."""
        ...

    def hold(self) -> None:
        """Stiff hold at the current TCP point (also what every fault leaves behind)."""
        ...

    def begin_kinesthetic(self) -> None:
        """Make the arm transparent (gravity compensated, gripper kept down): a hand can move it."""
        ...

    def begin_velocity(self, start: Point, goal: Point) -> None:
        """Compliant only along the straight line ``start``→``goal`` (m), stiff across it."""
        ...

    def set_hand_target(self, xyz: Point | None) -> None:
        """Where a virtual hand (a drag gizmo) pulls the TCP in kinesthetic/velocity mode; None lets go."""
        ...

    def start_recording(self) -> None:
        """Record the TCP path from now on, with the arm's own timestamps (100 Hz)."""
        ...

    def stop_recording(self) -> Trajectory:
        """The recording as a :class:`planner.Trajectory` (t from 0 s, x in m, v in m/s)."""
        ...

    def execute(self, context: Context, trajectory: Trajectory) -> ExecutionResult:
        """Check the plan (refused before anything moves), track it at 1x speed, hold its goal, report."""
        ...

    def stop(self) -> None:
        """From any thread: end a running execution in a safe hold (it raises StopRequestedError)."""
        ...

    def advance(self, seconds: float) -> None:
        """Let ``seconds`` pass: the simulator steps its physics; a real arm runs by itself, so it waits."""
        ...

    def current_tcp(self) -> FloatArray:
        """The TCP position (3,) in metres, world frame."""
        ...

    def joint_positions(self) -> FloatArray:
        """The 7 joint angles (rad), e.g. for a URDF viewer."""
        ...

    def close(self) -> None:
        """Release the arm (a real one is left holding where it is, then disconnected)."""
        ...
