"""Markdown tables for the study report: one row from its cells, one header with its rule."""

from __future__ import annotations

from collections.abc import Iterable


def row(*cells: object) -> str:
    """One Markdown table row.

    Example:
        >>> row("ours", "9/9", 0.04)
        '| ours | 9/9 | 0.04 |'
    """
    return "| " + " | ".join(str(c) for c in cells) + " |"


def header(cells: Iterable[object]) -> list[str]:
    """A header row and the rule under it.

    Example:
        >>> header(["scene", "shift"])
        ['| scene | shift |', '|---|---|']
    """
    names = list(cells)
    return [row(*names), "|" + "---|" * len(names)]
