"""The steps one participant walks through: the database's study expanded for their order of
conditions (free play: its one step). A participant stored without an order (signed in before
schema v6) walks the paper's steps, as they did then.

Example:
    >>> from app.domain.study_file import paper_study
    >>> steps = steps_of(paper_study(), "study", "paper")
    >>> steps == steps_for("study"), step_after(steps, "e1-tlx").id, step_in(steps, "done").kind
    (True, 'e2-scenario-1-ground-truth', 'done')
"""

from __future__ import annotations

from app.domain.conditions import order_of
from app.domain.protocol import Step, steps_for
from app.domain.study_file import StudyFile, build_steps


def steps_of(study: StudyFile, mode: str, stored_order: str | None) -> tuple[Step, ...]:
    """The steps of a participant in ``mode`` whose stored order of conditions is ``stored_order``."""
    order = order_of(stored_order)
    return build_steps(study, order) if mode == "study" and order else steps_for(mode)


def step_in(steps: tuple[Step, ...], step_id: str) -> Step:
    """The step with ``step_id`` (a stored id that is not among the participant's steps is a bug)."""
    for step in steps:
        if step.id == step_id:
            return step
    raise KeyError(f"step {step_id!r} is not one of this participant's steps")


def step_after(steps: tuple[Step, ...], step_id: str) -> Step:
    """The step after ``step_id`` (the last step is final)."""
    ids = [s.id for s in steps]
    return steps[min(ids.index(step_id) + 1, len(steps) - 1)]
