"""A study file's parts as the steps one participant walks through, in order.

Each part gives one step, or one per scene (and per demonstration mode, for a teaching block);
its id is a template in which ``{scene}``, ``{mode}`` and ``{condition}`` are filled in, and its
instructions may say ``{demonstrations}``. Consecutive parts about the learned robot whose
condition is ``"each"`` repeat together once per condition of the participant, in their order.
A final ``done`` step closes every study.

Example:
    >>> import msgspec
    >>> from app.domain.study_file.schema import StudyFile
    >>> study = msgspec.convert({"title": "t", "scenes": {"a": {"builtin": "scenario-1"}},
    ...     "conditions": {"c": {}}, "parts": [{"kind": "teaching", "id": "{mode}-{scene}", "scenes": ["a"]}]},
    ...     StudyFile)
    >>> [(s.id, s.kind) for s in build_steps(study, ("c",))]
    [('path-a', 'path'), ('velocity-a', 'velocity'), ('done', 'done')]
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from app.domain.study_file.schema import (
    EvaluationBlock,
    FreeText,
    GeneralisationBlock,
    InstructionsPage,
    LikertQuestionnaire,
    StudyFile,
    SusQuestionnaire,
    TeachingBlock,
    TlxQuestionnaire,
)

DONE = "done"  # the id and kind of the step that closes every study
# part type -> the kind of its steps (a teaching block's steps take their mode's kind instead)
_KINDS: dict[type, str] = {
    InstructionsPage: "instructions",
    GeneralisationBlock: "review",
    EvaluationBlock: "rate",
    LikertQuestionnaire: "likert",
    TlxQuestionnaire: "tlx",
    SusQuestionnaire: "sus",
    FreeText: "free-text",
}


@dataclass(frozen=True)
class Step:
    """One protocol step: ``kind`` selects its rules, ``scenario`` is fixed unless ``None``.

    ``experiment`` is the part's group, ``condition`` the condition it is taught or rated in,
    ``title`` the file's own title (None: the page's wording for the kind), ``statements`` the
    Likert statements it asks about each trajectory.

    Example:
        >>> step = Step(id="e1-tlx", kind="tlx", experiment="experiment-1", scenario=None, instructions="")
        >>> step.condition, step.title, step.statements
        (None, None, ())
    """

    id: str
    kind: str  # familiarisation | path | velocity | review | tlx | ground-truth | rate | done | free | …
    experiment: str | None
    scenario: str | None
    instructions: str
    condition: str | None = None
    title: str | None = None
    statements: tuple[str, ...] = ()

    @property
    def fixed_scenario(self) -> str:
        """The scenario this step fixes; asking a step that fixes none is a bug."""
        if self.scenario is None:
            raise ValueError(f"step {self.id!r} fixes no scenario")
        return self.scenario


def build_steps(study: StudyFile, conditions: tuple[str, ...]) -> tuple[Step, ...]:
    """The steps of a participant who meets ``conditions`` in this order, ``done`` last."""
    return tuple(step for _, step in expand(study, conditions))


def expand(study: StudyFile, conditions: tuple[str, ...]) -> list[tuple[int, Step]]:
    """(index of the part in ``study.parts``, step) for each step of :func:`build_steps`."""
    out: list[tuple[int, Step]] = []
    run: list[int] = []  # consecutive parts repeated per condition

    def flush() -> None:
        for condition in conditions:
            out.extend((i, s) for i in run for s in _part_steps(study, study.parts[i], condition))
        run.clear()

    for i, part in enumerate(study.parts):
        condition = getattr(part, "condition", None)
        if condition == "each":
            run.append(i)
            continue
        flush()
        if condition is None or condition in conditions:
            out.extend((i, s) for s in _part_steps(study, part, condition))
    flush()
    out.append((len(study.parts), Step(id=DONE, kind=DONE, experiment=None, scenario=None, instructions=study.closing)))
    return out


def _part_steps(study: StudyFile, part: Any, condition: str | None) -> list[Step]:
    items = getattr(part, "items", [])
    common = {
        "experiment": part.group,
        "condition": condition,
        "title": part.title,
        "statements": tuple(study.items[name].statement for name in items),
    }
    scenes: list[str | None] = list(getattr(part, "scenes", [None]))
    if isinstance(part, TeachingBlock):
        if part.given is not None:
            kinds = ["ground-truth"]
        else:
            kinds = list(
                part.modes or study.conditions[condition or next(iter(study.conditions))].teaching.demonstration
            )
    else:
        kinds = [_KINDS.get(type(part), "familiarisation")]
    fill = {"condition": condition or "", "demonstrations": str(getattr(part, "demonstrations", ""))}
    return [
        Step(
            id=_fill(part.id, scene=scene or "", mode=kind, **fill),
            kind=kind,
            scenario=scene,
            instructions=_fill(part.instructions, scene=scene or "", mode=kind, **fill),
            **common,
        )
        for scene in scenes
        for kind in kinds
    ]


def _fill(template: str, **values: str) -> str:
    """``template`` with each ``{name}`` of ``values`` replaced (other braces are left as written)."""
    for name, value in values.items():
        template = template.replace("{" + name + "}", value)
    return template
