"""The cheap model of J and of the constraints that the global search ranks candidate waypoints with.

For K candidate waypoints at once (numpy, vectorised) the screen samples each path at S = ``SAMPLES``
normalised times (the exact objective uses N = 80) and returns, per candidate,

- ``value``: J(p) with the human reward read from 1-D tables (every arc-length-averaged feature
  depends on the height, the obstacle distance or the side distance alone, so per sample
  r(x) = g_h(h) + g_d(d) + θ_s φ_s(S), g_h and g_d tabulated once per search at ``TABLE_STEP``;
  ``passing_side`` is added exactly), and the robot's length and CHOMP terms on the S samples;
- ``margin``: the least constraint value over the samples (m; ≥ 0 feasible at the samples): tool and
  forearm clearance less the clearance margin, height above the TCP's floor, gripper-down reach
  (those of :func:`planner.reward.objective.constraint_values`, hard minima), so ``value − μ·min(margin, 0)²``
  is a penalty merit whose maximiser lies just past the constrained one's;
- ``passing``: how the path passes the obstacle at its closest sample: ``CLOSE`` (the robot's side
  of the side plane), ``OVER`` (above the centre: the unit vector from the centre to that sample
  has z > ``OVER_COSINE``) or ``FAR``. Searching each class separately keeps a narrow corridor on
  one side from being outranked by a broad basin on the other.

Why S = 24: on a path of ≈ 1 m, 4 cm apart; the screen only ranks (a graze between samples is
caught by the exact check that every answer passes), and the table and the fewer samples keep its
error to ≈ 1e-2 of J where the exact local solve takes over (tests/planner/test_screen.py). S = 20
saved 5 % of a plan, and 16 on the lattices alone 3 %, but either misranked the tests' narrow
basin 4 cm above the table (6 % short).

Example:
    >>> import numpy as np
    >>> from planner import Weights, load_scenario
    >>> screen = Screen(load_scenario("scenario-1"), Weights())
    >>> out = screen(np.array([[0.45, 0.0, 0.45], [0.5, -0.02, 0.12]]))
    >>> (out.margin > 0).tolist(), out.passing.tolist()   # over the bag: feasible; into it: not
    ([True, False], [1, 0])
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import Any

import numpy as np

from planner._ops import NumpyOps
from planner.arrays import FloatArray, IntArray
from planner.model.arm import ARM, WRIST_BACK, WRIST_UP
from planner.model.context import Context
from planner.model.path_model import spline_points
from planner.model.reach import GRIPPER_DOWN_REACH
from planner.model.scene import NumericScene, numeric_scene, scene_vector
from planner.model.tool import TOOL
from planner.reward.features import (
    DEFAULT_PARAMS,
    arc_weights,
    distance_terms,
    height_terms,
    sample_geometry,
    side_term,
    term_groups,
)
from planner.reward.objective import clearance_margin, reach_slack, relative, robot_value, tcp_floor
from planner.reward.weights import Weights

SAMPLES = 24  # samples per candidate path (module doc)
TABLE_STEP = 0.001  # m between table entries: linear interpolation of 25 mm RBFs errs by ≈ 4e-4 of a weight
CLOSE, OVER, FAR = 0, 1, 2  # passing classes
OVER_COSINE = 0.7  # closest sample within ≈ 45° of straight above the centre: the path goes over


def _ball(low: FloatArray, high: FloatArray, centre: FloatArray) -> float:
    """Radius (m) of the ball about ``centre`` that holds the box [low, high] (same frame)."""
    return float(np.linalg.norm(np.maximum(np.abs(low - centre), np.abs(high - centre))))


# Balls that hold every point of the boxes, for a cheap lower bound on the boxes' distance from the
# obstacle centre: the boxes are evaluated only at samples where that bound does not clear the
# margin. The tool's boxes lie within TOOL_BALL of the TCP raised by TOOL_BALL_Z (0.13 m; a ball
# about the TCP itself needs 0.19); the forearm box within FOREARM_BALL (0.32 m) of the wrist joint
# W = TCP + (−WRIST_BACK ρ̂, WRIST_UP ẑ); the wrist box within WRIST_BALL (0.13 m) of its own centre.
# Against the former bound (every arm box within 0.55 m of the TCP) a third as many samples pay
# for the arm's boxes, the most expensive part of the screen. tests/planner/test_screen.py checks
# the bounds on random samples.
_TOOL_LOW = np.array([[-p.half_x, -p.half_y, p.z_low] for p in TOOL.parts])
_TOOL_HIGH = np.array([[p.half_x, p.half_y, p.z_high] for p in TOOL.parts])
TOOL_BALL_Z = float(0.5 * (_TOOL_LOW[:, 2].min() + _TOOL_HIGH[:, 2].max()))
TOOL_BALL = max(_ball(lo, hi, np.array([0.0, 0.0, TOOL_BALL_Z])) for lo, hi in zip(_TOOL_LOW, _TOOL_HIGH, strict=True))
FOREARM_BALL = _ball(np.array(ARM.forearm.low), np.array(ARM.forearm.high), np.zeros(3))
WRIST_CENTRE = 0.5 * (np.array(ARM.wrist.low) + np.array(ARM.wrist.high))  # in (−ρ̂, lateral, ẑ) at the TCP
WRIST_BALL = _ball(np.array(ARM.wrist.low), np.array(ARM.wrist.high), WRIST_CENTRE)


@dataclass(frozen=True)
class Screened:
    """Screened J (dimensionless), worst constraint margin (m) and passing class of K candidates.

    Example:
        >>> s = Screened(np.zeros(2), np.array([0.01, -0.02]), np.array([CLOSE, FAR]))
        >>> s.merit(1e4).tolist()   # 2 cm inside a constraint costs 4.0 at μ = 1e4 /m²
        [0.0, -4.0]
    """

    value: FloatArray
    margin: FloatArray
    passing: IntArray

    def merit(self, penalty: float) -> FloatArray:
        """J − μ·min(margin, 0)²: a smooth penalty (μ in 1/m²) of the constraint violation."""
        out: FloatArray = self.value - penalty * np.minimum(self.margin, 0.0) ** 2
        return out

    def take(self, index: Any) -> Screened:
        """The candidates at ``index`` (a mask or index array)."""
        return Screened(self.value[index], self.margin[index], self.passing[index])


class Screen:
    """The screening model of one context and weights; calling it screens K×3 waypoints (m).

    The tables of the human reward, the clearance margin, the TCP floor and the reach slack are
    fixed here once, so the search's many calls (the lattice, then every refinement poll) only
    evaluate paths. It computes in float32 (J to ≈ 1e-6, far inside the screen's own error) and
    takes hard minima where the exact constraints take soft ones (the soft minimum lies ≤ log(n)/k
    below: ≤ 3.6 mm for the six boxes), at half the cost. See the module doc for the maths.

    Example:
        >>> from planner import load_scenario
        >>> Screen(load_scenario("scenario-2"), Weights())(np.array([[0.4, 0.0, 0.3]])).value.shape
        (1,)
    """

    def __init__(self, context: Context, weights: Weights, samples: int = SAMPLES) -> None:
        self.context = context
        self.weights = weights
        exact = numeric_scene(context)
        self.scene: NumericScene = NumericScene.from_vector(scene_vector(context).astype(np.float32))
        self.s = np.linspace(0.0, 1.0, samples, dtype=np.float32)
        height_idx, distance_idx, side_idx = term_groups(weights.feature_set)
        theta = weights.path
        radius = float(exact.radius)
        d_grid = np.arange(0.0, 2.5, TABLE_STEP)  # distance from the obstacle centre (m)
        distances = np.stack(distance_terms(NumpyOps, d_grid, radius, weights.feature_set))
        self._g_h = (theta[height_idx] @ _height_table(weights.feature_set)).astype(np.float32)
        self._g_d = (theta[distance_idx] @ distances).astype(np.float32)
        self._theta_side = float(theta[side_idx])
        self._theta_pass = float(theta[-1]) if weights.feature_set == "rbf" else 0.0
        self._clearance = radius + float(clearance_margin(NumpyOps, exact))
        self._floor = float(tcp_floor(NumpyOps, exact))
        self._slack = float(reach_slack(NumpyOps, exact))

    def paths(self, waypoints: FloatArray) -> tuple[Any, Any, Any]:
        """The candidates' sample positions (three K×S float32 arrays, m)."""
        w = np.asarray(waypoints, dtype=np.float32)
        return spline_points(NumpyOps, self.scene, (w[:, 0:1], w[:, 1:2], w[:, 2:3]), self.s)

    def __call__(self, waypoints: FloatArray) -> Screened:
        points = self.paths(waypoints)
        margin = self.margins(points).min(axis=-1)
        h, d, lateral = sample_geometry(NumpyOps, self.scene, points)
        with np.errstate(over="ignore"):  # e^{γS} → inf far off the plane: φ_s → −1, as it should
            side = side_term(NumpyOps, lateral)
            steep = side_term(NumpyOps, lateral, shape=DEFAULT_PARAMS.pass_side_shape) if self._theta_pass else 0.0
        per_sample = _lookup(self._g_h, h - _H_LOW) + _lookup(self._g_d, d) + self._theta_side * side
        w = arc_weights(NumpyOps, points)
        reward = np.sum(w * per_sample, axis=-1) / np.sum(w, axis=-1)
        if self._theta_pass:  # passing_side's weights e^{−q/κ}, scaled by e^{q_min/κ} (float32 would underflow)
            wp = w * np.exp(-(d - d.min(axis=-1, keepdims=True)) / DEFAULT_PARAMS.pass_scale)
            reward = reward + self._theta_pass * np.sum(wp * steep, axis=-1) / np.sum(wp, axis=-1)
        value = reward + robot_value(NumpyOps, self.scene, w, d)
        return Screened(value.astype(float), margin.astype(float), _passing(self.scene, points, d, lateral))

    def margins(self, points: tuple[Any, Any, Any]) -> Any:
        """Per sample, the least of the three constraints (m, hard minima; ≥ 0 feasible).

        Where a ball that holds a set of boxes already clears the margin (module constants) the boxes
        are not evaluated and the ball's distance stands in (only the sign of a positive margin is
        ever read).
        """
        scene = self.scene
        c = scene.center
        rel = relative(points, scene.base)
        tool = _distance(points, (c[0], c[1], c[2] - TOOL_BALL_Z)) - TOOL_BALL
        rho = np.sqrt(rel[0] ** 2 + rel[1] ** 2)
        ux, uy = rel[0] / rho, rel[1] / rho
        forearm = _distance(points, (c[0] + WRIST_BACK * ux, c[1] + WRIST_BACK * uy, c[2] - WRIST_UP)) - FOREARM_BALL
        a, b, h = (float(v) for v in WRIST_CENTRE)  # python floats keep the samples float32
        wrist = _distance(points, (c[0] + a * ux + b * uy, c[1] + a * uy - b * ux, c[2] - h)) - WRIST_BALL
        body = np.minimum(
            self._nearby(points, tool, self._tool), self._nearby(points, np.minimum(forearm, wrist), self._arm)
        )
        reach = np.minimum.reduce(GRIPPER_DOWN_REACH.terms(NumpyOps, rel)) + self._slack
        return np.minimum(np.minimum(body - self._clearance, points[2] - self._floor), reach)

    def _nearby(self, points: tuple[Any, Any, Any], bound: Any, distances: Any) -> Any:
        """The boxes' least distance to the obstacle centre where it can matter, else the ``bound`` (≤ it)."""
        out = bound
        near = np.nonzero(out < self._clearance)
        if near[0].size:
            out[near] = distances((points[0][near], points[1][near], points[2][near]))
        return out

    def _tool(self, points: tuple[Any, Any, Any]) -> Any:
        return np.minimum.reduce(TOOL.part_distances(NumpyOps, points, self.scene.center))

    def _arm(self, points: tuple[Any, Any, Any]) -> Any:
        base, c = self.scene.base, self.scene.center
        return np.minimum.reduce(ARM.distances(NumpyOps, relative(points, base), relative(c, base)))


def _distance(points: tuple[Any, Any, Any], shifted: tuple[Any, Any, Any]) -> Any:
    """‖points − shifted‖ per sample: the distance from each sample to its shifted obstacle centre."""
    return np.sqrt((points[0] - shifted[0]) ** 2 + (points[1] - shifted[1]) ** 2 + (points[2] - shifted[2]) ** 2)


_H_LOW = -0.1  # m: the height table starts below the table (a path may dip under a start that low)


@cache
def _height_table(feature_set: str) -> FloatArray:
    """The height feature terms tabulated every TABLE_STEP from _H_LOW (rows: terms; read-only).

    They depend on the feature set alone, so every screen shares them and only weighs them by θ
    (tabulating them was a third of a screen's set-up)."""
    heights = np.stack(height_terms(NumpyOps, np.arange(_H_LOW, 1.6, TABLE_STEP), feature_set))
    heights.flags.writeable = False
    return heights


def _lookup(table: np.ndarray, x: Any) -> Any:
    """Linear interpolation in a table sampled every TABLE_STEP from 0 (clamped at both ends)."""
    u = np.clip(x * (1.0 / TABLE_STEP), 0.0, table.size - 1.001)
    i = u.astype(np.intp)
    f = u - i
    return table[i] + f * (table[i + 1] - table[i])


def _passing(scene: NumericScene, points: tuple[Any, Any, Any], d: FloatArray, lateral: FloatArray) -> IntArray:
    """The passing class (CLOSE / OVER / FAR) of each candidate at its sample nearest the centre."""
    k = np.argmin(d, axis=-1)[:, None]
    nearest = np.take_along_axis(d, k, axis=-1)[:, 0]
    up = (np.take_along_axis(points[2], k, axis=-1)[:, 0] - scene.center[2]) / np.maximum(nearest, 1e-9)
    side = np.take_along_axis(lateral, k, axis=-1)[:, 0]
    out: IntArray = np.where(up > OVER_COSINE, OVER, np.where(side < 0, CLOSE, FAR))
    return out


def waypoint_margin(screen: Screen, waypoints: FloatArray) -> FloatArray:
    """The constraint margin (m) at the waypoints themselves: every path passes through its waypoint,
    so a waypoint far inside a constraint cannot be (or lie near) a feasible one."""
    w = np.asarray(waypoints, dtype=np.float32)
    out: FloatArray = screen.margins((w[:, 0], w[:, 1], w[:, 2])).astype(float)
    return out
