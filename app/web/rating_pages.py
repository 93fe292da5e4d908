"""Which rating page a participant's tab shows: the Likert page after an execution that is to be
rated, the NASA-TLX page at the questionnaire step; each opened once and closed when the state moves on.

Example:
    >>> pages = RatingPages(client.gui, rate=lambda plan_id, answers: None, submit_tlx=lambda values: None)
    >>> pages.refresh({"statements": ["It was safe."], "executed": True}, {"rate"}, plan_id=7)
    >>> pages.likert is not None, pages.tlx is None
    (True, True)
    >>> pages.refresh({"step_kind": "tlx"}, {"submit_tlx"}, plan_id=None)
    >>> pages.likert is None, pages.tlx is not None
    (True, True)
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import viser

from app.web.gui.study_pages import LikertPage, TlxPage


class RatingPages:
    """The open Likert page (for plan ``likert_for``) and NASA-TLX page of one tab, if any."""

    def __init__(
        self,
        gui: viser.GuiApi,
        rate: Callable[[Any, dict[str, int]], None],
        submit_tlx: Callable[[dict[str, float]], None],
    ) -> None:
        self.gui, self._rate, self._submit_tlx = gui, rate, submit_tlx
        self.likert: LikertPage | None = None
        self.likert_for: Any = None
        self.tlx: TlxPage | None = None

    def refresh(self, state: dict[str, Any], allowed: set[str], plan_id: Any) -> None:
        """Open or close the pages for this session state."""
        statements = state.get("statements") or []
        # Rate what was just executed (the protocol only allows it then; free play: after each run).
        wants_rating = "rate" in allowed and plan_id is not None and bool(statements) and bool(state.get("executed"))
        if wants_rating and self.likert_for != plan_id:
            self.close_likert()
            self.likert_for = plan_id
            self.likert = LikertPage(self.gui, list(statements), on_next=lambda a: self._rate(plan_id, a))
        elif not wants_rating:
            self.close_likert()
        wants_tlx = "submit_tlx" in allowed and state.get("step_kind") == "tlx"
        if wants_tlx and self.tlx is None:
            self.tlx = TlxPage(self.gui, on_submit=self._submit_tlx)
        elif not wants_tlx and self.tlx is not None:
            self.tlx.close()
            self.tlx = None

    def close_likert(self) -> None:
        if self.likert is not None:
            self.likert.close()
        self.likert, self.likert_for = None, None
