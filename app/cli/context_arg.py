"""``--context`` accepts a JSON file or a scenario name."""

from __future__ import annotations

import argparse
import os
from typing import TYPE_CHECKING

from app.cli.io import read_json

if TYPE_CHECKING:
    from planner import Context


def add_context_argument(parser: argparse.ArgumentParser) -> None:
    """The required ``--context`` option that :func:`load_context` reads."""
    parser.add_argument("--context", required=True, help="context JSON file or scenario name (scenario-1 ...)")


def load_context(value: str) -> Context:
    """A scenario name (``scenario-1`` …) or a path to a context JSON file."""
    from planner import Context, load_scenario  # on call: the planner imports scipy

    if not os.path.exists(value) and value.startswith("scenario-"):
        return load_scenario(value)
    return Context.from_dict(read_json(value, "context"))
