"""Records the TCP path with timestamps: the demonstration (or the executed motion) as a Trajectory.

Samples are taken every ``period_steps`` physics steps (default 10 → 100 Hz, ample for motions of
a few Hz and it keeps a 30 s demonstration at 3000 samples). Times start at 0 at :meth:`start`.
"""

from __future__ import annotations

import numpy as np

from planner import Trajectory
from planner.arrays import FloatArray
from robot.exceptions import ModeError


class TcpRecorder:
    """Accumulates (t, x, v) samples between :meth:`start` and :meth:`stop` (s from the start, m, m/s).

    Example:
        >>> rec = TcpRecorder(period_steps=10)
        >>> rec.start(sim_time=4.2)
        >>> rec.sample(4.2, np.array([0.4, 0.0, 0.2]), np.zeros(3))   # the simulator samples every 10th step
        >>> rec.sample(4.21, np.array([0.401, 0.0, 0.2]), np.array([0.1, 0.0, 0.0]))
        >>> demo = rec.stop()               # planner.Trajectory with t, x, v
        >>> np.round(demo.t, 3).tolist(), demo.v[1].tolist()
        ([0.0, 0.01], [0.1, 0.0, 0.0])
    """

    def __init__(self, period_steps: int = 10) -> None:
        self.period_steps = period_steps
        self.active = False
        self._t0 = 0.0
        self._t: list[float] = []
        self._x: list[FloatArray] = []
        self._v: list[FloatArray] = []

    def start(self, sim_time: float) -> None:
        """Drop any previous samples and record from ``sim_time`` on."""
        self.active = True
        self._t0 = sim_time
        self._t, self._x, self._v = [], [], []

    def sample(self, sim_time: float, x: FloatArray, v: FloatArray) -> None:
        """Append one sample (copies ``x`` and ``v``)."""
        self._t.append(sim_time - self._t0)
        self._x.append(np.array(x, dtype=float))
        self._v.append(np.array(v, dtype=float))

    @property
    def samples(self) -> int:
        """Number of samples recorded so far."""
        return len(self._t)

    def snapshot(self) -> Trajectory | None:
        """The samples so far as a Trajectory (None with fewer than 2), recording continues."""
        if len(self._t) < 2:
            return None
        return Trajectory(t=np.array(self._t), x=np.array(self._x), v=np.array(self._v))

    def stop(self) -> Trajectory:
        """End recording and return the samples; needs at least 2 (record ≥ 20 ms)."""
        if not self.active:
            raise ModeError("the recorder is not running; call start_recording() first")
        self.active = False
        traj = self.snapshot()
        if traj is None:
            raise ModeError("the recording holds fewer than 2 samples; record for at least 20 ms of simulated time")
        return traj
