"""Reading the web assets in ``static/`` (help text, questionnaire wording)."""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path
from typing import Any

STATIC_DIR = Path(__file__).resolve().parents[2] / "static"


@cache
def help_text(name: str) -> str:
    """The markdown of ``static/help/<name>.md``."""
    return (STATIC_DIR / "help" / f"{name}.md").read_text(encoding="utf-8")


@cache
def tlx_scales() -> dict[str, dict[str, Any]]:
    """NASA-TLX wording per session key: ``{"mental": {"question", "low", "high"}, ...}``."""
    doc = json.loads((STATIC_DIR / "tlx_scales.json").read_text(encoding="utf-8"))
    return {k: v for k, v in doc.items() if not k.startswith("_")}
