"""``prefteach study``: the paper's studies with simulated participants, and the baselines."""

from __future__ import annotations

import argparse
import json
import sys

HELP = "Re-run the paper's experiments 1 and 2 and the DMP/PHI comparison with simulated participants; write report.md."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from app.study.runner import DEFAULT_PARTICIPANTS, DEFAULT_SEED

    parser.add_argument("--out", required=True, help="folder for report.md, the PNG figures, summary.json and raw.json")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON alone on stdout")
    parser.add_argument("--participants", type=int, default=DEFAULT_PARTICIPANTS,
                        help=f"simulated participants (≥ 2; default {DEFAULT_PARTICIPANTS}, as in the paper)")
    parser.add_argument("--seed", type=int, default=DEFAULT_SEED, help=f"seed of all randomness (default {DEFAULT_SEED})")
    parser.add_argument("--processes", type=int, default=None, help="worker processes (default: up to 2 cores)")


def run(args: argparse.Namespace) -> int:
    from app.exceptions import StudyConfigError
    from app.study.participants import make_participants
    from app.study.report import prepare_out, public_summary, targets, write_report
    from app.study.runner import StudyConfig, run_study

    make_participants(args.participants, args.seed)  # validates both before any work
    prepare_out(args.out)
    config = StudyConfig(participants=args.participants, seed=args.seed)
    if args.processes is not None:
        if args.processes < 1:
            raise StudyConfigError("processes", f"needs at least 1, got {args.processes}")
        config = StudyConfig(participants=args.participants, seed=args.seed, processes=args.processes)
    print(f"study: {config.participants} participants, seed {config.seed}, {config.processes} processes", file=sys.stderr)
    result = run_study(config)
    path = write_report(result, args.out)
    print(f"study: wrote {path} in {result['wall_time_s']:.0f} s", file=sys.stderr)
    if args.json:
        sys.stdout.write(json.dumps(public_summary(result)) + "\n")
    else:
        for name, ok in targets(result).items():
            print(f"{'PASS' if ok else 'FAIL'}  {name.replace('_', ' ')}")
        print(f"report: {path}")
    return 0
