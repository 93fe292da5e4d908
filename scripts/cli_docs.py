"""Write docs/cli.md from the console script's own ``--help`` texts, so the page cannot drift.

    python scripts/cli_docs.py           # rewrite docs/cli.md
    python scripts/cli_docs.py --check   # exit 1 if docs/cli.md differs from the --help texts

tests/test_docs_links.py runs the check: a command or option added without regenerating fails there.
"""

from __future__ import annotations

import contextlib
import io
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "cli.md"
WIDTH = "100"  # argparse wraps at the terminal's width: fix it so the page is the same everywhere

HEADER = """# Command line

Every command of the `prefteach` console script, as its `--help` prints it. This page is generated:
after changing a command, run `python scripts/cli_docs.py` (the docs test fails until then).

Every data-producing command prints JSON with `--json` (stdout holds the JSON alone; logs go to
stderr); bad input ends with one line naming the field and exit status 2. A `--context` may also be
a scenario name (`scenario-1`, `scenario-2`, `scenario-3`).
"""


def help_text(argv: list[str]) -> str:
    """What ``prefteach ARGV`` prints (ARGV ends in ``--help``), with the user's home as ``~``."""
    from app.cli.main import main

    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.suppress(SystemExit):
        main(argv)
    return out.getvalue().replace(str(Path.home()), "~").rstrip() + "\n"


def page() -> str:
    """The whole of docs/cli.md: the overview, then one section per command."""
    from app.cli.main import COMMANDS

    sections = [HEADER, "## prefteach\n", "```text\n" + help_text(["--help"]) + "```\n"]
    for name in COMMANDS:
        sections += [f"## prefteach {name}\n", "```text\n" + help_text([name, "--help"]) + "```\n"]
    return "\n".join(sections)


def main() -> int:
    os.environ["COLUMNS"] = WIDTH
    os.environ.pop("XDG_DATA_HOME", None)  # defaults under it would name this machine's folders
    sys.path.insert(0, str(ROOT))
    text = page()
    if "--check" in sys.argv[1:]:
        if PAGE.read_text(encoding="utf-8") != text:
            print(f"{PAGE} is out of date: run `python scripts/cli_docs.py` to regenerate it", file=sys.stderr)
            return 1
        return 0
    PAGE.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
