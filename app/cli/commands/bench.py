"""``prefteach bench``: speed, optimality and accuracy figures of every package that has a bench module.

Calls ``run_benchmarks(quick) -> dict`` of ``planner.bench``, ``robot.bench`` and ``app.bench``
and merges their dicts under the package names. With ``--json`` stdout holds the
JSON alone; progress goes to stderr.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import time

from app.cli.io import add_output_arguments, write_output

HELP = "Run the benchmarks (plan latency, optimality vs a dense grid, learning accuracy, robot and app figures)."
PACKAGES = ("planner", "robot", "app")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--quick", action="store_true", help="fewer repeats and coarser grids (about a minute)")
    parser.add_argument(
        "--only", choices=PACKAGES, action="append", help="run only this package's benchmarks (repeatable)"
    )
    add_output_arguments(parser, "the results")


def run(args: argparse.Namespace) -> int:
    results: dict[str, object] = {}
    for package in args.only or PACKAGES:
        module = importlib.import_module(f"{package}.bench")
        print(f"bench: {package} ...", file=sys.stderr, flush=True)
        t0 = time.perf_counter()
        results[package] = module.run_benchmarks(args.quick)
        print(f"bench: {package} done in {time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)
    write_output(results, as_json=args.json, out=args.out)
    return 0
