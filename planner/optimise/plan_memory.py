"""The last few plans, remembered: :func:`planner.plan` is deterministic in (context, weights, model).

In a correction loop the plan a learning step is judged by is the plan shown to the person next and
the one compared with their next demonstration, so the learner and the corrections benchmark ask for
the same plan two or three times; remembering the last ``REMEMBERED`` saves those solves.
"""

from __future__ import annotations

from collections import OrderedDict

from planner.model.context import Context
from planner.model.scene import scene_vector
from planner.optimise.planning import Plan, plan
from planner.reward.weights import Weights

REMEMBERED = 8  # plans kept: a learning step tries at most four weights per scene
_plans: OrderedDict[tuple[bytes, str, bytes, bytes, int], Plan] = OrderedDict()


def remembered_plan(context: Context, weights: Weights, n_waypoints: int = 1) -> Plan:
    """:func:`planner.plan` for these inputs, from memory when it was one of the last few made here.

    Example:
        >>> from planner import load_scenario
        >>> ctx = load_scenario("scenario-2")
        >>> remembered_plan(ctx, Weights()) is remembered_plan(ctx, Weights())
        True
    """
    key = (
        scene_vector(context).tobytes(),
        weights.feature_set,
        weights.path.tobytes(),
        weights.velocity.tobytes(),
        n_waypoints,
    )
    if key in _plans:
        _plans.move_to_end(key)
        return _plans[key]
    result = plan(context, weights, n_waypoints=n_waypoints)
    _plans[key] = result
    if len(_plans) > REMEMBERED:
        _plans.popitem(last=False)
    return result
