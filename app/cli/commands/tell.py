"""``prefteach tell``: update a belief with the answer to one of its questions."""

from __future__ import annotations

import argparse

from app.cli.io import add_json_flag, read_json, write_output

HELP = "Update a belief with the answer (a, b or same) to a question from prefteach ask."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--belief", required=True, help="belief JSON")
    parser.add_argument("--question", required=True, help="question JSON from prefteach ask")
    # no argparse choices: a wrong answer is refused by the planner's own check, one line naming the field
    parser.add_argument("--answer", required=True, metavar="{a,b,same}", help="which motion the person prefers")
    parser.add_argument("--out", required=True, help="write the new belief JSON to this file")
    add_json_flag(parser, "the new belief")


def run(args: argparse.Namespace) -> int:
    from planner import Belief, Question

    belief = Belief.from_dict(read_json(args.belief, "belief"))
    question = Question.from_dict(read_json(args.question, "question"))
    after = belief.tell(question, args.answer)
    confidence = ", ".join(f"{name} {value:.2f}" for name, value in after.uncertainty().items())
    write_output(after.to_dict(), as_json=args.json, out=args.out, summary=f"belief updated; confidence: {confidence}")
    return 0
