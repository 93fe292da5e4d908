"""``prefteach pilot``: N simulated participants take the whole study at once on a running server."""

from __future__ import annotations

import argparse
from typing import Any

from app import ui_labels
from app.cli.exceptions import CommandError
from app.cli.io import add_json_flag, write_output

HELP = "Run N simulated participants (different preferences) through the whole study on a running server."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--url", required=True, help="server address, http://host:port or ws://host:port")
    parser.add_argument("--participants", type=int, required=True, help="how many participants at once")
    parser.add_argument(
        "--seed", type=int, default=0, help="seed of the demonstrations and answers (default 0); also in the IDs"
    )
    parser.add_argument(
        "--speed", type=float, default=1.0, help="play demonstrations this many times faster (default 1)"
    )
    parser.add_argument(
        "--execution-speed",
        type=float,
        default=None,
        help=f"execute plans at this × real time (the app offers {ui_labels.EXECUTION_SPEEDS_OFFERED})",
    )
    parser.add_argument("--timeout", type=float, default=120.0, help="seconds to wait for each answer of the server")
    parser.add_argument(
        "--until", default="done", help="stop each participant when it reaches this protocol step (default: done)"
    )
    parser.add_argument(
        "--questions",
        type=int,
        default=0,
        help="instead of the study: free-play participants (URL: the experimenter link) demonstrate once, "
        "then answer N comparison questions each from their own hidden preferences (default 0)",
    )
    parser.add_argument("--prefix", default="pilot", help="participant IDs are PREFIX-SEED-i (default pilot)")
    add_json_flag(parser, "the summary")


def run(args: argparse.Namespace) -> int:
    from app.client.pilot import run_pilot

    if args.participants < 1:
        raise CommandError(f"--participants: must be at least 1, got {args.participants}")
    if args.questions < 0:
        raise CommandError(f"--questions: must be 0 or more, got {args.questions}")
    if not args.speed > 0:
        raise CommandError(f"--speed: must be positive, got {args.speed}")
    report = run_pilot(
        args.url,
        args.participants,
        seed=args.seed,
        speed=args.speed,
        timeout=args.timeout,
        prefix=args.prefix,
        execution_speed=args.execution_speed,
        last_step=args.until,
        questions=args.questions,
    )
    write_output(report, as_json=args.json, out=None, summary=_summary(report))
    return 1 if report["errors"] else 0  # a pilot with a failed participant must fail a CI job


def _summary(report: dict[str, Any]) -> str:
    lines = [
        f"{report['completed']}/{len(report['participants'])} participants completed "
        f"in {report['elapsed_s']} s (seed {report['seed']})"
    ]
    for p in report["participants"]:
        stored = ", ".join(f"{k} {v}" for k, v in p["stored"].items())
        outcome = "ok" if p["ok"] else f"FAILED: {p['error']}"
        lines.append(
            f"  {p['participant']} ({p['preset']}): {outcome}; reached {p['final_step']}; stored {stored}; "
            f"{p['ratings']} ratings; corrections {sum(p['corrections'].values())}; {p['elapsed_s']} s"
        )
    lines.append("action timings (median / max s):")
    for name, s in report["timings"].items():
        lines.append(f"  {name}: n={s['n']} median {s.get('median_s')} max {s.get('max_s')}")
    return "\n".join(lines)
