"""Option choices that come from the planner, read only when they are needed.

argparse reads an option's ``choices`` when it checks a value given for it and when it prints the
command's help, never just to build the parser. A :class:`LazyChoices` imports its source then, so
building a planner command's options, and answering its argument errors, costs no planner import
(scipy and casadi take about a second). Give such an option a ``metavar``: a usage line otherwise
spells the choices out, and argparse prints it with every argument error.

Example:
    >>> parts = LazyChoices("planner.learning", "PARTS")
    >>> "path" in parts, list(parts)
    (True, ['path', 'velocity', 'both'])
"""

from __future__ import annotations

import importlib
from collections.abc import Iterator, Sequence
from typing import overload


class LazyChoices(Sequence[str]):
    """The names ``module.attribute`` holds (a tuple of strings), imported on first use."""

    def __init__(self, module: str, attribute: str) -> None:
        self.module, self.attribute = module, attribute
        self._values: tuple[str, ...] | None = None

    def values(self) -> tuple[str, ...]:
        if self._values is None:
            self._values = tuple(getattr(importlib.import_module(self.module), self.attribute))
        return self._values

    @overload
    def __getitem__(self, index: int) -> str: ...

    @overload
    def __getitem__(self, index: slice) -> Sequence[str]: ...

    def __getitem__(self, index: int | slice) -> str | Sequence[str]:
        return self.values()[index]

    def __len__(self) -> int:
        return len(self.values())

    def __iter__(self) -> Iterator[str]:
        return iter(self.values())

    def __contains__(self, value: object) -> bool:
        return value in self.values()
