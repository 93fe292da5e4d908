"""The study file's format: typed msgspec structures that a TOML study file decodes into.

The JSON Schema shipped as ``studies/study.schema.json`` is generated from these structures
(:func:`json_schema`), so the format has one source. Lengths are metres, times minutes, Likert
scales a number of points (answers 1..scale). Checks that need more than one key (a part naming
an unknown scene, a within design of one condition, an unreachable scene) are in ``checks``.

Example:
    >>> import msgspec
    >>> doc = {"title": "t", "scenes": {"a": {"builtin": "scenario-1"}}, "conditions": {"c": {}},
    ...        "parts": [{"kind": "familiarisation", "id": "intro"}]}
    >>> study = msgspec.convert(doc, StudyFile)
    >>> study.parts[0].id, study.conditions["c"].teaching.demonstration
    ('intro', ['path', 'velocity'])
"""

from __future__ import annotations

import json
from typing import Literal

import msgspec

from app import ui_labels

Vector = tuple[float, float, float]
DemoKind = Literal["path", "velocity", "both"]


class _Strict(msgspec.Struct, forbid_unknown_fields=True, frozen=True, kw_only=True):
    """Base of every structure: an unknown key is an error, not silently ignored."""


class Obstacle(_Strict, frozen=True, kw_only=True):
    """A spherical obstacle: centre (m, world frame) and radius (m)."""

    center: Vector
    radius: float


class Scene(_Strict, frozen=True, kw_only=True):
    """A named scene: a built-in scenario's name, or its own context (start, goal, obstacle, table)."""

    builtin: str | None = None
    start: Vector | None = None
    goal: Vector | None = None
    obstacle: Obstacle | None = None
    table_height: float = 0.0
    robot_base: Vector = (0.0, 0.0, 0.0)


class Teaching(_Strict, frozen=True, kw_only=True):
    """The teaching modes a condition offers: demonstration kinds (in the order taught), the speed
    sliders in velocity demonstrations, comparison questions and corrections during execution."""

    demonstration: list[DemoKind] = msgspec.field(default_factory=lambda: ["path", "velocity"])
    sliders: bool = True
    questions: bool = False
    corrections_during_execution: bool = False


class Condition(_Strict, frozen=True, kw_only=True):
    """What varies between conditions: the learner and feature set (None: the server's default) and
    the teaching modes."""

    learner: str | None = None
    features: str | None = None
    teaching: Teaching = msgspec.field(default_factory=Teaching)


class Design(_Strict, frozen=True, kw_only=True):
    """Within subjects (each participant meets every condition, in a balanced Latin square's order)
    or between subjects (each participant gets one condition, balanced over the roster)."""

    kind: Literal["within", "between"]
    conditions: list[str] | None = None  # None: every condition of the file, in the file's order


class LikertItem(_Strict, frozen=True, kw_only=True):
    """One Likert statement with its scale (points; answers 1..scale) and the words at its ends."""

    statement: str
    scale: int = ui_labels.LIKERT_MAX  # the app's 7-point agreement scale
    anchors: tuple[str, str] = ("Strongly disagree", "Strongly agree")


class GivenPreferences(_Strict, frozen=True, kw_only=True):
    """Preferences a participant is told to demonstrate; ``keeps`` names the planner's preferences
    (close_side, far_from_obstacle, high) the text asks for."""

    text: str
    keeps: list[str]


class Motion(_Strict, frozen=True, kw_only=True):
    """One motion an evaluation block shows: the learned plan, a dummy keeping a named subset of the
    given preferences, or a baseline (dmp, phi)."""

    name: str
    kind: Literal["learned", "dummy", "baseline"]
    keeps: list[str] | None = None
    baseline: Literal["dmp", "phi"] | None = None


class _Part(_Strict, tag_field="kind", frozen=True, kw_only=True):
    """Fields every part has: its step id (``{scene}``, ``{mode}``, ``{condition}`` filled in per
    step), the group it belongs to (e.g. an experiment), and the title and instructions it shows."""

    id: str
    group: str | None = None
    title: str | None = None  # None: the web page's wording for the step's kind
    instructions: str = ""


class _ConditionPart(_Part, frozen=True, kw_only=True):
    """A part about the learned robot: ``"each"`` repeats it for each of the participant's
    conditions (consecutive such parts repeat together), or it names one condition."""

    condition: str = "each"


class Familiarisation(_Part, tag="familiarisation", frozen=True, kw_only=True):
    """Free practice with the arm: nothing is learned."""


class InstructionsPage(_Part, tag="instructions", frozen=True, kw_only=True):
    """A page of the researcher's own text; the participant reads it and continues."""


class TeachingBlock(_ConditionPart, tag="teaching", frozen=True, kw_only=True):
    """Demonstrations in each scene: one step per scene and mode (default: the condition's modes).
    With ``given`` the participant demonstrates the told preferences ``demonstrations`` times per
    scene, and the robot trains on the mean of one of ``train_on`` (alternating by participant)."""

    scenes: list[str]
    modes: list[DemoKind] | None = None
    given: str | None = None
    demonstrations: int = 1
    train_on: list[str] | None = None


class GeneralisationBlock(_ConditionPart, tag="generalisation", frozen=True, kw_only=True):
    """Per scene: plan, execute, rate ``items``; correct it until satisfied, or at most
    ``feedbacks`` corrections or ``minutes`` minutes."""

    scenes: list[str]
    items: list[str]
    corrections: bool = True
    feedbacks: int | None = None
    minutes: float | None = None


class EvaluationBlock(_ConditionPart, tag="evaluation", frozen=True, kw_only=True):
    """Per scene: show each motion once, in counterbalanced order, and have it rated on ``items``."""

    scenes: list[str]
    motions: list[Motion]
    items: list[str]


class LikertQuestionnaire(_ConditionPart, tag="likert", frozen=True, kw_only=True):
    """A page of Likert items (names of the file's ``items``)."""

    items: list[str]


class TlxQuestionnaire(_ConditionPart, tag="tlx", frozen=True, kw_only=True):
    """The six NASA-TLX workload scales (0..100)."""


class SusQuestionnaire(_ConditionPart, tag="sus", frozen=True, kw_only=True):
    """The ten-item System Usability Scale (Brooke 1996)."""


class FreeText(_ConditionPart, tag="free-text", frozen=True, kw_only=True):
    """One open question answered in the participant's own words."""

    prompt: str


Part = (
    Familiarisation
    | InstructionsPage
    | TeachingBlock
    | GeneralisationBlock
    | EvaluationBlock
    | LikertQuestionnaire
    | TlxQuestionnaire
    | SusQuestionnaire
    | FreeText
)


class StudyFile(_Strict, frozen=True, kw_only=True):
    """A whole study: its title, scenes, conditions, design, Likert items, given preferences, the
    parts in the order participants meet them, and the closing text of the final step."""

    title: str
    scenes: dict[str, Scene]
    conditions: dict[str, Condition]
    parts: list[Part]
    design: Design | None = None  # required once there are two conditions
    items: dict[str, LikertItem] = msgspec.field(default_factory=dict)
    given: dict[str, GivenPreferences] = msgspec.field(default_factory=dict)
    closing: str = ""


def json_schema() -> str:
    """The JSON Schema of :class:`StudyFile`, as the text committed in ``studies/study.schema.json``."""
    return json.dumps(msgspec.json.schema(StudyFile), indent=2, sort_keys=True) + "\n"


if __name__ == "__main__":  # python -m app.domain.study_file.schema > studies/study.schema.json
    print(json_schema(), end="")
