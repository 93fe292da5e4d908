"""The checks a study file needs beyond its keys' types: names that must exist, counts, reach.

Each failure is one :class:`StudyFileError` naming the key path. A scene's start and goal are
refused exactly where the planner would refuse to plan them (``planner.model.require_reachable``),
so a study never reaches a participant with a task the arm cannot do.

Example:
    >>> from app.domain.study_file.schema import Design
    >>> try:
    ...     _check_design(Design(kind="within", conditions=["a"]), {"a": None}, "s.toml")
    ... except StudyFileError as error:
    ...     print(error.key, "|", error.problem)
    design.conditions | a within design needs at least 2 conditions, got 1
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import planner
from app.domain.exceptions import StudyFileError
from app.domain.study_file.design import design_conditions
from app.domain.study_file.schema import (
    Design,
    EvaluationBlock,
    GeneralisationBlock,
    LikertQuestionnaire,
    Scene,
    StudyFile,
    TeachingBlock,
)
from app.domain.study_file.steps import expand
from planner.model import require_reachable
from planner.reward import DUMMY_KINDS, PREFERENCES


def check_study(study: StudyFile, path: str) -> None:
    """Raise the first problem of ``study`` (read from ``path``) as a StudyFileError."""
    for key, names in (("scenes", study.scenes), ("conditions", study.conditions), ("parts", study.parts)):
        if not names:
            raise StudyFileError(path, key, f"is empty; a study needs at least one of its {key}")
    for name, scene in study.scenes.items():
        _check_scene(scene, f"scenes.{name}", path)
    for name, condition in study.conditions.items():
        key = f"conditions.{name}"
        if "," in name:  # a participant's order is stored as the names joined by commas
            raise StudyFileError(path, key, "a condition's name may not hold a comma; rename it")
        _one_of(condition.learner, planner.LEARNERS, f"{key}.learner", path)
        _one_of(condition.features, planner.FEATURE_SETS, f"{key}.features", path)
        _unique(condition.teaching.demonstration, f"{key}.teaching.demonstration", path, empty_ok=False)
        for mode in ("questions", "corrections_during_execution"):
            if getattr(condition.teaching, mode):
                raise StudyFileError(path, f"{key}.teaching.{mode}", "is not available yet; set it to false")
    if study.design is not None:
        _check_design(study.design, study.conditions, path)
    elif len(study.conditions) > 1:
        raise StudyFileError(path, "design", f"is required with {len(study.conditions)} conditions (within or between)")
    for name, item in study.items.items():
        if item.scale < 2:
            raise StudyFileError(
                path, f"items.{name}.scale", f"a Likert scale needs at least 2 points, got {item.scale}"
            )
    for name, given in study.given.items():
        _known(
            _unique(given.keeps, f"given.{name}.keeps", path, empty_ok=False), PREFERENCES, f"given.{name}.keeps", path
        )
    for i, part in enumerate(study.parts):
        _check_part(part, study, f"parts[{i}]", path)
    _check_step_ids(study, path)


def _check_step_ids(study: StudyFile, path: str) -> None:
    names = design_conditions(study)
    together = study.design is not None and study.design.kind == "within"
    for conditions in [names] if together else [(name,) for name in names]:
        seen: set[str] = set()
        for i, step in expand(study, conditions):
            if step.id in seen:
                key = f"parts[{i}].id" if i < len(study.parts) else "parts"
                raise StudyFileError(
                    path, key, f"gives step id {step.id!r} twice; put {{scene}}, {{mode}} or {{condition}} in the id"
                )
            seen.add(step.id)


def _check_scene(scene: Scene, key: str, path: str) -> None:
    if scene.builtin is not None:
        if scene.start is not None or scene.goal is not None or scene.obstacle is not None:
            raise StudyFileError(path, key, "gives both builtin and its own start/goal/obstacle; keep one")
        _one_of(scene.builtin, planner.scenario_names(), f"{key}.builtin", path)
        return
    doc: dict[str, Any] = {"table_height": scene.table_height, "robot_base": list(scene.robot_base)}
    for name in ("start", "goal", "obstacle"):
        value = getattr(scene, name)
        if value is None:
            raise StudyFileError(path, f"{key}.{name}", "is required for a scene that names no builtin scenario")
        doc[name] = list(value) if name != "obstacle" else {"center": list(value.center), "radius": value.radius}
    try:
        context = planner.Context.from_dict(doc)
    except planner.InvalidContextError as exc:
        raise StudyFileError(path, f"{key}.{exc.field}", exc.problem) from None
    try:
        require_reachable(context)  # the planner's own refusal: a scene it would refuse to plan is refused here
    except planner.UnreachableContextError as exc:
        raise StudyFileError(path, f"{key}.{exc.field}", exc.problem) from None


def _check_design(design: Design, conditions: Mapping[str, object], path: str) -> None:
    names = design.conditions if design.conditions is not None else list(conditions)
    _known(_unique(names, "design.conditions", path, empty_ok=False), conditions, "design.conditions", path)
    if len(names) < 2:
        raise StudyFileError(
            path, "design.conditions", f"a {design.kind} design needs at least 2 conditions, got {len(names)}"
        )


def _check_part(part: Any, study: StudyFile, key: str, path: str) -> None:
    condition = getattr(part, "condition", "each")
    if condition != "each":
        _one_of(condition, study.conditions, f"{key}.condition", path)
    if hasattr(part, "scenes"):
        _known(_unique(part.scenes, f"{key}.scenes", path, empty_ok=False), study.scenes, f"{key}.scenes", path)
    if isinstance(part, GeneralisationBlock | EvaluationBlock | LikertQuestionnaire):
        _known(_unique(part.items, f"{key}.items", path, empty_ok=False), study.items, f"{key}.items", path)
    if isinstance(part, TeachingBlock):
        _check_teaching(part, study, key, path)
    if isinstance(part, GeneralisationBlock):
        for name in ("feedbacks", "minutes"):
            if (value := getattr(part, name)) is not None and value <= 0:
                raise StudyFileError(path, f"{key}.{name}", f"must be positive, got {value}")
    if isinstance(part, EvaluationBlock):
        _check_motions(part, key, path)


def _check_teaching(part: TeachingBlock, study: StudyFile, key: str, path: str) -> None:
    if part.demonstrations < 1:
        raise StudyFileError(path, f"{key}.demonstrations", f"must be at least 1, got {part.demonstrations}")
    if part.given is None:
        for name in ("train_on",):
            if getattr(part, name) is not None:
                raise StudyFileError(
                    path, f"{key}.{name}", "only a block with given preferences trains on chosen scenes"
                )
        if part.modes is not None:
            _unique(part.modes, f"{key}.modes", path, empty_ok=False)
        return
    _one_of(part.given, study.given, f"{key}.given", path)
    if part.modes is not None:
        raise StudyFileError(
            path, f"{key}.modes", "a block with given preferences takes path or both demonstrations; drop modes"
        )
    if part.train_on is not None:
        _known(_unique(part.train_on, f"{key}.train_on", path, empty_ok=False), part.scenes, f"{key}.train_on", path)


def _check_motions(part: EvaluationBlock, key: str, path: str) -> None:
    _unique([m.name for m in part.motions], f"{key}.motions", path, empty_ok=False)
    for j, motion in enumerate(part.motions):
        where = f"{key}.motions[{j}]"
        if motion.kind == "dummy":
            if motion.keeps is None:
                raise StudyFileError(path, f"{where}.keeps", "a dummy names the given preferences it keeps")
            _known(_unique(motion.keeps, f"{where}.keeps", path, empty_ok=True), PREFERENCES, f"{where}.keeps", path)
            broken = [p for p in PREFERENCES if p not in motion.keeps]
            if len(broken) != 1 or broken[0] not in DUMMY_KINDS.values():
                raise StudyFileError(path, f"{where}.keeps", "a dummy keeps all but one of: " + ", ".join(PREFERENCES))
        elif motion.kind == "baseline":
            raise StudyFileError(path, f"{where}.kind", "baseline motions are not available in a study yet")
        elif motion.keeps is not None or motion.baseline is not None:
            raise StudyFileError(path, where, "a learned motion takes neither keeps nor baseline")


def _unique(names: Sequence[str], key: str, path: str, *, empty_ok: bool) -> Sequence[str]:
    if not names and not empty_ok:
        raise StudyFileError(path, key, "is empty; name at least one")
    seen = [n for i, n in enumerate(names) if n in names[:i]]
    if seen:
        raise StudyFileError(path, key, f"names {seen[0]!r} twice; every name must be unique")
    return names


def _known(names: Iterable[str], allowed: Iterable[str], key: str, path: str) -> None:
    for name in names:
        _one_of(name, allowed, key, path)


def _one_of(name: str | None, allowed: Iterable[str], key: str, path: str) -> None:
    options = list(allowed)
    if name is not None and name not in options:
        raise StudyFileError(path, key, f"{name!r} is unknown (known: {', '.join(options) or 'none'})")
