"""Reading the web assets (the help texts) from the one ``static/`` folder.

The repository's top-level ``static/`` is the only copy; a regular install ships it as package
data ``app/static`` (``setup.py`` maps it), an editable install or a checkout reads it in place.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

from app.web.exceptions import StaticAssetsNotFoundError

_APP = Path(__file__).resolve().parents[2]  # app/ (this file is app/web/gui/assets.py)
# Installed first: an installed copy must never read a stray checkout next to site-packages.
STATIC_CANDIDATES = (_APP / "static", _APP.parent / "static")
_MARKER = "help/welcome.md"  # a folder without it is some other "static", not ours


def static_dir(candidates: tuple[Path, ...] = STATIC_CANDIDATES) -> Path:
    """The first candidate folder that holds the app's assets; a clear error naming them all if none."""
    for folder in candidates:
        if (folder / _MARKER).is_file():
            return folder
    raise StaticAssetsNotFoundError([str(c) for c in candidates])


@cache
def help_text(name: str) -> str:
    """The markdown of ``static/help/<name>.md``."""
    return (static_dir() / "help" / f"{name}.md").read_text(encoding="utf-8")
