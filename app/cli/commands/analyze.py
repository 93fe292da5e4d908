"""``prefteach analyze``: the paper's Results from the participants in a study database."""

from __future__ import annotations

import argparse
import json
import sys

from app.cli.io import add_json_flag

HELP = (
    "Compute the paper's Results (experiments 1 and 2) from a study database: "
    "report.md, PNG figures, tidy CSV tables; the database is only read."
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--db", required=True, help="the study's SQLite file (opened read-only, never migrated)")
    parser.add_argument("--out", required=True, help="folder for report.md, the figures and the CSV tables")
    add_json_flag(parser, "the analysis")


def run(args: argparse.Namespace) -> int:
    from app.domain.analysis.output import write_analysis
    from app.domain.analysis.study import analyse_study

    analysis = analyse_study(args.db)
    written = write_analysis(analysis, args.out)
    cohort = analysis.cohort
    print(
        f"analyze: experiment 1 n = {len(cohort.experiment1)}, experiment 2 n = {len(cohort.experiment2)}, "
        f"{len(cohort.excluded)} exclusion(s); wrote {written.report}, {len(written.figures)} figures, "
        f"{len(written.tables)} CSV tables",
        file=sys.stderr,
    )
    if args.json:
        sys.stdout.write(json.dumps(analysis.to_dict(), allow_nan=False) + "\n")
    return 0
