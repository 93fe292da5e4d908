"""The app package's figures for ``prefteach bench``: each app part's bench module, merged.

Parts add their module to :data:`PARTS`; each defines ``run_benchmarks(quick: bool) -> dict``.
"""

from __future__ import annotations

import importlib
from typing import Any

PARTS = {
    "session": "app.bench.session",
    "client": "app.bench.clients",
    "server": "app.bench.server",
    "study": "app.bench.simulated_study",
    "cli": "app.bench.cli",
    "tabs": "app.bench.tabs",
}  # name in the JSON -> module


def run_benchmarks(quick: bool) -> dict[str, Any]:
    """``{part: figures}`` for every part in :data:`PARTS`."""
    return {name: importlib.import_module(module).run_benchmarks(quick) for name, module in PARTS.items()}
