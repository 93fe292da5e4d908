"""``prefteach plan``: plan a trajectory for a context with learned (or untrained) weights."""

from __future__ import annotations

import argparse

from app.cli.commands._weights import add_weights_arguments, load_weights
from app.cli.context_arg import add_context_argument, load_context
from app.cli.io import add_output_arguments, write_output

HELP = "Plan a trajectory (path, then velocity) for a context and weights."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_context_argument(parser)
    add_weights_arguments(parser)
    add_output_arguments(parser, "the plan")


def run(args: argparse.Namespace) -> int:
    from planner import metrics, plan

    context = load_context(args.context)
    result = plan(context, load_weights(args), n_waypoints=args.waypoints)
    doc = result.to_dict()
    doc["metrics"] = metrics.summary(context, result.trajectory)
    close = doc["metrics"]["closest_approach"]
    summary = (
        f"{result.trajectory.duration:.2f} s, {result.trajectory.length:.3f} m, {doc['metrics']['side']} side, "
        f"closest approach {close['clearance'] * 100:.1f} cm from the obstacle "
        f"at {close['height'] * 100:.1f} cm height; "
        f"planned in {1000 * (result.timings['path'] + result.timings['velocity']):.0f} ms"
    )
    write_output(doc, as_json=args.json, out=args.out, summary=summary)
    return 0
