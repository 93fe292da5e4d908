"""``prefteach features``: the normalised feature counts Φ of a trajectory in a context."""

from __future__ import annotations

import argparse

from app.cli.commands._weights import FEATURE_SETS
from app.cli.context_arg import add_context_argument, load_context
from app.cli.io import add_output_arguments, read_json, write_output

HELP = "Print the feature counts (and metrics) of a trajectory or plan in a context."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_context_argument(parser)
    parser.add_argument("--traj", required=True, help="trajectory JSON {t, x, v?} or a `prefteach plan` output")
    parser.add_argument(
        "--feature-set", choices=FEATURE_SETS, metavar="SET", default="rbf", help="which features to count: %(choices)s"
    )
    parser.add_argument(
        "--demo", action="store_true", help="treat it as a raw demonstration: validate, filter, resample first"
    )
    add_output_arguments(parser)


def run(args: argparse.Namespace) -> int:
    from planner import Trajectory, feature_counts, metrics, validate_demonstration

    context = load_context(args.context)
    doc = read_json(args.traj, "trajectory")
    if isinstance(doc, dict) and "trajectory" in doc:  # a plan document
        doc = doc["trajectory"]
    trajectory = validate_demonstration(context, doc) if args.demo else Trajectory.from_dict(doc)
    result = {"feature_set": args.feature_set, **feature_counts(context, trajectory, args.feature_set)}
    result["metrics"] = metrics.summary(context, trajectory)
    write_output(result, as_json=args.json, out=args.out)
    return 0
