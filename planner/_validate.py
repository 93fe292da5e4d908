"""Shared checks that turn bad JSON into :class:`InvalidInputError` naming the field."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

from planner.arrays import FloatArray
from planner.exceptions import InvalidInputError


def check_keys(
    doc: Any,
    field: str,
    required: Iterable[str],
    optional: Iterable[str] = (),
    error: type[InvalidInputError] = InvalidInputError,
) -> Mapping[str, Any]:
    """Require ``doc`` to be a mapping with exactly the ``required`` keys plus any ``optional`` ones."""
    where = field or "document"
    if not isinstance(doc, Mapping):
        raise error(where, f"expected a JSON object, got {type(doc).__name__}")
    required = list(required)
    allowed = set(required) | set(optional)
    unknown = sorted(set(doc) - allowed)
    if unknown:
        raise error(
            _join(field, unknown[0]),
            f"unknown key (allowed: {', '.join(sorted(allowed))})",
        )
    for key in required:
        if key not in doc:
            raise error(_join(field, key), "missing")
    return doc


def as_array(
    value: Any,
    field: str,
    shape: tuple[int | None, ...],
    error: type[InvalidInputError] = InvalidInputError,
) -> FloatArray:
    """Convert ``value`` to a finite float array of ``shape`` (``None`` = any length)."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise error(field, f"expected numbers, got {_short(value)}") from None
    if arr.ndim != len(shape) or any(s is not None and s != n for s, n in zip(shape, arr.shape, strict=True)):
        want = "×".join("N" if s is None else str(s) for s in shape) or "a number"
        raise error(field, f"expected shape {want}, got {arr.shape if arr.ndim else 'a scalar'}")
    if not np.all(np.isfinite(arr)):
        raise error(field, "contains NaN or infinity")
    return arr


def as_float(value: Any, field: str, error: type[InvalidInputError] = InvalidInputError) -> float:
    """A single finite number (bools are refused: JSON ``true`` is not a height)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise error(field, f"expected a number, got {_short(value)}")
    out = float(value)
    if not np.isfinite(out):
        raise error(field, "is NaN or infinity")
    return out


def _join(field: str, key: str) -> str:
    return f"{field}.{key}" if field else key


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."
