"""``prefteach bench``: speed, optimality and accuracy figures of every package that has a bench module.

Calls ``run_benchmarks(quick) -> dict`` of ``planner.bench``, ``robot.bench`` and ``app.bench``
and merges their dicts under the package names, beside ``prefteach_version`` and ``git_commit``
(which code measured them). With ``--json`` stdout holds the JSON alone; progress goes to stderr
(a bar with the time left when stderr is a terminal).
"""

from __future__ import annotations

import argparse
import importlib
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
    from app.progress import progress_bar, say
    from app.provenance import provenance

    results: dict[str, object] = dict(provenance())
    packages = args.only or PACKAGES
    with progress_bar(len(packages), "bench", unit="package") as bar:
        for package in packages:
            module = importlib.import_module(f"{package}.bench")
            say(f"bench: {package} ...")
            bar.set_postfix_str(package)
            t0 = time.perf_counter()
            results[package] = module.run_benchmarks(args.quick)
            say(f"bench: {package} done in {time.perf_counter() - t0:.1f} s")
            bar.update()
    write_output(results, as_json=args.json, out=args.out)
    return 0
