"""A study as a file: TOML validated into typed structures, checked, and expanded into each
participant's steps in their counterbalanced order.

``load_study(path)`` reads and checks a file (a mistake is one :class:`StudyFileError` naming the
key path); ``participant_steps(study, number)`` gives participant ``number``'s conditions and
steps; ``paper_study()`` is the paper's study shipped as ``studies/paper.toml``.

Example:
    >>> study = paper_study()
    >>> conditions, steps = participant_steps(study, 0)
    >>> conditions, steps[1].id, len(steps)
    (('paper',), 'e1-scenario-1-path', 14)
"""

from __future__ import annotations

from functools import cache

from app.domain.exceptions import StudyFileError
from app.domain.study_file.design import (
    design_conditions,
    latin_orders,
    participant_conditions,
    presentation_order,
    training_scene,
)
from app.domain.study_file.load import load_study, parse_study
from app.domain.study_file.locate import paper_study_path, studies_dir
from app.domain.study_file.schema import StudyFile, json_schema
from app.domain.study_file.steps import DONE, Step, build_steps


@cache
def paper_study() -> StudyFile:
    """The paper's study, read once."""
    return load_study(paper_study_path())


def participant_steps(study: StudyFile, number: int) -> tuple[tuple[str, ...], tuple[Step, ...]]:
    """(the conditions, in order; the steps) of participant ``number`` (0, 1, … in sign-in order)."""
    conditions = participant_conditions(study, number)
    return conditions, build_steps(study, conditions)


__all__ = [
    "DONE",
    "Step",
    "StudyFile",
    "StudyFileError",
    "build_steps",
    "design_conditions",
    "json_schema",
    "latin_orders",
    "load_study",
    "paper_study",
    "paper_study_path",
    "parse_study",
    "participant_conditions",
    "participant_steps",
    "presentation_order",
    "studies_dir",
    "training_scene",
]
