"""How a participant finds an element on the page by its label: predicates over a :class:`Mirror`.

Labels come from :mod:`app.ui_labels`; a button group whose label grows with the current choice
("Execution speed: 4×", a Likert statement with its answer) is matched by a matcher function.

Example (``server_url``: a running ``prefteach serve``):
    >>> from app.client.headless import HeadlessClient
    >>> with HeadlessClient(server_url, "L01") as client:
    ...     client.connection.read(lambda m: (button_enabled(m, ui_labels.PLAN), button_enabled(m, ui_labels.LEARN)))
    (True, False)
"""

from __future__ import annotations

from collections.abc import Callable

from app import ui_labels
from app.client.elements import GuiElement
from app.client.mirror import Mirror


def first_shown(m: Mirror, label: str | Callable[[str], bool], kind: str | None = None) -> GuiElement | None:
    """The element a participant would use for ``label`` now, or None (a predicate for waits)."""
    found = m.candidates(label, kind)
    return found[0] if found else None


def button_enabled(m: Mirror, label: str) -> bool:
    """A button labelled ``label`` is shown and can be pressed."""
    element = first_shown(m, label, "Button")
    return element is not None and not element.disabled


def likert_matcher(statement: str) -> Callable[[str], bool]:
    """Labels of the Likert item for ``statement``, answered or not (see ``ui_labels.likert_label``)."""

    def matches(label: str) -> bool:
        return ui_labels.likert_statement(label) == statement

    matches.__doc__ = statement
    return matches


def prefix_matcher(label: str) -> Callable[[str], bool]:
    """Labels that are ``label`` or ``label`` followed by ": <current choice>"."""

    def matches(text: str) -> bool:
        return text == label or text.startswith(f"{label}:")

    matches.__doc__ = label
    return matches


def likert_items(m: Mirror) -> list[GuiElement]:
    """The Likert button groups of the open page (options exactly "1".."7")."""
    return [
        e
        for e in m.gui.values()
        if e.kind == "ButtonGroup"
        and tuple(e.props.get("options", ())) == ui_labels.LIKERT_OPTIONS
        and m.in_top_modal(e)
        and m.shown(e)
    ]


def answered(item: GuiElement) -> bool:
    """A Likert item's label carries its chosen answer once it has one."""
    return ui_labels.likert_statement(item.label or "") != item.label
