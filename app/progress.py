"""Progress of long commands (``study``, ``bench``, ``pilot``): bars with the time left, on a terminal only.

A bar (tqdm) is drawn on stderr only when stderr is a terminal; redirected to a file or a pipe,
stderr gets the plain lines it had before (or nothing), so a log or a CI job stays readable and
``--json`` stdout is never touched. The time left is tqdm's estimate from the rate so far.

Example (stderr is not a terminal under doctest, so nothing is drawn and ``fallback`` is called):
    >>> seen = []
    >>> progress = TaskProgress("study", fallback=lambda done, total, label: seen.append((done, total, label)))
    >>> progress(1, 2, "exp1 P01"); progress(2, 2, "exp2 P01")
    >>> seen
    [(1, 2, 'exp1 P01'), (2, 2, 'exp2 P01')]
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import TextIO

from tqdm import tqdm

ProgressCallback = Callable[[int, int, str], None]


def on_terminal(stream: TextIO | None = None) -> bool:
    """Whether ``stream`` (default: the current stderr) is a terminal, where bars are drawn."""
    stream = sys.stderr if stream is None else stream
    try:
        return stream.isatty()
    except (AttributeError, ValueError):  # a closed or stand-in stream
        return False


def progress_bar(total: int | None, desc: str, *, unit: str = "task", position: int | None = None) -> tqdm:
    """A tqdm bar on stderr with the time left, disabled (draws nothing) unless stderr is a terminal."""
    return tqdm(
        total=total,
        desc=desc,
        unit=unit,
        position=position,
        file=sys.stderr,
        disable=not on_terminal(),
        dynamic_ncols=True,
        leave=True,
    )


def move(bar: tqdm, done: int, total: int, label: str) -> None:
    """Set ``bar`` to ``done`` of ``total`` with ``label`` after it (a disabled bar ignores it)."""
    if bar.total != total:
        bar.total = total
    bar.set_postfix_str(label, refresh=False)
    bar.update(done - bar.n)


def say(message: str) -> None:
    """One line on stderr that does not tear a bar being drawn."""
    tqdm.write(message, file=sys.stderr)


class TaskProgress:
    """A ``(done, total, label)`` progress callback: one bar on a terminal, else ``fallback`` (or nothing).

    ``done`` counts finished tasks of ``total``; ``label`` names the last one and is shown after
    the bar. Call :meth:`close` (or finish with ``done == total``) to end the bar's line.
    """

    def __init__(self, desc: str, fallback: ProgressCallback | None = None) -> None:
        self.desc, self.fallback = desc, fallback
        self._bar: tqdm | None = None

    def __call__(self, done: int, total: int, label: str) -> None:
        if not on_terminal():
            if self.fallback is not None:
                self.fallback(done, total, label)
            return
        if self._bar is None:
            self._bar = progress_bar(total, self.desc)
        move(self._bar, done, total, label)
        if done >= total:
            self.close()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None
