"""``--weights`` / ``--feature-set`` options shared by the planner commands."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from app.cli.choices import LazyChoices
from app.cli.io import read_json

if TYPE_CHECKING:
    from planner import Weights


FEATURE_SETS = LazyChoices("planner.reward", "FEATURE_SETS")  # read when a value is checked or help printed


def add_weights_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--weights", help="weights JSON (default: the untrained learner)")
    parser.add_argument(
        "--feature-set",
        choices=FEATURE_SETS,
        metavar="SET",
        default=None,
        help="feature set of the untrained weights: %(choices)s (default: rbf); ignored with --weights",
    )
    parser.add_argument("--waypoints", type=int, default=1, help="middle waypoints of the path model (the paper's: 1)")


def load_weights(args: argparse.Namespace) -> Weights:
    """The weights named by ``--weights``, else the untrained ones of ``--feature-set``."""
    from planner import Weights

    if args.weights:
        return Weights.from_dict(read_json(args.weights, "weights"))
    return Weights.default(args.feature_set) if args.feature_set else Weights()
