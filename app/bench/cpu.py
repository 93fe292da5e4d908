"""CPU seconds of a process and of every process below it, read from Linux's ``/proc``.

The load bench reports the CPU each server process used (the web server and each participant's
arm process), so a figure says whether one core, or every core, did the work.

Example:
    >>> import os
    >>> seconds = process_tree_cpu(os.getpid())
    >>> seconds[os.getpid()] >= 0.0
    True
"""

from __future__ import annotations

import os

_TICKS = os.sysconf("SC_CLK_TCK")


def _stat(pid: int) -> tuple[int, float] | None:
    """(parent pid, user + system CPU seconds) of ``pid``, None once it is gone."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return int(fields[1]), (int(fields[11]) + int(fields[12])) / _TICKS


def process_tree_cpu(root: int) -> dict[int, float]:
    """``{pid: CPU seconds}`` for ``root`` and all its descendants alive now."""
    stats = {}
    for name in os.listdir("/proc"):
        if name.isdigit() and (stat := _stat(int(name))) is not None:
            stats[int(name)] = stat
    tree, frontier = {root}, [root]
    while frontier:
        parent = frontier.pop()
        for pid, (ppid, _) in stats.items():
            if ppid == parent and pid not in tree:
                tree.add(pid)
                frontier.append(pid)
    return {pid: stats[pid][1] for pid in tree if pid in stats}


def cpu_used(before: dict[int, float], after: dict[int, float]) -> dict[int, float]:
    """CPU seconds each process used between two :func:`process_tree_cpu` readings (new ones from 0)."""
    return {pid: after[pid] - before.get(pid, 0.0) for pid in after}
