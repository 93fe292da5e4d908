"""plan(): the paper's two-step optimisation, path first, then velocity along that path."""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from planner.arrays import FloatArray
from planner.exceptions import InvalidContextError, InvalidInputError, InvalidWeightsError
from planner.model.context import Context
from planner.model.path_model import sample_path, sample_path_multi
from planner.model.trajectory import Trajectory
from planner.optimise.multi_waypoint import MAX_WAYPOINTS, optimize_path_multi
from planner.optimise.path_optimizer import optimize_path
from planner.optimise.region import DEFAULT_REGION, SearchRegion
from planner.optimise.velocity_optimizer import LIMITS, VelocityLimits, optimize_velocity
from planner.reward.weights import Weights

_DENSE = 801  # path samples used for timing: 1–2 mm apart on a one-metre path


@dataclass(frozen=True)
class Plan:
    """A planned trajectory ξ_R = f(p*, t*) with what produced it.

    ``trajectory``: N = N_SAMPLES samples (t in s, x in m, v in m/s), at rest at the goal and at
    the start, unless the context's ``start_velocity`` starts it moving (:func:`planner.replan`).
    ``waypoints``: (m+2)×3 [start, p_m*, goal] (m = 1 in the paper's model).
    ``segment_times``: the M + 1 optimised timestamps t* (s); ``segment_speeds``: the M mean speeds (m/s).
    ``timings``: wall-clock seconds of the two stages, ``{"path": …, "velocity": …}``.

    Example:
        >>> from planner import load_scenario
        >>> p = plan(load_scenario("scenario-1"))
        >>> p.trajectory.x.shape, bool(np.allclose(p.trajectory.v[[0, -1]], 0))
        ((80, 3), True)
    """

    trajectory: Trajectory
    waypoints: FloatArray
    segment_times: FloatArray
    segment_speeds: FloatArray
    path_value: float
    feature_set: str
    timings: dict[str, float]

    def to_dict(self) -> dict[str, Any]:
        """JSON: ``trajectory``, ``waypoints``, ``timings`` and the optimisation details."""
        return {
            "trajectory": self.trajectory.to_dict(),
            "waypoints": self.waypoints.tolist(),
            "timings": dict(self.timings),
            "segment_times": self.segment_times.tolist(),
            "segment_speeds": self.segment_speeds.tolist(),
            "path_objective": self.path_value,
            "feature_set": self.feature_set,
        }


def as_inputs(context: Any, weights: Any) -> tuple[Context, Weights]:
    """Accept a Context or its JSON dict, and Weights, their JSON dict or None (untrained)."""
    if isinstance(context, Mapping):
        context = Context.from_dict(context)
    elif not isinstance(context, Context):
        raise InvalidContextError("context", f"expected a Context or its JSON object, got {type(context).__name__}")
    if weights is None:
        return context, Weights()
    if isinstance(weights, Mapping):
        return context, Weights.from_dict(weights)
    if not isinstance(weights, Weights):
        raise InvalidWeightsError("weights", f"expected Weights or their JSON object, got {type(weights).__name__}")
    return context, weights


def plan(
    context: Context,
    weights: Weights | Mapping[str, Any] | None = None,
    region: SearchRegion = DEFAULT_REGION,
    limits: VelocityLimits = LIMITS,
    n_waypoints: int = 1,
    warm_start: Plan | None = None,
) -> Plan:
    """Optimise the path (global + exact-gradient local) and then its timing for ``weights``.

    ``context`` may be a :class:`Context` or its JSON dict; ``weights`` a :class:`Weights`, its
    JSON dict, or None for the untrained learner.
    ``n_waypoints`` > 1 selects the richer spline model (:mod:`planner.optimise.multi_waypoint`); the
    paper's model has one. ``warm_start``: the previous plan while re-planning live (the obstacle
    dragged, the weights updated): its waypoint is solved first and competes with the global
    search's candidates (one-waypoint model), so the answer is never worse than re-using it when
    it is still feasible. Raises :class:`planner.UnreachableContextError` if the start or goal is
    out of the arm's gripper-down reach, :class:`planner.OptimizationError` if no collision-free
    path exists.
    """
    context, weights = as_inputs(context, weights)
    t0 = time.perf_counter()
    if isinstance(n_waypoints, bool) or not isinstance(n_waypoints, int) or not 1 <= n_waypoints <= MAX_WAYPOINTS:
        raise InvalidInputError(
            "n_waypoints", f"must be an integer from 1 (the paper's model) to {MAX_WAYPOINTS}, got {n_waypoints!r}"
        )
    if warm_start is not None and not isinstance(warm_start, Plan):
        raise InvalidInputError("warm_start", f"expected the previous Plan, got {type(warm_start).__name__}")
    if n_waypoints == 1:
        previous = warm_start.waypoints[1] if warm_start is not None and len(warm_start.waypoints) == 3 else None
        sol = optimize_path(context, weights, region, warm_start=previous)
    else:
        sol = optimize_path_multi(context, weights, n_waypoints, region)
    t1 = time.perf_counter()
    middle = np.reshape(sol.waypoint, (-1, 3))
    dense = sample_path(context, middle[0], _DENSE) if len(middle) == 1 else sample_path_multi(context, middle, _DENSE)
    timed = optimize_velocity(context, dense, weights.velocity, limits)
    t2 = time.perf_counter()
    return Plan(
        trajectory=timed.trajectory,
        waypoints=np.vstack([context.start, middle, context.goal]),
        segment_times=timed.timestamps,
        segment_speeds=timed.speeds,
        path_value=sol.value,
        feature_set=weights.feature_set,
        timings={"path": t1 - t0, "velocity": t2 - t1},
    )
