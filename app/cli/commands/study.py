"""``prefteach study``: the paper's studies with simulated participants, and the baselines."""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace

from app.cli.io import add_json_flag

HELP = "Re-run the paper's experiments 1 and 2 and the DMP/PHI comparison with simulated participants; write report.md."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from app.simulated_study.defaults import DEFAULT_PARTICIPANTS, DEFAULT_SEED, RANDOM_SCENES, REPEATS

    parser.add_argument("--out", required=True, help="folder for report.md, the PNG figures, summary.json and raw.json")
    add_json_flag(parser, "the summary")
    parser.add_argument(
        "--participants",
        type=int,
        default=DEFAULT_PARTICIPANTS,
        help=f"simulated participants (≥ 2; default {DEFAULT_PARTICIPANTS}, as in the paper)",
    )
    parser.add_argument(
        "--seed", type=int, default=DEFAULT_SEED, help=f"seed of all randomness (default {DEFAULT_SEED})"
    )
    parser.add_argument("--processes", type=int, default=None, help="worker processes (default: up to 2 cores)")
    parser.add_argument(
        "--repeats",
        type=int,
        default=REPEATS,
        help=f"comparison demonstrations, each by another simulated person (≥ 1; default {REPEATS})",
    )
    parser.add_argument(
        "--random-scenes",
        type=int,
        default=RANDOM_SCENES,
        help=f"random comparison scenes per repeat (≥ 1; default {RANDOM_SCENES})",
    )


def run(args: argparse.Namespace) -> int:
    from app.simulated_study.exceptions import StudyConfigError
    from app.simulated_study.participants import make_participants
    from app.simulated_study.report import prepare_out, public_summary, targets, write_report
    from app.simulated_study.runner import StudyConfig, run_study

    make_participants(args.participants, args.seed)  # validates both before any work
    for name in ("processes", "repeats", "random_scenes"):
        value = getattr(args, name)
        if value is not None and value < 1:
            raise StudyConfigError(name.replace("_", "-"), f"needs at least 1, got {value}")
    prepare_out(args.out)
    config = StudyConfig(
        participants=args.participants, seed=args.seed, repeats=args.repeats, random_scenes=args.random_scenes
    )
    if args.processes is not None:
        config = replace(config, processes=args.processes)
    print(
        f"study: {config.participants} participants, seed {config.seed}, {config.repeats} comparison repeats "
        f"× {config.random_scenes} random scenes, "
        f"{config.processes} processes",
        file=sys.stderr,
    )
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
