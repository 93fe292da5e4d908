"""What a push means: a force on the hand during execution, read as a deformation of the rest of the plan.

PHI (Bajcsy et al. 2017) deforms the next n waypoints of the planned trajectory from the push time
along the smoothest shape that moves the first of them:

    A = the (n+2)×n matrix of (1, −2, 1) finite differences,  R = AᵀA,  H = R⁻¹e₁·√n / ‖R⁻¹e₁‖,

(H minimises the squared second differences ‖Ah‖² among shapes with a given first displacement,
zero beyond both ends; ‖H‖ = √n). prefteach splits the push's mean force f (N) at the push point
into its component across the motion, f⊥, and along it, f∥ = f·t̂ (t̂: the plan's direction there):

- **path**: the n samples move by x_j += ``ADMITTANCE``·H_j·f⊥ (metres per newton);
- **speed**: the same samples' speeds scale by 1 + ``SPEED_GAIN``·f∥·H_j/max H (forward = faster,
  held back = slower), by re-timing the plan (positions unchanged).

Path and speed learn separately, each from its deformed trajectory against the planned one, through
the learner: the paper's coactive step θ ← θ + α(Φ(ξ_deformed) − Φ(ξ_planned)) (default, PHI's
update in prefteach's features) or the projected learner. Why not the projected one by default: it
keeps only what the trajectory model can fly and only steps that bring the whole plan nearer, and a
push's local bump is neither, so on every path push tried (scenarios 1, 2, 20 N up at four phases)
it left the path weights unchanged; its speed steps work as the paper's do. A component under
``FORCE_FLOOR`` teaches nothing (it is the hand resting on the arm, not a preference). PHI's own
online update (all features at once, a cost convention, weights clipped) is a baseline apart
(:mod:`planner.baselines.phi` keeps the offline windowed deformation its comparison uses; the H here
is jaco_learning's online one).

Example:
    >>> deformation_shape(3).round(3).tolist()
    [1.155, 1.155, 0.577]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from planner._validate import as_array, as_float
from planner.arrays import FloatArray
from planner.exceptions import InvalidInputError
from planner.learning.incremental import check_learner
from planner.learning.preprocess import validate_demonstration
from planner.learning.projected_learner import projected_learn
from planner.learning.update_rules import ALPHA, coactive_update
from planner.model.context import Context
from planner.model.trajectory import Trajectory
from planner.optimise.planning import Plan
from planner.reward.features import NEAR_DISTANCE_M, feature_counts
from planner.reward.weights import Weights

PUSH_LEARNERS = ("projected", "paper")  # the belief learns from comparisons, not yet from pushes
DEFORMED_SAMPLES = 12  # n: plan samples a push deforms, 15 % of the N = 80 (PHI deforms 5 of its waypoints)
ADMITTANCE = 0.002  # m/N: a 20 N push (the synthetic people's cap) bends the path by up to ≈ 6 cm
SPEED_GAIN = 0.02  # 1/N: a 20 N push along the motion changes the speed there by up to 40 %
FORCE_FLOOR = 2.0  # N: a component this small is a hand resting on the arm, not a preference
SPEED_FACTORS = (0.5, 2.0)  # the speed deformation never halves or doubles a sample's speed beyond these


@dataclass(frozen=True)
class Push:
    """A push on the hand during execution: it starts ``time_s`` seconds into the plan's motion and
    lasts as long as its ``force_n`` trace, K×3 newtons (world frame) sampled every ``dt_s`` seconds.

    Example:
        >>> push = Push(time_s=2.0, force_n=[[0.0, 0.0, 10.0]] * 200, dt_s=0.001)
        >>> push.duration_s, push.mean_force.tolist()
        (0.2, [0.0, 0.0, 10.0])
    """

    time_s: float
    force_n: FloatArray
    dt_s: float = 0.001

    def __post_init__(self) -> None:
        object.__setattr__(self, "time_s", as_float(self.time_s, "push.time_s"))
        object.__setattr__(self, "dt_s", as_float(self.dt_s, "push.dt_s"))
        force = as_array(self.force_n, "push.force_n", (None, 3))
        if force.shape[0] < 1:
            raise InvalidInputError("push.force_n", "needs at least one force sample (K×3 newtons)")
        force.setflags(write=False)
        object.__setattr__(self, "force_n", force)
        if self.time_s < 0:
            raise InvalidInputError("push.time_s", f"must be ≥ 0 s into the motion, got {self.time_s}")
        if self.dt_s <= 0:
            raise InvalidInputError("push.dt_s", f"must be a positive sample period in seconds, got {self.dt_s}")

    @property
    def duration_s(self) -> float:
        """How long the push lasted (s): K·dt."""
        return float(self.force_n.shape[0] * self.dt_s)

    @property
    def mean_force(self) -> FloatArray:
        """The trace's mean force (N), the u_h the deformation applies."""
        out: FloatArray = self.force_n.mean(axis=0)
        return out


