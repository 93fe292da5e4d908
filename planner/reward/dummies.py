"""Experiment 2's dummy trajectories: each meets only two of the three predefined preferences.

The paper's second experiment asks participants to demonstrate three path preferences — pass on
the obstacle's *close side* (nearer the robot), stay *far from the obstacle*, keep *high above
the table* — and then shows, besides the optimised plan, dummy trajectories "designed to adhere
to 2 out of 3 path preferences". A dummy here is the planner's trajectory model ξ = f(p) through
one middle waypoint placed abreast of the obstacle; it copies the participant's own reference
(their ground-truth mean) where it keeps a preference and moves off it where it breaks one.

Obstacle frame: u = horizontal unit vector along start → goal, l = horizontal unit normal to u
pointing away from the robot base (the far side), z up. A trajectory *passes* the obstacle at its
sample nearest to the vertical plane through the obstacle centre normal to u.

Example:
    >>> from planner import load_scenario
    >>> ctx = load_scenario("scenario-1")
    >>> low = dummy_trajectory(ctx, "low")
    >>> preferences_met(ctx, low)
    {'close_side': True, 'far_from_obstacle': True, 'high': False}
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planner.arrays import FloatArray
from planner.exceptions import InvalidInputError, OptimizationError
from planner.model.arm import ARM
from planner.model.context import Context
from planner.model.path_model import sample_path
from planner.model.reach import GRIPPER_DOWN_REACH
from planner.model.scene import side_normal
from planner.model.tool import TOOL
from planner.model.trajectory import N_SAMPLES, Trajectory, cumulative_arc_length

PREFERENCES = ("close_side", "far_from_obstacle", "high")
# dummy kind -> the one preference it breaks (the paper's two are "low" and "far_side")
DUMMY_KINDS = {"low": "high", "far_side": "close_side", "near_obstacle": "far_from_obstacle"}

# m from the obstacle surface, minimum over the path. Scenario 1's bag sits 0.38 m from the base, so
# a low close-side pass inside the gripper-down workspace keeps at most ≈ 7 cm: "far" starts at 5 cm
FAR_CLEARANCE = 0.05
HIGH_HEIGHT = 0.25  # m above the table where the path passes: above the 0.24 m bag of the scenarios
LOW_HEIGHT = 0.06  # m: a low dummy skims the table; its spline dips ≈ 2 cm lower, still clear of it
# m: a near dummy passes over the bag's top, its held object (planner.model.tool.TOOL, 2 cm below the TCP)
# at least this far above it and NEAR_LATERAL to the close side: TCP ≈ 3 cm from the surface. Lower,
# on a flank, the 21 cm-wide hand would hit the bag before the TCP came that close.
NEAR_TOOL_GAP = 0.005
NEAR_LATERAL = 0.03
NEAR_RISE = 0.03  # m the near pass may rise until the spline's approach also keeps the tool clear
TOOL_GAP = 0.005  # m every dummy keeps the whole tool off the obstacle and the table
MARGIN = 0.03  # m kept from every threshold so a dummy is unambiguous
DEFAULT_LATERAL = 0.15  # m beyond the obstacle surface, sideways, when no reference is given
DEFAULT_HEIGHT = 0.35  # m above the table, when no reference is given
DEFAULT_SPEED = 0.15  # m/s mean speed when no duration is given: the robot's calm carrying pace
MIN_LIFT = 0.02  # m: a dummy's TCP stays this far above the table (the search region's floor)


@dataclass(frozen=True)
class Passing:
    """Where a path passes the obstacle, relative to its centre: ``lateral`` along l (m, > 0 on
    the far side), ``height`` above the table (m), ``clearance`` = min distance to the sphere
    surface over the whole path (m).

    Example:
        >>> from planner import load_scenario
        >>> ctx = load_scenario("scenario-1")
        >>> p = passing(ctx, dummy_trajectory(ctx, "low").x)
        >>> p.lateral < 0, p.height < HIGH_HEIGHT   # close side, low
        (True, True)
    """

    lateral: float
    height: float
    clearance: float


def obstacle_frame(context: Context) -> tuple[FloatArray, FloatArray]:
    """(u, l): horizontal unit vectors along start → goal and toward the obstacle's far side."""
    far = np.array([*side_normal(context), 0.0])
    return np.array([far[1], -far[0], 0.0]), far


def passing(context: Context, x: FloatArray) -> Passing:
    """The :class:`Passing` of positions ``x`` (N×3, metres)."""
    x = np.asarray(x, dtype=float)
    u, far = obstacle_frame(context)
    rel = x - context.obstacle_center
    k = int(np.argmin(np.abs(rel @ u)))
    clearance = float(np.min(np.linalg.norm(rel, axis=1)) - context.obstacle_radius)
    return Passing(float(rel[k] @ far), float(x[k, 2] - context.table_height), clearance)


def preferences_met(context: Context, trajectory: Trajectory) -> dict[str, bool]:
    """Which of the three predefined preferences ``trajectory`` meets (thresholds above)."""
    return _met(context, trajectory.x)


def _met(context: Context, x: FloatArray) -> dict[str, bool]:
    p = passing(context, x)
    return {
        "close_side": p.lateral < 0.0,
        "far_from_obstacle": p.clearance >= FAR_CLEARANCE,
        "high": p.height >= HIGH_HEIGHT,
    }


