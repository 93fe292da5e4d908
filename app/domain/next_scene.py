"""Which scene to teach next, for a participant with a belief: where the robot is least sure.

The candidates are the study's scenarios and ``GENERATED`` generated scenes
(:func:`planner.bench.random_scene`, fixed seed ``GENERATED_SEED``, named ``generated-1``, ...).
They are ranked by the expected regret of the current plan under the participant's belief
(:func:`planner.learning.rank_scenes`); the first is suggested. The ranking is remembered per
evidence list, as the belief is, so a page refresh costs nothing; it is made apart from the answer
that changed the evidence (≈ 0.6 s for six scenes), so an answer is confirmed without waiting for it.

Example:
    >>> suggestion_line("scenario-2", current=False)
    "Show me scenario 2 next: that is where I'm least sure."
    >>> suggestion_line("generated-1", current=True)
    "Show me this scene again: that is where I'm least sure."
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from functools import cache
from typing import Any

import numpy as np

from app.domain import comparisons
from app.domain.exceptions import InvalidSessionInputError
from app.domain.snapshot import ParticipantRecord
from app.domain.store import Store
from app.domain.validation import check_scene
from planner import Belief, Context, load_scenario, scenario_names
from planner.learning import rank_scenes

GENERATED = 3  # generated scenes beside the study's: enough to leave the study's layouts, cheap to rank
GENERATED_SEED = 21
GENERATED_PREFIX = "generated-"
STUDY_SCENES = tuple(scenario_names())  # opened by name; a generated scene is opened as an edited scene
REMEMBERED = 64  # rankings kept, one per participant's latest evidence
_ranked: OrderedDict[tuple[str, str], tuple[Belief, dict[str, float]]] = OrderedDict()
_lock = threading.Lock()


@cache
def candidate_scenes() -> tuple[Context, ...]:
    """The study's scenarios, then the generated scenes an edited scene may also be (module doc)."""
    from planner.bench import random_scene  # imported here: the bench's modules are not needed to serve

    generated = []
    for i in range(GENERATED):
        scene = random_scene(np.random.default_rng([GENERATED_SEED, i]), f"{GENERATED_PREFIX}{i + 1}")
        try:
            generated.append(check_scene(scene))
        except InvalidSessionInputError:
            continue  # one the app would refuse to store is never offered
    return (*(load_scenario(n) for n in STUDY_SCENES), *generated)


def scene_named(name: str) -> Context:
    """The candidate scene called ``name``; :class:`InvalidSessionInputError` for any other name."""
    for scene in candidate_scenes():
        if scene.name == name:
            return scene
    names = ", ".join(str(s.name) for s in candidate_scenes())
    raise InvalidSessionInputError("scene", f"must be one of {names}, got {name!r}")


def suggestion_line(name: str, current: bool) -> str:
    """The plain words of a suggestion: "Show me scenario 2 next: that is where I'm least sure."."""
    if current:
        return "Show me this scene again: that is where I'm least sure."
    words = (
        name.replace("-", " ") if not name.startswith(GENERATED_PREFIX) else f"generated scene {name.split('-')[-1]}"
    )
    return f"Show me {words} next: that is where I'm least sure."


def next_scene(store: Store, p: ParticipantRecord, rank: bool = True) -> dict[str, Any] | None:
    """``scenario`` (the scene to teach next), ``regret`` (its expected regret), ``current`` (it is the
    scene shown now), ``line`` (plain words) and ``ranking`` (every candidate's regret), or None while
    the participant's belief has no evidence. ``rank=False`` never ranks (≈ 0.1 s per candidate
    scene): None too while the ranking for the current evidence is not made yet (:func:`is_due`)."""
    belief = comparisons.participant_belief(store, p)
    if not (belief.path.observations or belief.velocity.observations):
        return None
    where = (store.path, p.participant)
    with _lock:
        cached = _ranked.get(where)
    # the same evidence gives the very same (cached) belief object: held here, so its identity is not reused
    if cached is not None and cached[0] is belief:
        ranking = cached[1]
    elif not rank:
        return None
    else:
        ranking = {s.name: s.total for s in rank_scenes(belief, candidate_scenes())}
        with _lock:
            _ranked[where] = (belief, ranking)
            _ranked.move_to_end(where)
            while len(_ranked) > REMEMBERED:
                _ranked.popitem(last=False)
    best = next(iter(ranking))
    current = scene_named(best).to_dict() == p.context.to_dict()
    return {
        "scenario": best,
        "regret": ranking[best],
        "current": current,
        "line": suggestion_line(best, current),
        "ranking": ranking,
    }


def is_due(store: Store, p: ParticipantRecord) -> bool:
    """Whether the participant has evidence whose ranking is not made yet (the page then asks for it)."""
    belief = comparisons.participant_belief(store, p)
    if not (belief.path.observations or belief.velocity.observations):
        return False
    with _lock:
        cached = _ranked.get((store.path, p.participant))
    return cached is None or cached[0] is not belief
