"""The study protocol of the paper's user study as a state machine the UI follows.

Steps, in order: familiarisation; experiment 1 (free preferences: a path and a separate velocity
demonstration in scenario 1, then per scenario plan → execute → three Likert items, corrective
path demonstrations until satisfied, then NASA-TLX); experiment 2 (predefined preferences: four
ground-truth demonstrations per scenario, training on the mean of scenario 1 or 3, then per
scenario three trajectories — optimised and two dummies, counterbalanced — each rated once).

The steps, statements, scenarios, counts and dummies are the data of ``studies/paper.toml``
(read by :mod:`app.domain.study_file`); this module keeps the rules of each step kind. It is pure:
it says which actions a step allows given its progress; the session does them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from app import ui_labels
from app.domain import study_file
from app.domain.study_file.schema import EvaluationBlock, GeneralisationBlock, TeachingBlock
from planner.learning import PARTS  # the demonstration kinds: which reward part a demonstration teaches
from planner.reward import DUMMY_KINDS, PREFERENCES

Step = study_file.Step  # one protocol step (built from a study file's parts)

# The paper's study is studies/paper.toml: its scenes, statements and counts are read from there.
PAPER = study_file.paper_study()
_REVIEW = next(p for p in PAPER.parts if isinstance(p, GeneralisationBlock))
_GROUND_TRUTH = next(p for p in PAPER.parts if isinstance(p, TeachingBlock) and p.given is not None)
_RATE = next(p for p in PAPER.parts if isinstance(p, EvaluationBlock))

SCENARIOS = tuple(PAPER.scenes)
E1_STATEMENTS = tuple(PAPER.items[name].statement for name in _REVIEW.items)
E2_STATEMENTS = tuple(PAPER.items[name].statement for name in _RATE.items)
TLX_SCALES = tuple(ui_labels.TLX_SCALES)  # the NASA-TLX answers' keys, in the questionnaire's order
LIKERT_MIN, LIKERT_MAX = ui_labels.LIKERT_MIN, ui_labels.LIKERT_MAX
GROUND_TRUTH_PER_SCENARIO = _GROUND_TRUTH.demonstrations
REVIEW_TIME_LIMIT_S = 60.0 * (_REVIEW.minutes or 0.0)  # corrections allowed per scenario (paper: 10 minutes)
ACTIONS = ("set_scenario", "demonstrate", "plan", "execute", "rate", "submit_tlx", "advance")

# the dummies of the paper's Fig. "trajs" (named in paper.toml; the store and export write these names,
# ``prefteach study`` drops the dash) -> the planner's dummy kind that breaks the one preference it drops
_BREAKS = {broken: kind for kind, broken in DUMMY_KINDS.items()}
DUMMY_SOURCES = {
    m.name: _BREAKS[next(p for p in PREFERENCES if p not in (m.keeps or ()))]
    for m in _RATE.motions
    if m.kind == "dummy"
}
PRESENTED = tuple(m.name for m in _RATE.motions)


@dataclass(frozen=True)
class Progress:
    """What has happened in the current step (read back from the store by the session).

    ``rated`` are the statements answered for the current plan, ``statements`` those the step
    asks; ``ground_truth`` and ``shown`` count the step's ground-truth demonstrations and plans.

    Example:
        >>> review = find_step("study", "e1-scenario-1-review")
        >>> watched = Progress(has_plan=True, executed=True, statements=E1_STATEMENTS)
        >>> allowed_actions(review, watched)
        ['execute', 'rate']
        >>> rated = Progress(has_plan=True, executed=True, statements=E1_STATEMENTS, rated=frozenset(E1_STATEMENTS))
        >>> rated.ratings_complete, allowed_actions(review, rated)
        (True, ['demonstrate', 'execute', 'advance'])
    """

    has_plan: bool = False
    executed: bool = False
    unexecutable: bool = False  # the arm refused the current plan: it cannot be watched, only corrected
    rated: frozenset[str] = field(default_factory=frozenset)
    statements: tuple[str, ...] = ()
    ground_truth: int = 0
    shown: int = 0

    @property
    def ratings_complete(self) -> bool:
        return self.has_plan and set(self.statements) <= self.rated


STUDY_STEPS = study_file.participant_steps(PAPER, 0)[1]  # the same steps for every participant
FREE_STEPS = (
    Step(
        id="free-play",
        kind="free",
        experiment=None,
        scenario=None,
        instructions="Free play: pick any scenario, demonstrate, learn, plan, execute and rate in any order.",
    ),
)
MODES = {"study": STUDY_STEPS, "free": FREE_STEPS}


def steps_for(mode: str) -> tuple[Step, ...]:
    """The step sequence of a session mode (``"study"`` or ``"free"``)."""
    return MODES[mode]


def find_step(mode: str, step_id: str) -> Step:
    """The step with ``step_id`` in ``mode`` (a stored id unknown to this version is a bug)."""
    for step in MODES[mode]:
        if step.id == step_id:
            return step
    raise KeyError(f"step {step_id!r} is not part of the {mode} protocol")


def next_step(mode: str, step_id: str) -> Step:
    """The step after ``step_id`` (the last step is final)."""
    steps = MODES[mode]
    i = [s.id for s in steps].index(step_id)
    return steps[min(i + 1, len(steps) - 1)]


def allowed_actions(step: Step, progress: Progress) -> list[str]:
    """Actions the participant may take now, in :data:`ACTIONS` order."""
    kind = step.kind
    if kind in ("free", "familiarisation"):
        allowed = {"set_scenario", "demonstrate", "plan", "execute", "advance"}
        if kind == "free":
            allowed |= {"rate", "submit_tlx"}
            allowed.discard("advance")
        if not progress.has_plan:
            allowed.discard("execute")
    elif kind in ("path", "velocity"):
        allowed = {"demonstrate"}
    elif kind == "review":
        if not progress.has_plan:
            allowed = {"plan"}
        elif not progress.executed:
            allowed = {"execute", "demonstrate"} if progress.unexecutable else {"execute"}
        elif not progress.ratings_complete:
            allowed = {"execute", "rate"}
        else:
            allowed = {"execute", "demonstrate", "advance"}
    elif kind == "tlx":
        allowed = {"submit_tlx"}
    elif kind == "ground-truth":
        allowed = {"demonstrate"}
    elif kind == "rate":
        if not progress.has_plan or progress.ratings_complete:
            allowed = {"plan"}
        elif not progress.executed:
            allowed = {"execute"}
        else:
            allowed = {"execute", "rate"}
    else:  # done
        allowed = set()
    return [a for a in ACTIONS if a in allowed]


def demo_kinds(step: Step) -> tuple[str, ...]:
    """Demonstration kinds the step accepts (corrections in experiment 1 are path-only)."""
    return {"path": ("path",), "velocity": ("velocity",), "review": ("path",), "ground-truth": ("path", "both")}.get(
        step.kind, PARTS
    )


def demo_purpose(step: Step) -> str:
    """What a demonstration in this step is for; practice and ground truth are stored, not learned."""
    return {
        "familiarisation": "practice",
        "path": "training",
        "velocity": "training",
        "review": "correction",
        "ground-truth": "ground_truth",
    }.get(step.kind, "free")


def statements(step: Step) -> tuple[str, ...]:
    """Likert statements asked about each trajectory in this step."""
    if step.kind == "free":
        return E1_STATEMENTS + E2_STATEMENTS
    return step.statements


def training_scenario(number: int) -> str:
    """Experiment 2 trains on scenario 1 for even participant numbers, scenario 3 for odd ones."""
    return study_file.training_scene(_GROUND_TRUTH.train_on or list(SCENARIOS), number)


def presentation_order(number: int, scenario: str) -> tuple[str, ...]:
    """The counterbalanced order of ``PRESENTED`` for one participant and scenario.

    Rows of a Latin square rotated by participant number, so the order differs in every scenario
    and each trajectory is shown first, second and third once per participant; the square
    alternates every two participants so it is crossed with the training scenario. Every 12
    participants, each of the six orders occurs equally often in each scenario.
    """
    return study_file.presentation_order(PRESENTED, number, SCENARIOS.index(scenario))
