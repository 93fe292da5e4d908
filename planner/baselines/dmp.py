"""Discrete dynamic movement primitive with a dynamic potential field around the obstacle.

The baseline of the paper's comparison study: a DMP learned from ONE demonstration reproduces
its shape and timing, generalises to a new start/goal by construction, and avoids the obstacle
through a Park-style dynamic potential field — it has no notion of preferences, so it cannot
know *why* the demonstration went where it went.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from planner.arrays import FloatArray
from planner.exceptions import InvalidInputError, InvalidTrajectoryError
from planner.model.context import Context
from planner.model.trajectory import N_SAMPLES, Trajectory

# Integration step of the transformation system (s); 2 ms keeps Euler stable for K = 150.
_DT = 0.002


@dataclass(frozen=True)
class DynamicPotentialField:
    """Park et al. (2008) dynamic potential around a spherical obstacle.

    With ``r = x − c`` (position relative to the obstacle centre), ``p = ‖r‖ − R`` the distance to
    the obstacle surface (m) and ``θ`` the angle between the velocity ``v`` and ``r``::

        U(x, v) = λ (−cos θ)^β ‖v‖ / p     if cos θ < 0 (moving towards the obstacle), else 0

    and the coupling acceleration is ``−∇ₓU``: it only acts while the arm heads for the obstacle,
    grows with speed and falls off with distance, so a motion passing by is left alone.
    ``gain`` is λ (m²/s² per (m/s) · m, i.e. m²/s), ``beta`` is β (dimensionless, ≥ 1).

    Example:
        >>> field = DynamicPotentialField()
        >>> a = field.acceleration(np.array([0.3, 0, 0.1]), np.array([0.5, 0, 0]),
        ...                        np.array([0.5, 0, 0.1]), 0.1)
        >>> bool(a[0] < 0)   # pushes back, away from the obstacle ahead
        True
    """

    # λ: the smallest gain that kept ≥ 3 cm off the sphere when a start/obstacle move made the
    # unmodified DMP graze it, while shifting the training reproduction's clearance by < 2 cm
    gain: float = 0.02
    beta: float = 2.0
    # Closest surface distance used in 1/p (m): keeps the field finite if a sample touches the sphere.
    min_distance: float = 0.005

    def potential(self, x: FloatArray, v: FloatArray, center: FloatArray, radius: float) -> float:
        """U(x, v) in m²/s² (per unit mass)."""
        r = x - center
        nr, nv = float(np.linalg.norm(r)), float(np.linalg.norm(v))
        if nr < 1e-9 or nv < 1e-9:
            return 0.0
        cos = float(v @ r) / (nr * nv)
        if cos >= 0.0:
            return 0.0
        p = max(nr - radius, self.min_distance)
        return float(self.gain * (-cos) ** self.beta * nv / p)

    def acceleration(self, x: FloatArray, v: FloatArray, center: FloatArray, radius: float) -> FloatArray:
        """The coupling term −∇ₓU(x, v) in m/s² (zero when moving away or at rest)."""
        r = x - center
        nr, nv = float(np.linalg.norm(r)), float(np.linalg.norm(v))
        if nr < 1e-9 or nv < 1e-9:
            return np.zeros(3)
        cos = float(v @ r) / (nr * nv)
        if cos >= 0.0:
            return np.zeros(3)
        raw_p = nr - radius
        p = max(raw_p, self.min_distance)
        grad_cos = v / (nv * nr) - cos * r / nr**2
        # the clamp makes p constant below min_distance, so its gradient vanishes there
        grad_p = r / nr if raw_p > self.min_distance else np.zeros(3)
        grad = (
            self.gain
            * nv
            * (-self.beta * (-cos) ** (self.beta - 1.0) * grad_cos / p - (-cos) ** self.beta * grad_p / p**2)
        )
        coupling: FloatArray = -grad
        return coupling


@dataclass
class DMP:
    """A 3-D discrete DMP (Ijspeert et al. 2013 in the Pastor et al. 2009 form used by Park 2008).

    Per Cartesian axis, with phase ``s`` (τ ṡ = −α_s s, s(0) = 1), stiffness ``K``, damping
    ``D = 2√K`` (critically damped), start ``x₀`` and goal ``g``::

        τ v̇ = K (g − x) − D v − K (g − x₀) s + K f(s) + τ² a_obs(x, v)
        τ ẋ = v
        f(s) = Σᵢ ψᵢ(s) wᵢ s / Σᵢ ψᵢ(s),   ψᵢ(s) = exp(−hᵢ (s − cᵢ)²)

    ``fit`` learns ``wᵢ`` by locally weighted regression from one demonstration and keeps its
    duration as τ (s); ``rollout`` integrates from a new start to a new goal with the obstacle's
    dynamic potential (``a_obs``, m/s²) added. This form (rather than scaling f by g − x₀) stays
    well-posed when an axis has g ≈ x₀, as the study scenes do.

    Example:
        >>> from planner import load_scenario, validate_demonstration
        >>> from planner.synthetic.demonstrators import PRESETS
        >>> train, new = load_scenario("scenario-1"), load_scenario("scenario-2")
        >>> raw = PRESETS["slow-near"].demonstrate(train, np.random.default_rng(0))
        >>> traj = DMP().fit(validate_demonstration(train, raw)).rollout(new)
        >>> bool(np.linalg.norm(traj.x[-1] - new.goal) < 0.01)
        True
    """

    n_basis: int = 30
    stiffness: float = 150.0
    alpha_s: float = 4.0
    potential: DynamicPotentialField | None = field(default_factory=DynamicPotentialField)
    weights: FloatArray | None = None
    tau: float | None = None

    def _basis(self, s: FloatArray, normalise: bool = True) -> FloatArray:
        centres = np.exp(-self.alpha_s * np.linspace(0.0, 1.0, self.n_basis))
        widths = 1.0 / np.maximum(np.diff(centres, append=centres[-1] / 2.0) ** 2, 1e-8)
        psi: FloatArray = np.exp(-widths * (s[:, None] - centres) ** 2)
        if not normalise:
            return psi
        normalised: FloatArray = psi / np.maximum(psi.sum(axis=1, keepdims=True), 1e-12)
        return normalised

    def fit(self, demonstration: Trajectory) -> DMP:
        """Learn the forcing term from one timed demonstration; returns ``self``."""
        if not isinstance(demonstration, Trajectory):
            raise InvalidTrajectoryError("demonstration", "expected a planner.Trajectory")
        if demonstration.t.shape[0] < 5:
            raise InvalidTrajectoryError("demonstration.t", "needs at least 5 samples to fit a DMP")
        if self.n_basis < 2:
            raise InvalidInputError("n_basis", f"needs at least 2 basis functions, got {self.n_basis}")
        tau = demonstration.duration
        # resample on a uniform grid so finite differences and the regression are well conditioned
        t = np.linspace(0.0, tau, max(200, 2 * demonstration.t.shape[0]))
        x = np.column_stack(
            [np.interp(t, demonstration.t - demonstration.t[0], demonstration.x[:, i]) for i in range(3)]
        )
        dt = t[1] - t[0]
        xd = np.gradient(x, dt, axis=0)
        xdd = np.gradient(xd, dt, axis=0)
        s = np.exp(-self.alpha_s * t / tau)
        k, d = self.stiffness, 2.0 * np.sqrt(self.stiffness)
        x0, g = x[0], x[-1]
        v = tau * xd
        target = (tau * tau * xdd + d * v) / k - (g - x) + (g - x0) * s[:, None]
        # Ijspeert's locally weighted regression: one weighted fit per basis, so neighbouring
        # weights cannot oscillate against each other (a global least squares does, near s → 0)
        psi = self._basis(s, normalise=False)
        num = psi.T @ (s[:, None] * target)
        den = psi.T @ (s * s)
        self.weights = num / np.maximum(den, 1e-10)[:, None]
        self.tau = tau
        return self

    def rollout(self, context: Context, n: int = N_SAMPLES, avoid_obstacle: bool = True) -> Trajectory:
        """Integrate from ``context.start`` to ``context.goal``; ``n`` equally timed samples."""
        if self.weights is None or self.tau is None:
            raise InvalidInputError("dmp", "not fitted: call fit(demonstration) before rollout")
        if n < 2:
            raise InvalidInputError("n", f"needs at least 2 samples, got {n}")
        tau, k = self.tau, self.stiffness
        d = 2.0 * np.sqrt(k)
        x0, g = np.array(context.start, float), np.array(context.goal, float)
        field_ = self.potential if avoid_obstacle else None
        # run past τ so the critically damped tail settles onto the goal (the phase is ~0 by then)
        steps = int(np.ceil(1.5 * tau / _DT))
        xs, vs = np.empty((steps + 1, 3)), np.empty((steps + 1, 3))
        x, v = x0.copy(), np.zeros(3)
        xs[0], vs[0] = x, v
        # the phase does not depend on the state: evaluate the forcing term for all steps at once
        phase = np.exp(-self.alpha_s * np.arange(steps) * _DT / tau)
        drive = k * ((self._basis(phase) * phase[:, None]) @ self.weights - np.outer(phase, g - x0))
        for i in range(steps):
            acc = k * (g - x) - d * v + drive[i]
            if field_ is not None:
                acc = acc + tau * tau * field_.acceleration(
                    x, v / tau, context.obstacle_center, context.obstacle_radius
                )
            v = v + acc / tau * _DT
            x = x + v / tau * _DT
            xs[i + 1], vs[i + 1] = x, v / tau
        t_all = np.arange(steps + 1) * _DT
        t = np.linspace(0.0, t_all[-1], n)
        x_out = np.column_stack([np.interp(t, t_all, xs[:, i]) for i in range(3)])
        v_out = np.column_stack([np.interp(t, t_all, vs[:, i]) for i in range(3)])
        return Trajectory(t=t, x=x_out, v=v_out)


def dmp_plan(context: Context, demonstration: Trajectory, n: int = N_SAMPLES) -> Trajectory:
    """Fit a DMP to ``demonstration`` and roll it out in ``context``, in one call.

    The simulated study's comparison fits once and rolls out per scene (``DMP().fit(demo).rollout``),
    so that fitting is not counted as planning time.
    """
    return DMP().fit(demonstration).rollout(context, n=n)