@dataclass(frozen=True)
class PushLesson:
    """What one push taught: the new ``weights``, the ``understood`` words (``{"path": "higher",
    "speed_near": "slower"}``; keys ``path``, ``speed_near``, ``speed_far``, only what was read), the
    ``deformed`` trajectory (path and timing both deformed) and the force across and along the motion (N).

    Example:
        >>> PushLesson(Weights(), {"path": "higher"}, None, 12.0, 0.0).understood
        {'path': 'higher'}
    """

    weights: Weights
    understood: dict[str, str]
    deformed: Trajectory | None
    force_across_n: float
    force_along_n: float
    segment: tuple[int, int] = field(default=(0, 0))  # plan samples [first, last) the push deformed


def deformation_shape(n: int) -> FloatArray:
    """H = R⁻¹e₁·√n/‖R⁻¹e₁‖ for R = AᵀA, A the (n+2)×n (1, −2, 1) finite-difference matrix."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise InvalidInputError("n", f"must be a positive whole number of samples, got {n!r}")
    a = np.zeros((n + 2, n))
    for j in range(n):
        a[j : j + 3, j] = (1.0, -2.0, 1.0)
    h = np.linalg.solve(a.T @ a, np.eye(n)[:, 0])
    out: FloatArray = h * np.sqrt(n) / np.linalg.norm(h)
    return out


def learn_from_push(
    context: Context,
    weights: Weights,
    plan: Plan,
    push: Push,
    learner: str = "paper",
    alpha: float = ALPHA,
) -> PushLesson:
    """Read ``push`` on the executed ``plan`` (planned in ``context`` with ``weights``) and learn from it.

    Raises :class:`planner.InvalidInputError` for a learner outside :data:`PUSH_LEARNERS`, a push
    that starts after the motion ends, or inputs of the wrong type.
    """
    check_learner(learner)
    if learner not in PUSH_LEARNERS:
        raise InvalidInputError("learner", f"pushes teach through {' or '.join(PUSH_LEARNERS)}, got {learner!r}")
    if not isinstance(plan, Plan) or not isinstance(push, Push) or not isinstance(weights, Weights):
        raise InvalidInputError("push", "expected Weights, the executed Plan and a Push")
    tr = plan.trajectory
    if push.time_s >= tr.t[-1]:
        raise InvalidInputError("push.time_s", f"{push.time_s:.2f} s is after the motion ended ({tr.t[-1]:.2f} s)")
    k = int(np.searchsorted(tr.t, tr.t[0] + push.time_s))
    end = min(k + DEFORMED_SAMPLES, tr.t.size - 1)  # the goal never moves
    h = deformation_shape(max(end - k, 1))[: end - k]
    tangent = _direction(tr, k)
    f = push.mean_force
    along = float(f @ tangent)
    across = f - along * tangent
    understood: dict[str, str] = {}
    current = weights
    x, t = tr.x.copy(), tr.t.copy()
    if np.linalg.norm(across) >= FORCE_FLOOR and end > k:
        x[k:end] += ADMITTANCE * h[:, None] * across
        current = _learn(context, current, tr, Trajectory(t=tr.t, x=x), learner, alpha, "path")
        understood["path"] = _path_word(context, tr.x[k], across)
    if abs(along) >= FORCE_FLOOR and end > k:
        factor = np.clip(1.0 + SPEED_GAIN * along * h / h.max(), *SPEED_FACTORS)
        dt = np.diff(tr.t)
        dt[k:end] /= factor
        t = np.concatenate([[tr.t[0]], tr.t[0] + np.cumsum(dt)])
        current = _learn(context, current, tr, Trajectory(t=t, x=tr.x), learner, alpha, "velocity")
        near = np.linalg.norm(tr.x[k] - context.obstacle_center) < NEAR_DISTANCE_M
        understood["speed_near" if near else "speed_far"] = "faster" if along > 0 else "slower"
    deformed = Trajectory(t=t, x=x) if understood else None
    return PushLesson(current, understood, deformed, float(np.linalg.norm(across)), along, (k, end))


def _learn(
    context: Context, weights: Weights, planned: Trajectory, deformed: Trajectory, learner: str, alpha: float, part: str
) -> Weights:
    """One update of ``part`` from the deformed trajectory against the planned one."""
    if learner == "projected":
        return projected_learn(context, validate_demonstration(context, deformed), weights, part, alpha)
    h = feature_counts(context, deformed, weights.feature_set)
    r = feature_counts(context, planned, weights.feature_set)
    return coactive_update(weights, h, r, alpha, part)


def _direction(trajectory: Trajectory, k: int) -> FloatArray:
    """The unit direction of motion at sample k: the plan's velocity, or its chord where it is at rest."""
    v: Any = trajectory.v[k] if trajectory.v is not None else np.zeros(3)
    if np.linalg.norm(v) < 1e-6:
        j = min(k + 1, trajectory.t.size - 1)
        v = trajectory.x[j] - trajectory.x[max(j - 1, 0)]
    out: FloatArray = np.asarray(v, dtype=float) / max(float(np.linalg.norm(v)), 1e-12)
    return out


def _path_word(context: Context, point: ArrayLike, across: FloatArray) -> str:
    """``higher`` / ``lower`` for a mostly vertical push, else ``closer`` / ``farther`` (to the obstacle)."""
    if abs(across[2]) >= np.linalg.norm(across[:2]):
        return "higher" if across[2] > 0 else "lower"
    toward = (context.obstacle_center - np.asarray(point, dtype=float))[:2]
    return "closer" if float(across[:2] @ toward) > 0 else "farther"
