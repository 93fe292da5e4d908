"""Keeps the last valid physics state so a diverged step can be undone instead of corrupting the arm.

MuJoCo answers a non-finite state by resetting the data to the model's default pose and counting
a warning; :class:`StateGuard` notices either sign (non-finite numbers, a new instability warning)
and restores the integration state saved after the last good step.
"""

from __future__ import annotations

import mujoco
import numpy as np

_INSTABILITY = (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL, mujoco.mjtWarning.mjWARN_BADQACC)
_STATE = mujoco.mjtState.mjSTATE_INTEGRATION  # qpos, qvel, act, ctrl, applied forces, mocap, time


class StateGuard:
    """The last good integration state of one ``MjData``.

    Example (the simulator saves after every good step and restores after a diverged one):
        >>> from planner import load_scenario
        >>> from robot.scene import build_scene
        >>> model = build_scene(load_scenario("scenario-1")).model
        >>> data = mujoco.MjData(model)
        >>> guard = StateGuard(model, data)        # saves the current state
        >>> before = guard.warnings()
        >>> data.qvel[:] = np.nan                  # as a diverged step leaves it
        >>> guard.diverged(before)
        True
        >>> guard.restore()
        >>> bool(np.isfinite(data.qvel).all())
        True
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.model = model
        self.data = data
        self._state = np.empty(mujoco.mj_stateSize(model, _STATE))
        self.save()

    def warnings(self) -> int:
        """How many instability warnings MuJoCo has counted so far."""
        w = self.data.warning
        return sum(int(w[k].number) for k in _INSTABILITY)

    def diverged(self, warnings_before: int) -> bool:
        """True if the state is non-finite or MuJoCo warned of instability since ``warnings_before``."""
        d = self.data
        finite = bool(np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel)))
        return not finite or self.warnings() != warnings_before

    def save(self) -> None:
        """Remember the current state as the last good one."""
        mujoco.mj_getState(self.model, self.data, self._state, _STATE)

    def restore(self) -> None:
        """Go back to the last good state, external forces cleared, derived quantities recomputed."""
        mujoco.mj_setState(self.model, self.data, self._state, _STATE)
        self.data.qfrc_applied[:] = 0.0
        mujoco.mj_forward(self.model, self.data)
