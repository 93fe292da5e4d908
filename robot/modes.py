"""What the user's hand does in the two demonstration modes, as forces on the TCP.

- kinesthetic: a virtual spring-damper from the TCP toward the dragged target,
  F = k_h (target − x) − d_h ẋ, saturated at :data:`MAX_HAND_FORCE` (a drag gizmo far away must
  not yank the arm);
- velocity: :class:`LineGuide` keeps the arm stiff across the straight start→goal line (an
  impedance with K·(I − uuᵀ)) and lets the hand push only along u, toward the target's
  projection clamped to the segment, so the user demonstrates speed while the path stays the line.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from planner.arrays import FloatArray
from robot.controller import ImpedanceGains
from robot.exceptions import InvalidRobotInputError

Mode = Literal["hold", "kinesthetic", "velocity", "execute"]
MODES: tuple[Mode, ...] = ("hold", "kinesthetic", "velocity", "execute")
HAND_STIFFNESS = 300.0  # N/m: a firm but yielding grip (20 cm lag → 60 N, clipped at 30 N)
HAND_DAMPING = 60.0  # N s/m: ≈ critical for the arm's ~3 kg TCP mass
MAX_HAND_FORCE = 30.0  # N: what a person comfortably applies to guide an arm
# An arm off the line when the mode starts is pulled back by at most K·2 cm (40 N at 2000 N/m),
# not thrown onto it with K times the full offset.
MAX_LINE_PULL_M = 0.02
FREE_DAMPING = 5.0  # N s/m Cartesian damping in the compliant modes: a released arm settles, drags stay light


def as_mode(value: object) -> Mode:
    """``value`` as one of :data:`MODES`, or :class:`InvalidRobotInputError` naming the known ones."""
    for mode in MODES:
        if value == mode:
            return mode
    raise InvalidRobotInputError("mode", f"unknown mode {value!r} (known: {', '.join(MODES)})")


def _saturate(force: FloatArray) -> FloatArray:
    norm = math.sqrt(float(force @ force))
    return force * (MAX_HAND_FORCE / norm) if norm > MAX_HAND_FORCE else force


def hand_force(target: FloatArray, x: FloatArray, v: FloatArray) -> FloatArray:
    """Kinesthetic hand: spring-damper force (N) on the TCP at ``x`` moving at ``v`` toward ``target``."""
    return _saturate(HAND_STIFFNESS * (target - x) - HAND_DAMPING * v)


def push_force(target: FloatArray, x: FloatArray) -> FloatArray:
    """A push on an executing arm: the hand's spring alone, k_h (target − x), saturated (its damping
    would read as holding the moving arm back)."""
    return _saturate(HAND_STIFFNESS * (target - x))


class LineGuide:
    """The velocity-demonstration constraint along the segment start→goal (metres, N/m, N s/m).

    Example:
        >>> from planner import load_scenario
        >>> ctx = load_scenario("scenario-1")
        >>> guide = LineGuide(ctx.start, ctx.goal, ImpedanceGains())
        >>> f = guide.hand_force(ctx.goal, x=ctx.start, v=np.zeros(3))
        >>> round(float(np.linalg.norm(f)), 1), bool(np.allclose(f / 30.0, guide.direction))   # 30 N along u
        (30.0, True)
    """

    def __init__(self, start: FloatArray, goal: FloatArray, gains: ImpedanceGains) -> None:
        self.start = np.array(start, dtype=float)
        self.length = float(np.linalg.norm(goal - start))
        self.direction = (goal - start) / self.length
        along = np.outer(self.direction, self.direction)
        across = np.eye(3) - along
        self.stiffness = gains.stiffness * across  # free along the line: no spring pulls it back
        self.damping = gains.translational_damping * across + FREE_DAMPING * along

    def anchor(self, x: FloatArray) -> FloatArray:
        """The spring's set point for a TCP at ``x``: toward the line, at most :data:`MAX_LINE_PULL_M` away."""
        rel = x - self.start
        off = rel - float(rel @ self.direction) * self.direction  # ⊥ offset from the line
        dist = math.sqrt(float(off @ off))
        if dist <= MAX_LINE_PULL_M:
            return self.start  # K·(I − uuᵀ) sees only the ⊥ part: any point on the line will do
        pulled: FloatArray = x - off * (MAX_LINE_PULL_M / dist)
        return pulled

    def hand_force(self, target: FloatArray, x: FloatArray, v: FloatArray) -> FloatArray:
        """The hand's pull along the line only, toward ``target``'s projection kept on the segment."""
        u = self.direction
        s_target = min(max(float((target - self.start) @ u), 0.0), self.length)
        s_now = float((x - self.start) @ u)
        return _saturate((HAND_STIFFNESS * (s_target - s_now) - HAND_DAMPING * float(v @ u)) * u)
