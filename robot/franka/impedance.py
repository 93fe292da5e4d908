"""The Cartesian impedance of each mode on a real arm, as franky's 6×6 stiffness and damping matrices.

franky's ``CartesianImpedanceTracker`` computes the wrench  F = K (x* − x) + D (ẋ* − ẋ)  (plus the
model's inertial feed-forward Λ ẍ*) and sends the joint torques Jᵀ F; libfranka adds gravity. Rows
and columns are ordered [x, y, z, rx, ry, rz] (N/m, Nm/rad; N s/m, Nm s/rad), base frame.

- hold / execute: K_t = k I (k = ``gains.stiffness``), critical damping d = 2ζ√(k m) (m = 3 kg
  nominal TCP mass, as :class:`robot.ImpedanceGains`);
- kinesthetic: K_t = 0 and a light damping :data:`robot.modes.FREE_DAMPING` (5 N s/m): the arm is
  transparent and gravity compensated; with a virtual hand (a drag gizmo) K_t = k_h I,
  D_t = d_h I (:data:`robot.modes.HAND_STIFFNESS`, :data:`robot.modes.HAND_DAMPING`), the hand's
  spring of :func:`robot.modes.hand_force`;
- velocity: K_t = k (I − uuᵀ) (+ k_h uuᵀ with a virtual hand) and D_t = d (I − uuᵀ) + d_free uuᵀ:
  stiff across the start→goal direction u, compliant along it.

The rotation is stiff in every mode (K_r = ``gains.rotational_stiffness``): the gripper stays down.

Example:
    >>> from robot.controller import ImpedanceGains
    >>> k, d = mode_impedance("velocity", ImpedanceGains(), direction=np.array([0.0, 1.0, 0.0]))
    >>> np.round(np.diag(k), 1).tolist()   # stiff in x and z, free along y, rotations stiff
    [2000.0, 0.0, 2000.0, 150.0, 150.0, 150.0]
    >>> round(float(d[1, 1]), 1), round(float(d[0, 0]), 1)   # N s/m along and across the line
    (5.0, 154.9)
"""

from __future__ import annotations

import numpy as np

from planner.arrays import FloatArray
from robot.controller import ImpedanceGains
from robot.modes import FREE_DAMPING, HAND_DAMPING, HAND_STIFFNESS, Mode


def _semidefinite(m: FloatArray) -> FloatArray:
    """``m`` symmetrised with its eigenvalues clipped at 0 (and 1e-9 added): positive semidefinite for sure."""
    w, v = np.linalg.eigh(0.5 * (m + m.T))
    out: FloatArray = (v * (np.maximum(w, 0.0) + 1e-9)) @ v.T
    return 0.5 * (out + out.T)


def mode_impedance(
    mode: Mode, gains: ImpedanceGains, direction: FloatArray | None = None, hand: bool = False
) -> tuple[FloatArray, FloatArray]:
    """Stiffness K (6×6) and damping D (6×6) for ``mode``; ``direction`` (unit, 3) is the velocity line's u.

    ``hand``: a virtual hand pulls the TCP (kinesthetic/velocity), so its spring is added.
    """
    k_t, d_t = np.eye(3), np.eye(3)
    if mode in ("hold", "execute"):
        k_t = gains.stiffness * np.eye(3)
        d_t = gains.translational_damping * np.eye(3)
    elif mode == "kinesthetic":
        k_t = (HAND_STIFFNESS if hand else 0.0) * np.eye(3)
        d_t = (HAND_DAMPING if hand else FREE_DAMPING) * np.eye(3)
    else:
        if direction is None:
            raise ValueError("the velocity mode needs the line's direction")
        along = np.outer(direction, direction)
        across = np.eye(3) - along
        k_t = gains.stiffness * across + (HAND_STIFFNESS if hand else 0.0) * along
        d_t = gains.translational_damping * across + (HAND_DAMPING if hand else FREE_DAMPING) * along
        # I − uuᵀ in floating point has eigenvalues like −1e-13, which franky refuses as not semidefinite
        k_t, d_t = _semidefinite(k_t), _semidefinite(d_t)
    k = np.zeros((6, 6))
    d = np.zeros((6, 6))
    k[:3, :3], d[:3, :3] = k_t, d_t
    k[3:, 3:] = gains.rotational_stiffness * np.eye(3)
    d[3:, 3:] = gains.rotational_damping * np.eye(3)
    return k, d
