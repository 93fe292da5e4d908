"""Argument checks shared by the robot package: errors that name the argument, never a NaN let through."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from planner.arrays import FloatArray
from robot.exceptions import InvalidRobotInputError


def as_point(value: Any, field: str) -> FloatArray:
    """A finite 3-vector (x, y, z in metres), or :class:`InvalidRobotInputError` naming ``field``."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidRobotInputError(field, f"expected 3 numbers, got {value!r}") from None
    if arr.shape != (3,):
        raise InvalidRobotInputError(field, f"expected 3 numbers (x, y, z in metres), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InvalidRobotInputError(field, "contains NaN or infinity")
    return arr


def as_number(
    value: Any, field: str, low: float, high: float, error: type[InvalidRobotInputError] = InvalidRobotInputError
) -> float:
    """A finite number in [low, high] (bools refused), or ``error`` naming ``field``."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise error(field, f"expected a number, got {value!r}")
    out = float(value)
    if not math.isfinite(out):
        raise error(field, "is NaN or infinity")
    if not low <= out <= high:
        raise error(field, f"{out:g} is outside [{low:g}, {high:g}]")
    return out
