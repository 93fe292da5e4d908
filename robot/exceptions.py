"""Errors raised by the simulated Panda. Each says what was wrong and how to fix it.

Every error leaves the simulator it came from in a valid state: inputs are checked before any
state changes, and a diverged physics step is rolled back before :class:`SimulationError` is raised.
"""

from __future__ import annotations

from planner.exceptions import out_of_reach_message


class RobotError(Exception):
    """Base class of every error the robot package raises on purpose."""


class InvalidRobotInputError(RobotError, ValueError):
    """An argument had the wrong shape, type or a non-finite value.

    ``field`` names the offending argument (dotted path, e.g. ``"gains.stiffness"``), ``problem``
    says what is wrong with it.

    Example:
        >>> error = InvalidRobotInputError("gains.stiffness", "1e+06 is outside [100, 5000]")
        >>> error.field, str(error)
        ('gains.stiffness', 'gains.stiffness: 1e+06 is outside [100, 5000]')
    """

    def __init__(self, field: str, problem: str) -> None:
        self.field = field
        self.problem = problem
        super().__init__(f"{field}: {problem}")


class InvalidGainsError(InvalidRobotInputError):
    """Controller gains outside the range the 1 kHz loop can run stably (or the real Panda allows)."""


class ModeError(RobotError):
    """An operation that needs another mode (e.g. a hand target while executing a plan)."""


class UnreachableTargetError(RobotError):
    """Inverse kinematics found no gripper-down pose that reaches a target.

    ``distance_m`` is how far the closest reachable pose stays from the target; ``index`` is the
    trajectory sample concerned (``None`` for a single target).
    """

    def __init__(self, what: str, distance_m: float, index: int | None = None) -> None:
        self.distance_m = distance_m
        self.index = index
        # the planner refuses a start or goal it knows is out of reach in the same words
        super().__init__(out_of_reach_message(what, f"closest pose stays {distance_m * 1000:.1f} mm away"))


class WorkspaceError(InvalidRobotInputError):
    """A plan leaves the allowed workspace (below the table, too fast or too long); ``field`` names where."""


class SimulationError(RobotError):
    """The physics diverged (non-finite state); the simulator was rolled back to its last valid state."""


class ModelError(RobotError):
    """The Panda description files shipped in ``robot/assets/panda`` are missing or unreadable."""


class RobotSpecError(InvalidRobotInputError):
    """A ``--robot`` value that names no backend: ``"sim"`` or ``"franka:HOST"`` are the known forms.

    Example:
        >>> str(RobotSpecError("robot", "'ur5' is not a robot; use 'sim' or 'franka:HOST' (e.g. franka:172.16.0.2)"))
        "robot: 'ur5' is not a robot; use 'sim' or 'franka:HOST' (e.g. franka:172.16.0.2)"
    """


class BackendUnavailableError(RobotError):
    """The Franka backend needs the ``franky`` package (``pip install 'prefteach[franka]'``)."""


class ArmConnectionError(RobotError):
    """Connecting to a real arm failed (host unreachable, FCI off, or a libfranka the arm's firmware refuses)."""


class ArmFaultError(RobotError):
    """A motion on a real arm ended early; the arm was left in a safe hold (or stopped by its own reflex).

    ``tcp`` is the TCP position (m, world) last measured, ``None`` if the arm could not be read.
    Nothing half-done is ever returned as a result: each subclass says what happened.
    """

    def __init__(self, message: str, tcp: tuple[float, float, float] | None = None) -> None:
        self.tcp = tcp
        super().__init__(message)


class ReflexError(ArmFaultError):
    """The arm's controller stopped the motion: a reflex (collision, joint or torque limit; a ControlException)."""


class ConnectionLostError(ArmFaultError):
    """No state arrived from the arm: the network link or the robot's controller went away mid-motion."""


class StopRequestedError(ArmFaultError):
    """A user's ``stop()`` ended the motion; the arm holds where it stopped."""


class PushLimitError(ArmFaultError):
    """A push on the hand went over the force limit (:data:`robot.pushes.FORCE_LIMIT_N`); the arm holds where it was."""


class WorkspaceExitError(ArmFaultError):
    """The measured TCP left the allowed workspace (below the table, out of reach, or far off its path)."""
