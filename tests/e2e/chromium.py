"""How Debian's Chromium is launched headless on this machine, for the browser tests and the screenshots.

The background-networking flags matter: without them Chromium keeps opening connections that this
machine's closed network refuses. WebGL is rendered in software (no GPU), so pages load slowly.
"""

from __future__ import annotations

import shutil
from typing import Any

CHROMIUM = "/usr/bin/chromium"
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]


def launch_chromium(playwright: Any) -> Any:
    """Playwright's ``Browser`` on Debian's Chromium; an ``AssertionError`` that says how to install it."""
    assert shutil.which(CHROMIUM), "Debian's chromium is missing: bash scripts/setup --browser installs it"
    return playwright.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
