"""How long a recorded demonstration may be: the cap at which a recording stops by itself, and the
bound every demonstration handed to a session is checked against before the session lock is taken.

A demonstration takes seconds to a minute; 2 minutes bounds a forgotten "Start demonstration"
(after 60 minutes a live redraw cost 239 ms and 10.8 MB, and a 10⁶-sample demonstration held the
session lock for 5.4 s and added 240 MB to the database).

Example:
    >>> check_recording_size({"t": [0.0, 0.01, 0.02], "x": [[0.4, 0.0, 0.2]] * 3})
    >>> try:
    ...     check_recording_size({"t": [0.0, 600.0], "x": [[0.4, 0.0, 0.2]] * 2})
    ... except DemonstrationRejectedError as exc:
    ...     print(exc)
    demonstration rejected: t: lasts 600.0 s; a recording stops by itself at 120 s
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from app.domain.exceptions import DemonstrationRejectedError

MAX_RECORDING_S = 120.0  # the cap (module doc): a recording in the browser stops by itself here
RECORDING_RATE_HZ = 100.0  # the arms record the TCP at 100 Hz (robot.recorder, and the real arm's clock)
# the page checks the cap 6 times a second, behind the tab's queue of actions: a recording may overrun it a little
RECORDING_SLACK_S = 5.0
MAX_RECORDING_SAMPLES = math.ceil((MAX_RECORDING_S + RECORDING_SLACK_S) * RECORDING_RATE_HZ) + 1


def check_recording_size(trajectory: Any) -> None:
    """Refuse, in one line, a demonstration with more samples or a longer duration than a recording
    can make (cheap: it reads the length and the two end times only, so it runs before any lock)."""
    t = trajectory.get("t") if isinstance(trajectory, Mapping) else getattr(trajectory, "t", None)
    try:
        n = len(t)  # type: ignore[arg-type]
    except TypeError:
        return  # not a sequence: the full validation names what is wrong with it
    if n > MAX_RECORDING_SAMPLES:
        raise DemonstrationRejectedError(
            "t", f"has {n} samples; a recording makes at most {MAX_RECORDING_SAMPLES} ({MAX_RECORDING_S:g} s at 100 Hz)"
        )
    try:
        duration = float(t[-1]) - float(t[0])  # type: ignore[index]
    except (TypeError, ValueError, IndexError):
        return
    if duration > MAX_RECORDING_S + RECORDING_SLACK_S:
        raise DemonstrationRejectedError(
            "t", f"lasts {duration:.1f} s; a recording stops by itself at {MAX_RECORDING_S:g} s"
        )
