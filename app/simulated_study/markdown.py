"""Markdown tables for the study report: the study analysis's own row and header
(:mod:`app.domain.analysis.report`), so both reports write tables one way.

Example:
    >>> row("ours", "9/9", 0.04)
    '| ours | 9/9 | 0.04 |'
    >>> header(["scene", "shift"])
    ['| scene | shift |', '|---|---|']
"""

from __future__ import annotations

from collections.abc import Iterable

from app.domain.analysis import report
from app.domain.analysis.report import row

__all__ = ["header", "row"]


def header(cells: Iterable[object]) -> list[str]:
    """A header row and the rule under it, from any iterable of cells (see the module's example)."""
    return report.header(*cells)
