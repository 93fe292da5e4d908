"""Errors raised by the planner. Each says what was wrong and how to fix it."""

from __future__ import annotations

# The words of a reach refusal, shared with the robot (robot.exceptions.UnreachableTargetError says
# the same when its IK fails), so the planner and the arm refuse a point in one voice.
OUT_OF_REACH = "is out of the Panda's gripper-down reach"
REACH_ADVICE = "move it into the arm's reach (x 0.3-0.75 m, |y| < 0.6 m, z 0.02-0.6 m works)"


def out_of_reach_message(what: str, why: str) -> str:
    """The refusal's words: ``"<what> is out of the Panda's gripper-down reach (<why>); move it into …"``.

    Example:
        >>> out_of_reach_message("the goal", "closest pose stays 41.0 mm away")[:46]
        "the goal is out of the Panda's gripper-down re"
    """
    return f"{what} {OUT_OF_REACH} ({why}); {REACH_ADVICE}"


class PlannerError(Exception):
    """Base class of every error the planner raises on purpose."""


class InvalidInputError(PlannerError, ValueError):
    """A JSON document or array did not have the expected shape or values.

    ``field`` names the offending field (dotted path, e.g. ``"obstacle.radius"``), ``problem``
    says what is wrong with it.

    Example:
        >>> error = InvalidInputError("obstacle.radius", "must be positive, got -1.0")
        >>> error.field, str(error)
        ('obstacle.radius', 'obstacle.radius: must be positive, got -1.0')
    """

    def __init__(self, field: str, problem: str) -> None:
        self.field = field
        self.problem = problem
        super().__init__(f"{field}: {problem}")


class InvalidContextError(InvalidInputError):
    """The task context is impossible (start == goal, start inside the obstacle, ...)."""


class InvalidTrajectoryError(InvalidInputError):
    """A trajectory or demonstration cannot be used (too few samples, NaN, time not increasing, ...)."""


class InvalidWeightsError(InvalidInputError):
    """A weights document has unknown keys, wrong lengths or non-finite values."""


class InvalidBeliefError(InvalidInputError):
    """A belief document (:meth:`planner.Belief.from_dict`) has unknown keys, wrong shapes or non-unit samples."""


class InvalidQuestionError(InvalidInputError):
    """A question document or an answer to it cannot be used (unknown part, answer not a, b or same, ...)."""


class OptimizationError(PlannerError):
    """The optimiser found no feasible (collision-free, in-bounds) solution."""


class UnreachableContextError(InvalidContextError):
    """The start or goal lies where the Panda cannot hold the gripper down (:mod:`planner.model.reach`).

    ``field`` is ``"start"`` or ``"goal"``, ``point`` the offending position (m, world frame);
    the message uses the robot's words for the same refusal.

    Example:
        >>> error = UnreachableContextError("start", (3.0, 0.0, 0.2), "2.20 m beyond the stretched arm")
        >>> print(error)  # doctest: +ELLIPSIS
        start: (3.000, 0.000, 0.200) m is out of the Panda's gripper-down reach (2.20 m beyond the stretched arm); ...
    """

    def __init__(self, field: str, point: tuple[float, float, float], why: str) -> None:
        self.point = point
        where = ", ".join(f"{v:.3f}" for v in point)
        super().__init__(field, out_of_reach_message(f"({where}) m", why))
