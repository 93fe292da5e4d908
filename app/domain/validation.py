"""Checks of what participants and callers enter: IDs, Likert values, NASA-TLX answers, trajectory ids,
choices among offered options, edited scenes, the session's settings.

Each check returns the clean value or raises :class:`InvalidSessionInputError` naming the field.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

import planner
from app.domain.exceptions import InvalidSessionInputError, ProtocolError, UnknownTrajectoryError
from app.domain.protocol import LIKERT_MAX, LIKERT_MIN, MODES, TLX_SCALES, Progress, Step, allowed_actions, demo_kinds
from app.domain.snapshot import ParticipantRecord
from planner import Context, InvalidInputError, load_scenario
from planner.learning import PARTS

# an ID, not a name: letters, digits and - _ . only, so it is safe in file names and CSV cells
_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$")
TLX_MIN, TLX_MAX = 0.0, 100.0
# An edited scene's points stay within this of the robot base (m): the Panda reaches 0.855 m, so an
# obstacle farther than this cannot meet any path, and a start or goal there cannot be reached.
SCENE_EXTENT_M = 1.5
OBSTACLE_RADIUS_MAX_M = 0.5  # the study's obstacles are 0.1-0.15 m; a larger sphere would fill the table


def check_participant_id(value: Any) -> str:
    """A participant ID: 1–64 characters of letters, digits, '-', '_' or '.' (no personal data)."""
    if not isinstance(value, str) or not _ID.match(value.strip()):
        raise InvalidSessionInputError(
            "participant",
            f"must be 1–64 letters, digits, '-', '_' or '.', starting with a letter or digit; got {value!r}",
        )
    return value.strip()


def _integer(value: Any, field: str, allowed: str = "") -> int:
    """An integer from an int or a digit string ("5" from a button group); bools and 4.5 refused
    (the message names the ``allowed`` range, e.g. " from 1 to 7")."""
    if isinstance(value, bool):
        raise InvalidSessionInputError(field, f"expected an integer{allowed}, got {value!r}")
    if isinstance(value, str) and re.fullmatch(r"\s*-?\d+\s*", value):
        return int(value)
    if isinstance(value, int):
        return value
    if isinstance(value, float) and value.is_integer():
        return int(value)
    raise InvalidSessionInputError(field, f"expected an integer{allowed}, got {value!r}")


def check_rating(value: Any) -> int:
    """A 7-point Likert answer, 1 (strongly disagree) … 7 (strongly agree)."""
    out = _integer(value, "value", f" from {LIKERT_MIN} to {LIKERT_MAX}")
    if not LIKERT_MIN <= out <= LIKERT_MAX:
        raise InvalidSessionInputError("value", f"must be between {LIKERT_MIN} and {LIKERT_MAX}, got {out}")
    return out


def check_ratings(answers: Any) -> dict[str, int]:
    """A page of Likert answers ``{statement: 1–7}``, each checked; the field names the statement.

    Example:
        >>> check_ratings({"It was safe.": "6"})
        {'It was safe.': 6}
    """
    if not isinstance(answers, Mapping) or not answers:
        raise InvalidSessionInputError(
            "answers", f"expected {{statement: 1–7}} with at least one answer, got {answers!r}"
        )
    out = {}
    for statement, value in answers.items():
        try:
            out[str(statement)] = check_rating(value)
        except InvalidSessionInputError as exc:
            raise InvalidSessionInputError(exc.field, f"{exc.problem} (for {statement!r})") from None
    return out


def check_trajectory_id(value: Any, known: Callable[[int], bool]) -> int:
    """A plan id this participant was shown (``known(id)`` asks the store whether it is theirs)."""
    out = _integer(value, "trajectory_id")
    if not known(out):
        raise UnknownTrajectoryError("trajectory_id", f"no trajectory {out} was shown to this participant")
    return out


def check_tlx(answers: Any) -> dict[str, float]:
    """All six NASA-TLX scales, each a number from 0 to 100, nothing else.

    Any value in the range is kept (not only the paper form's 5-point marks): the GUI's sliders
    step by 5, but a lab may collect the continuous scale.
    """
    if not isinstance(answers, Mapping):
        raise InvalidSessionInputError(
            "tlx", f"expected an object with {', '.join(TLX_SCALES)}, got {type(answers).__name__}"
        )
    unknown = sorted(set(answers) - set(TLX_SCALES))
    if unknown:
        raise InvalidSessionInputError(f"tlx.{unknown[0]}", f"unknown scale (scales: {', '.join(TLX_SCALES)})")
    missing = [k for k in TLX_SCALES if k not in answers]
    if missing:
        raise InvalidSessionInputError(f"tlx.{missing[0]}", f"missing (unanswered: {', '.join(missing)})")
    out = {}
    for key in TLX_SCALES:
        v = answers[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise InvalidSessionInputError(f"tlx.{key}", f"expected a number from 0 to 100, got {v!r}")
        if not TLX_MIN <= v <= TLX_MAX:
            raise InvalidSessionInputError(f"tlx.{key}", f"must be between 0 and 100, got {v}")
        out[key] = float(v)
    return out


def as_context(value: Any) -> Context:
    """A scene from a scenario name, a :class:`Context` or a context's JSON object."""
    try:
        if isinstance(value, Context):
            return value
        if isinstance(value, str):
            return load_scenario(value)
        if isinstance(value, Mapping):
            return Context.from_dict(value)
    except InvalidInputError as exc:
        raise InvalidSessionInputError(exc.field, exc.problem) from None
    raise InvalidSessionInputError("scenario", f"expected a scenario name or a context, got {type(value).__name__}")


def check_open_arguments(db_path: Any, mode: Any, executor: Any, feature_set: Any) -> None:
    """The settings of :meth:`TeachingSession.open` besides the participant ID, each named if unusable."""
    if not isinstance(db_path, str | os.PathLike):
        raise InvalidSessionInputError("db_path", f"expected a file path, got {type(db_path).__name__}")
    if mode is not None and mode not in MODES:
        raise InvalidSessionInputError("mode", f"must be 'study' or 'free', got {mode!r}")
    if executor is not None and not callable(executor):
        raise InvalidSessionInputError("executor", "must be a function executor(context, trajectory)")
    if feature_set is not None and feature_set not in planner.FEATURE_SETS:
        raise InvalidSessionInputError(
            "feature_set", f"must be one of {', '.join(planner.FEATURE_SETS)}, got {feature_set!r}"
        )


def check_demonstration_kind(kind: Any, step: Step, progress: Progress) -> None:
    """``kind`` is one of :data:`planner.learning.incremental.PARTS` and one that ``step`` takes."""
    if kind not in PARTS:
        raise InvalidSessionInputError("kind", f"must be one of {', '.join(PARTS)}, got {kind!r}")
    if kind not in demo_kinds(step):
        raise ProtocolError(
            step.id,
            f"this step takes {' or '.join(demo_kinds(step))} demonstrations, not {kind!r}",
            allowed_actions(step, progress),
        )


def check_rating_target(p: ParticipantRecord, progress: Progress, plan_id: int, statement: str) -> None:
    """A rating asks a statement of this step, and in the study only about the plan shown, once."""
    if statement not in progress.statements:
        raise InvalidSessionInputError(
            "statement", f"unknown statement {statement!r} here (rate: {'; '.join(progress.statements)})"
        )
    if p.mode == "study":
        if plan_id != p.plan_id:
            raise ProtocolError(p.step.id, f"rate the trajectory shown now (id {p.plan_id}), not {plan_id}", ["rate"])
        if statement in progress.rated:
            raise ProtocolError(p.step.id, f"{statement!r} was already rated for trajectory {plan_id}", ["rate"])


def check_choice(value: Any, offered: tuple[str, ...], field: str) -> str:
    """``value`` exactly as one of the options the page ``offered`` (a forged one is refused).

    Example:
        >>> check_choice("2×", ("1×", "2×", "4×"), "execution speed")
        '2×'
    """
    if not isinstance(value, str) or value not in offered:
        raise InvalidSessionInputError(field, f"must be one of {', '.join(offered)}, got {value!r}")
    return value


def check_scene(context: Context) -> Context:
    """An edited scene whose points lie within :data:`SCENE_EXTENT_M` of the robot base, the
    obstacle not wholly under the table and at most :data:`OBSTACLE_RADIUS_MAX_M` in radius.

    Example:
        >>> check_scene(load_scenario("scenario-1")).name
        'scenario-1'
    """
    base, table = context.robot_base, context.table_height
    for field, point in (("start", context.start), ("goal", context.goal), ("obstacle", context.obstacle_center)):
        if float(np.linalg.norm(point - base)) > SCENE_EXTENT_M:
            raise InvalidSessionInputError(
                field, f"must lie within {SCENE_EXTENT_M} m of the robot base, got {np.round(point, 3).tolist()} m"
            )
    radius = context.obstacle_radius
    if not 0.0 < radius <= OBSTACLE_RADIUS_MAX_M:
        raise InvalidSessionInputError(
            "obstacle.radius", f"must be between 0 and {OBSTACLE_RADIUS_MAX_M} m, got {radius}"
        )
    if context.obstacle_center[2] < table - radius:
        raise InvalidSessionInputError(
            "obstacle",
            f"must not lie wholly under the table (z ≥ {table - radius:.3f} m), got z = "
            f"{context.obstacle_center[2]:.3f} m",
        )
    return context
