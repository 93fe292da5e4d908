"""``prefteach ask``: the comparison question a belief asks in a context (or that it has nothing to ask)."""

from __future__ import annotations

import argparse

from app.cli.context_arg import add_context_argument, load_context
from app.cli.io import add_output_arguments, read_json, write_output

HELP = "Print the comparison question that tells the belief most in a context (two motions A and B)."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from planner.learning import QUESTION_PARTS, STRATEGIES  # built only for `ask` itself: --help stays light

    parser.add_argument("--belief", required=True, help="belief JSON (prefteach learn --belief-out, prefteach tell)")
    add_context_argument(parser)
    parser.add_argument("--part", choices=QUESTION_PARTS, default="path", help="what the question is about")
    parser.add_argument(
        "--strategy", choices=STRATEGIES, default=STRATEGIES[0], help="how the pair of motions is chosen"
    )
    parser.add_argument("--seed", type=int, default=None, help="seed of the random strategy")
    add_output_arguments(parser, "the question (null past the stop rule)", " (answer it with prefteach tell)")


def run(args: argparse.Namespace) -> int:
    from planner import Belief

    belief = Belief.from_dict(read_json(args.belief, "belief"))
    context = load_context(args.context)
    question = belief.ask(context, part=args.part, strategy=args.strategy, seed=args.seed)
    if question is None:
        summary = f"nothing more to ask about the {args.part} in this scene: no answer would tell enough"
        write_output(None, as_json=args.json, out=args.out, summary=summary)
        return 0
    summary = (
        f"{args.part} question worth {question.information_gain:.2f} bits: A {question.a.duration:.1f} s, "
        f"B {question.b.duration:.1f} s (--json or --out for the motions)"
    )
    write_output(question.to_dict(), as_json=args.json, out=args.out, summary=summary)
    return 0
