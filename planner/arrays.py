"""Array type aliases shared by the planner and the robot packages (numpy's typing, one name each)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]  # any shape of float64: positions in m, times in s, weights, ...
BoolArray = npt.NDArray[np.bool_]  # masks, e.g. which candidates or segments qualify
IntArray = npt.NDArray[np.intp]  # indices into another array
