"""What differs between a Franka Panda and a Franka Research 3 (FR3) for prefteach: joint and torque limits.

The two arms share their kinematics (the same Denavit–Hartenberg parameters, so the simulated
Panda's gripper-down IK and :data:`planner.model.reach.GRIPPER_DOWN_REACH` apply to both), but their
joint ranges differ: the FR3's joint 6 starts at 0.5445 rad (the Panda's at −0.0175), its joint 4
stops at −0.1518 rad (Panda −0.0698), and joints 1, 3, 5, 7 have other ranges. Values in rad, from
Franka's datasheets (FR3: as franky-sim 1.0.4's ``fr3.xml``; Panda: as the shipped
``robot/assets/panda`` URDF). Torque limits (Nm) are the same: 87 for joints 1–4, 12 for 5–7. Cartesian limits: 1.7 m/s
and 13 m/s² for both (franky reports its own as ``translation_velocity_limit.max``).

Example:
    >>> low, high = joint_limits("fr3")
    >>> round(float(low[5]), 4), round(float(joint_limits("panda")[0][5]), 4)   # joint 6 differs most
    (0.5445, -0.0175)
"""

from __future__ import annotations

import numpy as np

from planner.arrays import FloatArray

FR3_JOINT_LIMITS: tuple[FloatArray, FloatArray] = (
    np.array([-2.7437, -1.7837, -2.9007, -3.0421, -2.8065, 0.5445, -3.0159]),
    np.array([2.7437, 1.7837, 2.9007, -0.1518, 2.8065, 4.5169, 3.0159]),
)
PANDA_JOINT_LIMITS: tuple[FloatArray, FloatArray] = (
    np.array([-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]),
    np.array([2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]),
)
TORQUE_LIMITS_NM = np.array([87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0])
MAX_SPEED_M_S = 1.7  # both arms' Cartesian limits (Franka datasheets)
MAX_ACCELERATION_M_S2 = 13.0


def joint_limits(model: str) -> tuple[FloatArray, FloatArray]:
    """Joint ranges (low, high; rad) of ``"fr3"`` or ``"panda"``; an unknown model gets the tighter of both."""
    if model == "fr3":
        return FR3_JOINT_LIMITS
    if model == "panda":
        return PANDA_JOINT_LIMITS
    low = np.maximum(FR3_JOINT_LIMITS[0], PANDA_JOINT_LIMITS[0])
    return low, np.minimum(FR3_JOINT_LIMITS[1], PANDA_JOINT_LIMITS[1])
