"""The ``prefteach`` console script: dispatches to the modules in :mod:`app.cli.commands`.

Conventions every command follows: ``--json`` puts the JSON result alone on stdout (logs and
progress go to stderr); bad input ends with a one-line message naming the field and exit code 2,
never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

# command name -> its module under app.cli.commands
COMMANDS: dict[str, str] = {
    "plan": "plan",
    "learn": "learn",
    "ask": "ask",
    "tell": "tell",
    "features": "features",
    "bench": "bench",
    "execute": "execute",
    "export": "export",
    "analyze": "analyze",
    "serve": "serve",
    "client": "client",
    "pilot": "pilot",
    "study": "study",
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="prefteach", description="Teach a simulated Panda how you like objects carried."
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, module_name in COMMANDS.items():
        # every listed command must import: a renamed module fails loudly here instead of vanishing
        module = importlib.import_module(f"app.cli.commands.{module_name}")
        cmd = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_arguments(cmd)
        cmd.set_defaults(_run=module.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the process exit code."""
    from app.cli.io import report_errors  # local: keeps `prefteach --help` import-light

    args = build_parser().parse_args(argv)
    with report_errors():  # exits 2 with one line on stderr for expected errors
        return int(args._run(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