def dummy_trajectory(
    context: Context,
    kind: str,
    reference: Trajectory | None = None,
    duration: float | None = None,
) -> Trajectory:
    """A timed trajectory that breaks the preference ``DUMMY_KINDS[kind]`` and keeps the others.

    ``reference`` (e.g. the mean of the participant's ground-truth demonstrations) supplies the
    kept preferences' values where it meets them; ``duration`` (s) defaults to length / 0.15 m/s.
    Samples are uniform in time (N = N_SAMPLES) with velocities, at rest at both ends.
    """
    if kind not in DUMMY_KINDS:
        raise InvalidInputError("kind", f"unknown dummy {kind!r} (known: {', '.join(DUMMY_KINDS)})")
    if duration is not None and not (np.isfinite(duration) and duration > 0):
        raise InvalidInputError("duration", f"must be a positive number of seconds, got {duration!r}")
    lateral, height = _kept_values(context, reference)
    r, cz = context.obstacle_radius, context.obstacle_center[2] - context.table_height
    if kind == "low":
        height = LOW_HEIGHT
        lateral = -_lateral_for(max(abs(lateral), 0.0), r + FAR_CLEARANCE + MARGIN, height - cz)
    elif kind == "far_side":
        lateral = abs(lateral)
    else:  # near_obstacle: just over the top (still "high": the bag's top is at 0.24 m), close side
        height = max(HIGH_HEIGHT + 0.01, cz + r + TOOL.depth + NEAR_TOOL_GAP)
        lateral = -NEAR_LATERAL
    return _timed(_feasible_path(context, kind, lateral, height), duration)


def _kept_values(context: Context, reference: Trajectory | None) -> tuple[float, float]:
    """Close-side lateral offset and high height: the reference's own where it meets them."""
    r = context.obstacle_radius
    lateral, height = -(r + DEFAULT_LATERAL), DEFAULT_HEIGHT
    if reference is not None:
        p = passing(context, reference.x)
        if p.lateral < -(r + MARGIN):
            lateral = p.lateral
        if p.height >= HIGH_HEIGHT + MARGIN:
            height = p.height
    return lateral, height


def _lateral_for(current: float, distance: float, dz: float) -> float:
    """|lateral| ≥ current that puts the passing point ``distance`` from the centre at height offset dz."""
    need = np.sqrt(max(distance**2 - dz**2, 0.0))
    return float(max(current, need))


def _feasible_path(context: Context, kind: str, lateral: float, height: float) -> FloatArray:
    """The model through the obstacle-frame passing point, pulled into the gripper-down workspace.

    Close-side passes near the base and high far-side passes at the edge of reach are out of it,
    and a wide pass may still bring the hand against the bag: the sideways offset changes (the
    least change first) and, for a high pass, the height comes down (never below "high"; a near
    pass rises instead, up to NEAR_RISE) until
    every sample is reachable, the whole tool keeps TOOL_GAP from the obstacle and the table, and
    the dummy still meets exactly its two preferences.
    """
    _, far = obstacle_frame(context)
    want = {p: p != DUMMY_KINDS[kind] for p in PREFERENCES}
    last = min(height, max(HIGH_HEIGHT + MARGIN, height - 0.25)) if kind != "low" else height
    if kind == "near_obstacle":
        last = height + NEAR_RISE  # a near pass rises until its approach clears the tool, never sinks
    steps = np.linspace(0.025, 1.0, 40)
    scales = np.concatenate([[1.0], np.ravel(np.column_stack([1.0 - steps, 1.0 + steps]))])
    for h in np.linspace(height, last, 7):
        above = np.array([*context.obstacle_center[:2], context.table_height + h])
        for scale in scales:
            x = sample_path(context, above + scale * lateral * far, N_SAMPLES)
            if _in_workspace(context, x) and _tool_clear(context, x) and _met(context, x) == want:
                return x
    raise OptimizationError(f"no reachable {kind!r} dummy in this scene: the arm cannot pass there gripper-down")


def _in_workspace(context: Context, x: FloatArray) -> bool:
    """Every sample where the arm reaches gripper-down (the planner's own reach model) and lifted."""
    return bool(
        GRIPPER_DOWN_REACH.contains(x, context.robot_base).all() and np.all(x[:, 2] >= context.table_height + MIN_LIFT)
    )


def _tool_clear(context: Context, x: FloatArray) -> bool:
    """Whether the whole tool and the forearm at the TCP samples ``x`` keep TOOL_GAP from the obstacle
    and the tool from the table."""
    c, r = context.obstacle_center, context.obstacle_radius
    gap = min(TOOL.clearance(x, c, r).min(), ARM.clearance(x, c, r, context.robot_base).min())
    return bool(gap >= TOOL_GAP and x[:, 2].min() - TOOL.depth >= context.table_height + TOOL_GAP)


def _timed(x: FloatArray, duration: float | None) -> Trajectory:
    length = float(cumulative_arc_length(x)[-1])
    total = float(duration) if duration is not None else length / DEFAULT_SPEED
    t = np.linspace(0.0, total, x.shape[0])
    v = np.gradient(x, t, axis=0)
    v[0] = v[-1] = 0.0  # the model starts and ends at rest
    return Trajectory(t=t, x=x, v=v)
