"""Run ``n`` jobs at once, one thread each, as ``n`` participants working side by side would.

Example:
    >>> results = [0] * 3
    >>> elapsed = side_by_side(3, lambda i: results.__setitem__(i, i * i), "square")
    >>> results
    [0, 1, 4]
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable


def side_by_side(n: int, job: Callable[[int], None], name: str = "job") -> float:
    """Start ``job(0) … job(n-1)`` on threads ``<name>-1 …``, wait for all; returns the wall time (s)."""
    threads = [threading.Thread(target=job, args=(i,), name=f"{name}-{i + 1}") for i in range(n)]
    t0 = time.perf_counter()
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    return time.perf_counter() - t0
