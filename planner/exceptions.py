"""Errors raised by the planner. Each says what was wrong and how to fix it."""

from __future__ import annotations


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


class OptimizationError(PlannerError):
    """The optimiser found no feasible (collision-free, in-bounds) solution."""
