"""The ``prefteach`` console script: dispatches to the modules in :mod:`app.cli.commands`.

Conventions every command follows: ``--json`` puts the JSON result alone on stdout (logs and
progress go to stderr); bad input ends with a one-line message naming the field and exit code 2,
never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Container, Sequence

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
    "check-study": "check_study",
    "study": "study",
}


def build_parser(options_for: Container[str] | None = None) -> argparse.ArgumentParser:
    """The whole parser; with ``options_for``, every command is listed but only those get their options.

    A command's options may name the planner's or the study's defaults, which import scipy or
    MuJoCo: building only the command being run keeps ``prefteach --help`` and a mistyped command
    instant.
    """
    parser = argparse.ArgumentParser(
        prog="prefteach", description="Teach a simulated Panda how you like objects carried."
    )
    parser.add_argument("--version", action=_VersionAction, help="print prefteach's version and exit")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, module_name in COMMANDS.items():
        # every listed command must import: a renamed module fails loudly here instead of vanishing
        module = importlib.import_module(f"app.cli.commands.{module_name}")
        cmd = sub.add_parser(name, help=module.HELP, description=module.HELP)
        if options_for is None or name in options_for:
            module.add_arguments(cmd)
        cmd.set_defaults(_run=module.run)
    return parser


class _VersionAction(argparse.Action):
    """``--version``: reads the package metadata only when asked (importlib.metadata costs --help 60 ms)."""

    def __init__(self, option_strings: Sequence[str], dest: str, help: str | None = None) -> None:
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, help=help)

    def __call__(self, parser: argparse.ArgumentParser, *_: object) -> None:
        from app.provenance import prefteach_version

        sys.stdout.write(f"prefteach {prefteach_version()}\n")
        parser.exit()


def _command_named(argv: Sequence[str]) -> str | None:
    """The command word of ``argv``: its first argument not an option (the top level has flags only)."""
    return next((arg for arg in argv if not arg.startswith("-")), None)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the process exit code."""
    from app.cli.io import report_errors  # local: keeps `prefteach --help` import-light

    argv = sys.argv[1:] if argv is None else list(argv)
    command = _command_named(argv)
    args = build_parser(options_for=() if command is None else (command,)).parse_args(argv)
    with report_errors():  # exits 2 with one line on stderr for expected errors
        return int(args._run(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
