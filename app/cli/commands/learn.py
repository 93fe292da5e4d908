"""``prefteach learn``: one coactive update of the weights from one demonstration."""

from __future__ import annotations

import argparse

from app.cli.commands._weights import add_weights_arguments, load_weights
from app.cli.context_arg import add_context_argument, load_context
from app.cli.io import add_output_arguments, read_json, write_output
from planner.learning import PARTS

HELP = "Update the weights from one demonstration (plan with the current weights, compare, update)."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_context_argument(parser)
    parser.add_argument("--demo", required=True, help="demonstration JSON {t, x}: timestamped positions at any rate")
    add_weights_arguments(parser)
    parser.add_argument("--part", choices=PARTS, default="both", help="which weights the demonstration teaches")
    add_output_arguments(parser, "the new weights", " (feed it back with --weights)")


def run(args: argparse.Namespace) -> int:
    from planner import learn
    from planner.learning import weight_change

    context = load_context(args.context)
    before = load_weights(args)
    after = learn(context, read_json(args.demo, "demonstration"), before, part=args.part, n_waypoints=args.waypoints)
    summary = (
        f"updated the {args.part} weights ({after.feature_set} features): |Δθ| = {weight_change(before, after):.3f}"
    )
    write_output(after.to_dict(), as_json=args.json, out=args.out, summary=summary if args.out else None)
    return 0
