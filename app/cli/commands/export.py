"""``prefteach export``: the study database as tidy CSV files (and JSON)."""

from __future__ import annotations

import argparse
import sys

from app.cli.io import add_json_flag, write_output

HELP = (
    "Write a study database's tables as tidy CSV files "
    "(participants, demonstrations, plans, weights, likert, tlx, events, ...)."
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--db", required=True, help="the study's SQLite file")
    parser.add_argument("--out", required=True, help="folder for the CSV files (created if missing)")
    parser.add_argument("--participant", help="only this participant's rows")
    add_json_flag(parser, "the tables")


def run(args: argparse.Namespace) -> int:
    from app.domain.export import export_csv

    tables = export_csv(args.db, args.out, args.participant)
    counts = ", ".join(f"{name} {len(rows)}" for name, rows in tables.items())
    print(f"wrote {len(tables)} CSV files to {args.out} (rows: {counts})", file=sys.stderr)
    if args.json:
        write_output(tables, as_json=True, out=None)
    return 0
