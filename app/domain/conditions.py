"""Each participant's condition and order of conditions, from the study their database belongs to.

A study participant gets them at sign-in, by their index among study participants (0, 1, … in
sign-in order, as every counterbalancing): between subjects ``condition`` is the one condition and
``order`` names it alone; within subjects ``condition`` is None (it changes by step) and ``order``
is the row of the balanced Latin square, comma-separated. Free play has neither. A step taught in
a condition learns with that condition's learner (none named: the planner's default).

Example:
    >>> from app.domain.study_file import paper_study
    >>> conditions_for(paper_study(), "study", 3), conditions_for(paper_study(), "free", 3)
    (('paper', 'paper'), (None, None))
    >>> learner_for(paper_study(), "paper") == DEFAULT_LEARNER
    True
"""

from __future__ import annotations

from app.domain.study_file import StudyFile, build_steps, participant_conditions
from planner.learning import DEFAULT_LEARNER

ORDER_SEPARATOR = ","  # between the conditions of a stored order


def conditions_for(study: StudyFile, mode: str, study_index: int) -> tuple[str | None, str | None]:
    """(condition, order) of the study participant with index ``study_index``; (None, None) in free play."""
    if mode != "study":
        return None, None
    order = participant_conditions(study, study_index)
    return (order[0] if len(order) == 1 else None), ORDER_SEPARATOR.join(order)


def order_of(stored: str | None) -> tuple[str, ...]:
    """A stored order as the conditions in it ("" or None: none).

    Example:
        >>> order_of("paper,projected"), order_of(None)
        (('paper', 'projected'), ())
    """
    return tuple(stored.split(ORDER_SEPARATOR)) if stored else ()


def learner_for(study: StudyFile, condition: str | None) -> str:
    """The learner a step taught in ``condition`` learns with (the planner's default if it names none)."""
    named = study.conditions.get(condition) if condition is not None else None
    return named.learner if named is not None and named.learner is not None else DEFAULT_LEARNER


def step_conditions(study: StudyFile, stored_order: str | None) -> dict[str, str | None]:
    """Step id -> the condition it is taught or rated in, for a participant with ``stored_order``.

    Example:
        >>> from app.domain.study_file import paper_study
        >>> step_conditions(paper_study(), "paper")["e1-tlx"], step_conditions(paper_study(), None)
        ('paper', {})
    """
    order = order_of(stored_order)
    return {step.id: step.condition for step in build_steps(study, order)} if order else {}
