"""The study protocol of the paper's user study as a state machine the UI follows.

Steps, in order: familiarisation; experiment 1 (free preferences: a path and a separate velocity
demonstration in scenario 1, then per scenario plan → execute → three Likert items, corrective
path demonstrations until satisfied, then NASA-TLX); experiment 2 (predefined preferences: four
ground-truth demonstrations per scenario, training on the mean of scenario 1 or 3, then per
scenario three trajectories — optimised and two dummies, counterbalanced — each rated once).

This module is pure: it says which actions a step allows given its progress; the session does them.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from app import ui_labels
from planner.learning import PARTS  # the demonstration kinds: which reward part a demonstration teaches

SCENARIOS = ("scenario-1", "scenario-2", "scenario-3")

E1_STATEMENTS = (
    "The robot accomplished the task well",
    "The robot understood my path preferences",
    "The robot understood my motion preferences",
)
E2_STATEMENTS = ("The robot adhered to the demonstrated preferences",)
TLX_SCALES = tuple(ui_labels.TLX_SCALES)  # the NASA-TLX answers' keys, in the questionnaire's order
LIKERT_MIN, LIKERT_MAX = ui_labels.LIKERT_MIN, ui_labels.LIKERT_MAX
GROUND_TRUTH_PER_SCENARIO = 4  # the paper collected four demonstrations per scenario
REVIEW_TIME_LIMIT_S = 600.0  # the paper allowed corrections for at most 10 minutes per scenario
ACTIONS = ("set_scenario", "demonstrate", "plan", "execute", "rate", "submit_tlx", "advance")

# the two dummies of the paper's Fig. "trajs": each breaks one predefined preference. The one
# definition of their names: the store and export write these; ``prefteach study`` drops the dash.
DUMMY_SOURCES = {"dummy-1": "low", "dummy-2": "far_side"}
PRESENTED = ("optimized", *DUMMY_SOURCES)
# two 3×3 Latin squares over PRESENTED: within one participant every trajectory takes every position once
_SQUARES = tuple(
    tuple(tuple(PRESENTED[i] for i in row) for row in square)
    for square in (((0, 1, 2), (1, 2, 0), (2, 0, 1)), ((0, 2, 1), (2, 1, 0), (1, 0, 2)))
)


@dataclass(frozen=True)
class Step:
    """One protocol step: ``kind`` selects its rules, ``scenario`` is fixed unless ``None``.

    Example:
        >>> review = find_step("study", "e1-scenario-2-review")
        >>> review.kind, review.experiment, review.fixed_scenario
        ('review', 'experiment-1', 'scenario-2')
        >>> find_step("study", "e1-tlx").scenario is None   # the questionnaire is about no one scenario
        True
    """

    id: str
    kind: str  # familiarisation | path | velocity | review | tlx | ground-truth | rate | done | free
    experiment: str | None
    scenario: str | None
    instructions: str

    @property
    def fixed_scenario(self) -> str:
        """The scenario this step fixes; asking a step that fixes none is a bug."""
        if self.scenario is None:
            raise ValueError(f"step {self.id!r} fixes no scenario")
        return self.scenario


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


_EACH = "{scenario}"  # a row whose scenario is this is one step per scenario, its id formatted with the name
_STUDY_TABLE = (
    Step(
        id="familiarisation",
        kind="familiarisation",
        experiment="familiarisation",
        scenario=None,
        instructions="Get to know the robot: drag the gripper, try a demonstration, plan and execute. "
        "Nothing here is learned. Press Continue when you are ready.",
    ),
    Step(
        id="e1-scenario-1-path",
        kind="path",
        experiment="experiment-1",
        scenario="scenario-1",
        instructions="Carry the object from start to goal the way you like (height, side of the obstacle, "
        "distance to it), then stop the demonstration. Only the path is learned from it.",
    ),
    Step(
        id="e1-scenario-1-velocity",
        kind="velocity",
        experiment="experiment-1",
        scenario="scenario-1",
        instructions="Now show your preferred speed: the arm only moves along the straight line from start "
        "to goal. Move it as fast or slow as you like near and far from the obstacle.",
    ),
    Step(
        id="e1-{scenario}-review",
        kind="review",
        experiment="experiment-1",
        scenario=_EACH,
        instructions="Plan and execute the robot's trajectory, then rate it. If you are not "
        "satisfied, correct it with a new path demonstration (speed is trained once); "
        "press Continue when you are satisfied.",
    ),
    Step(
        id="e1-tlx",
        kind="tlx",
        experiment="experiment-1",
        scenario=None,
        instructions="Rate the workload of the first experiment on the six NASA-TLX scales.",
    ),
    Step(
        id="e2-{scenario}-ground-truth",
        kind="ground-truth",
        experiment="experiment-2",
        scenario=_EACH,
        instructions=f"Demonstrate {GROUND_TRUTH_PER_SCENARIO} times: pass on the side of the "
        "obstacle closer to the robot, stay far from the obstacle, keep high above the table. "
        "How to show these, and how to trade them off, is up to you.",
    ),
    Step(
        id="e2-{scenario}-rate",
        kind="rate",
        experiment="experiment-2",
        scenario=_EACH,
        instructions="The robot shows three trajectories one after another. Execute each and "
        "rate how well it adhered to the demonstrated preferences.",
    ),
    Step(id="done", kind="done", experiment=None, scenario=None, instructions="The study is complete. Thank you!"),
)


def _steps_of(row: Step) -> tuple[Step, ...]:
    """A table row as its steps: one per scenario of :data:`SCENARIOS` if it names :data:`_EACH`."""
    if row.scenario != _EACH:
        return (row,)
    return tuple(replace(row, id=row.id.format(scenario=name), scenario=name) for name in SCENARIOS)


STUDY_STEPS = tuple(step for row in _STUDY_TABLE for step in _steps_of(row))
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
    if step.kind == "review":
        return E1_STATEMENTS
    if step.kind == "rate":
        return E2_STATEMENTS
    if step.kind == "free":
        return E1_STATEMENTS + E2_STATEMENTS
    return ()


def training_scenario(number: int) -> str:
    """Experiment 2 trains on scenario 1 for even participant numbers, scenario 3 for odd ones."""
    return SCENARIOS[0] if number % 2 == 0 else SCENARIOS[2]


def presentation_order(number: int, scenario: str) -> tuple[str, ...]:
    """The counterbalanced order of ``PRESENTED`` for one participant and scenario.

    Rows of a Latin square rotated by participant number, so the order differs in every scenario
    and each trajectory is shown first, second and third once per participant; the square
    alternates every two participants so it is crossed with the training scenario. Every 12
    participants, each of the six orders occurs equally often in each scenario.
    """
    square = _SQUARES[(number // 2) % 2]
    return square[(SCENARIOS.index(scenario) + number) % 3]
