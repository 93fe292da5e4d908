"""The commands' input and output: JSON files in, JSON or a summary out, and expected errors as
one clear line on stderr with exit code 2."""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
from collections.abc import Iterator
from typing import Any

from app.cli.exceptions import CommandError
from app.exceptions import expected_errors


@contextlib.contextmanager
def report_errors() -> Iterator[None]:
    """Print ``prefteach: error: …`` for expected errors and exit 2; let real bugs raise."""
    try:
        yield
    except expected_errors() as exc:
        print(f"prefteach: error: {exc}", file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        print("prefteach: interrupted", file=sys.stderr)
        sys.exit(130)
    except BrokenPipeError:
        # the reader (e.g. `| head`) went away: stop quietly, as Unix tools do
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        sys.exit(141)


def read_json(path: str, what: str) -> Any:
    """Load a JSON file, or raise :class:`CommandError` saying which file and why.

    The document can be any JSON value: the parser it is given to (``Context.from_dict``,
    ``validate_demonstration``, ``parse_script`` ...) checks its shape and names the bad field.
    """
    try:
        with open(path, encoding="utf-8") as fh:
            return json.load(fh)
    except FileNotFoundError:
        raise CommandError(f"{what} file {path!r} does not exist") from None
    except json.JSONDecodeError as exc:
        raise CommandError(f"{what} file {path!r} is not valid JSON: {exc}") from None
    except OSError as exc:
        raise CommandError(f"cannot read {what} file {path!r}: {exc.strerror}") from None


def add_json_flag(parser: argparse.ArgumentParser, what: str) -> None:
    """``--json``: stdout then holds that one JSON document alone; progress and logs go to stderr."""
    parser.add_argument("--json", action="store_true", help=f"print {what} as one JSON document alone on stdout")


def add_output_arguments(parser: argparse.ArgumentParser, what: str = "the result", out_note: str = "") -> None:
    """``--json`` and ``--out``, the two options :func:`write_output` serves."""
    add_json_flag(parser, what)
    parser.add_argument("--out", help=f"also write {what} JSON to this file{out_note}")


def write_output(doc: object, *, as_json: bool, out: str | None, summary: str | None = None) -> None:
    """Write ``doc`` to ``out`` (if given) and to stdout as JSON (if ``as_json``); else a summary."""
    text = json.dumps(doc, indent=None if as_json else 2)
    if out:
        with open(out, "w", encoding="utf-8") as fh:
            fh.write(text + "\n")
    if as_json:
        sys.stdout.write(text + "\n")
    elif summary is not None:
        print(summary)
    elif not out:
        print(text)
