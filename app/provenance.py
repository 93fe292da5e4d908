"""Which prefteach made a result: its version and, in a git checkout, its commit.

Every file a user keeps (the study database, a participant's session, an analysis, an export, a
bench JSON, a simulated study's report) records :func:`provenance` under the keys
``prefteach_version`` and ``git_commit``, so a result can be traced to the code that made it.

The version is the installed package's metadata (``pip install``); a plain checkout that was never
installed reads ``pyproject.toml`` beside the package instead. The commit is ``git rev-parse HEAD``
run in the package's folder when that folder is a checkout's root: ``None`` for an installed wheel
(even in a venv inside some checkout), without git, or if git fails. Neither ever raises.

Example:
    >>> info = provenance()
    >>> sorted(info)
    ['git_commit', 'prefteach_version']
    >>> info["prefteach_version"].count(".") >= 2
    True
"""

from __future__ import annotations

import functools
import importlib.metadata
import re
import subprocess
from collections.abc import Mapping
from pathlib import Path
from typing import Any

# the folder holding app/, planner/, robot/ (and pyproject.toml in a checkout)
_ROOT = Path(__file__).resolve().parent.parent
_UNKNOWN = "0+unknown"


@functools.cache
def prefteach_version() -> str:
    """The installed package's version, else the checkout's ``pyproject.toml`` one, else ``0+unknown``."""
    try:
        return importlib.metadata.version("prefteach")
    except importlib.metadata.PackageNotFoundError:
        pass
    try:
        text = (_ROOT / "pyproject.toml").read_text(encoding="utf-8")
    except OSError:
        return _UNKNOWN
    match = re.search(r'^version\s*=\s*"([^"]+)"', text, re.MULTILINE)
    return match.group(1) if match else _UNKNOWN


@functools.cache
def git_commit() -> str | None:
    """The 40-hex commit checked out in the package's folder, or ``None`` (no checkout, no git, any failure)."""
    if not (_ROOT / ".git").exists():  # a file in a worktree, a folder in a clone
        return None
    try:
        proc = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=_ROOT,
            capture_output=True,
            text=True,
            timeout=5,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    commit = proc.stdout.strip()
    return commit if proc.returncode == 0 and re.fullmatch(r"[0-9a-f]{40}", commit) else None


KEYS = ("prefteach_version", "git_commit")


def provenance() -> dict[str, str | None]:
    """``{"prefteach_version": ..., "git_commit": ...}``: the two keys every kept result records."""
    return {"prefteach_version": prefteach_version(), "git_commit": git_commit()}


def provenance_of(doc: Mapping[str, Any]) -> dict[str, Any]:
    """The :data:`KEYS` recorded in ``doc`` (``None`` where it has none, e.g. a result made before they were)."""
    return {key: doc.get(key) for key in KEYS}


def describe(info: Mapping[str, Any]) -> str:
    """One line for a report: ``prefteach 0.1.0, git commit 1f2e…`` (the commit in full).

    >>> describe({"prefteach_version": "0.1.0", "git_commit": None})
    'prefteach 0.1.0 (no git commit: not run from a checkout)'
    """
    commit = info.get("git_commit")
    where = f", git commit {commit}" if commit else " (no git commit: not run from a checkout)"
    return f"prefteach {info.get('prefteach_version') or 'of unknown version'}{where}"
