"""``prefteach learn``: update the weights from one demonstration (``--learner``), optionally start a belief."""

from __future__ import annotations

import argparse
import json

from app.cli.choices import LazyChoices
from app.cli.commands._weights import add_weights_arguments, load_weights
from app.cli.context_arg import add_context_argument, load_context
from app.cli.io import add_output_arguments, read_json, write_output

HELP = "Update the weights from one demonstration (plan with the current weights, compare, update)."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_context_argument(parser)
    parser.add_argument("--demo", required=True, help="demonstration JSON {t, x}: timestamped positions at any rate")
    add_weights_arguments(parser)
    parser.add_argument(
        "--part",
        choices=LazyChoices("planner.learning", "PARTS"),
        metavar="PART",
        default="both",
        help="which weights the demonstration teaches: %(choices)s (default: %(default)s)",
    )
    # no argparse choices: a wrong name is refused by the planner's own check, one line naming the field
    parser.add_argument(
        "--learner",
        default=None,
        metavar="LEARNER",
        help=(
            "update rule: 'projected' (default) compares the plan with the nearest plan the arm can fly to the "
            "demonstration, stable under repeated corrections; 'paper' is the paper's coactive step as published; "
            "'belief' plans with the posterior mean of a belief started from the demonstration (untrained weights only)"
        ),
    )
    add_output_arguments(parser, "the new weights", " (feed it back with --weights)")
    parser.add_argument(
        "--belief-out",
        help=(
            "also start a belief from the demonstration (as from untrained weights of the same feature set) "
            "and write its JSON here, for prefteach ask / tell"
        ),
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of the belief's sampler (with --belief-out)")


def run(args: argparse.Namespace) -> int:
    from planner import learn
    from planner.learning import DEFAULT_LEARNER, check_learner, weight_change

    args.learner = DEFAULT_LEARNER if args.learner is None else args.learner
    check_learner(args.learner)  # before any file is read or plan made
    context = load_context(args.context)
    before = load_weights(args)
    after = learn(
        context,
        read_json(args.demo, "demonstration"),
        before,
        part=args.part,
        n_waypoints=args.waypoints,
        learner=args.learner,
    )
    summary = (
        f"updated the {args.part} weights ({after.feature_set} features, {args.learner} learner): "
        f"|Δθ| = {weight_change(before, after):.3f}"
    )
    if args.belief_out:
        from planner import Belief

        belief = Belief.from_demonstration(
            context, read_json(args.demo, "demonstration"), args.part, after.feature_set, args.seed
        )
        with open(args.belief_out, "w", encoding="utf-8") as fh:
            json.dump(belief.to_dict(), fh)
    write_output(after.to_dict(), as_json=args.json, out=args.out, summary=summary if args.out else None)
    return 0
