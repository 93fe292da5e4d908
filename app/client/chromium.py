"""How a headless Chromium is found and launched, for the browser tests and the screenshots.

The browser is found on ``PATH`` (:data:`NAMES`, in order), not assumed at one path. The
background-networking flags matter: without them Chromium keeps opening connections that a closed
network refuses. WebGL is rendered in software when there is no GPU, so pages load slowly.

Example:
    >>> find_chromium(search_path="")   # nothing on an empty PATH
    Traceback (most recent call last):
    ...
    app.client.exceptions.ChromiumNotFoundError: no Chromium on PATH (looked for chromium, ...
"""

from __future__ import annotations

import shutil
from typing import Any

from app.client.exceptions import ChromiumNotFoundError

NAMES = ("chromium", "chromium-browser", "google-chrome")  # Debian's, Ubuntu's, Google's
FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
)


def find_chromium(search_path: str | None = None) -> str:
    """The first of :data:`NAMES` on ``search_path`` (default ``$PATH``), as a full path.

    Raises :class:`ChromiumNotFoundError` (saying how to install one) when there is none.
    """
    for name in NAMES:
        found = shutil.which(name, path=search_path)
        if found:
            return found
    raise ChromiumNotFoundError(NAMES)


def launch_chromium(playwright: Any) -> Any:
    """Playwright's ``Browser`` on the Chromium :func:`find_chromium` finds, headless with :data:`FLAGS`."""
    return playwright.chromium.launch(executable_path=find_chromium(), args=list(FLAGS))
