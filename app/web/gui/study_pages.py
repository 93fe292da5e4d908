"""Study pages shown as modals (only the server closes them): sign-in, Likert, NASA-TLX, notices.

Each page is layout plus the answers it collected; :mod:`app.web.tab` decides when to show
it and hands the answers to the session.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import viser
from viser._gui_handles import GuiModalHandle  # viser does not re-export the modal's handle type

from app import ui_labels
from app.domain.exceptions import InvalidSessionInputError
from app.domain.validation import check_rating, check_tlx
from app.web.gui.assets import help_text

TLX_STEP = 5  # NASA-TLX: 0–100 in steps of 5 (21 gradations, as on the paper form)
SIGN_IN_FIRST = "**Welcome.** Enter your participant ID on the page in the middle and press **Sign in** to begin."


class _Page:
    """A modal page with a message line: ``refuse(why)`` keeps it open and says why; ``close()``."""

    modal: GuiModalHandle | None
    message: viser.GuiMarkdownHandle

    def refuse(self, why: str) -> None:
        """Keep the page open and say, in bold on the page, why its answer was not accepted."""
        self.message.content = ui_labels.page_refusal(why)

    def close(self) -> None:
        if self.modal is not None:
            self.modal.close()


@dataclass
class SignInPage(_Page):
    """The welcome modal with the "Participant ID" field and the "Sign in" button.

    ``experimenter=True`` (the experimenter's tab): a folder in the current container instead of
    a modal, with the free-play checkbox (ticked); a participant's page has no such choice.

    Example:
        >>> page = SignInPage(client.gui, on_sign_in=lambda pid, free: print(pid, free))
        >>> page.refuse("participant_id: may hold letters, digits, '-' and '_' only")
        >>> "may hold letters" in page.message.content, page.free_play is None
        (True, True)
        >>> page.close()
    """

    gui: viser.GuiApi
    on_sign_in: Callable[[str, bool], None]
    experimenter: bool = False

    def __post_init__(self) -> None:
        self.free_play: viser.GuiCheckboxHandle | None = None
        # the side panel says what to do too: an empty one would show viser's own server controls
        self.placeholder = None if self.experimenter else self.gui.add_markdown(SIGN_IN_FIRST)
        self.modal = None if self.experimenter else self.gui.add_modal("prefteach — teaching study")
        self.folder = self.gui.add_folder("Sign in") if self.experimenter else None
        with self.modal or self.folder or contextlib.nullcontext():
            if not self.experimenter:
                self.gui.add_markdown(help_text("welcome"))
            self.participant = self.gui.add_text(ui_labels.PARTICIPANT_ID, "")
            if self.experimenter:
                self.free_play = self.gui.add_checkbox(
                    ui_labels.FREE_PLAY, True, hint="Untick to open (or continue) a study participant's session here"
                )
            self.message = self.gui.add_markdown("")
            button = self.gui.add_button(ui_labels.SIGN_IN)
        button.on_click(self._clicked)

    async def _clicked(self, _event: viser.GuiEvent) -> None:
        self.on_sign_in(self.participant.value, bool(self.free_play is not None and self.free_play.value))

    def close(self) -> None:
        for element in (self.folder, self.placeholder):
            if element is not None:
                element.remove()
        super().close()


@dataclass
class NoticePage:
    """A page that only tells the person something (no inputs): ``title`` and a markdown ``text``.

    Example:
        >>> page = NoticePage(client.gui, ui_labels.SERVER_FULL, "Reload this page in a while.")
        >>> page.modal.close()
    """

    gui: viser.GuiApi
    title: str
    text: str

    def __post_init__(self) -> None:
        self.modal = self.gui.add_modal(self.title)
        with self.modal:
            self.gui.add_markdown(self.text)


def refused_link_page(gui: viser.GuiApi) -> NoticePage:
    """All a tab that presented a wrong experimenter secret gets: a page saying so (no inputs).

    Example:
        >>> page = refused_link_page(client.gui)
        >>> page.modal.close()
    """
    return NoticePage(
        gui,
        ui_labels.INVALID_LINK,
        "This page opens nothing. `prefteach serve` prints a new experimenter link at every start "
        "(unless it was started with `--experimenter-token`): use the latest one. Participants open "
        "the plain address without anything after it.",
    )


@dataclass
class LikertPage(_Page):
    """One 7-point item per statement (a button group whose label shows the choice), then "Next".

    ``answers`` maps each statement to its chosen value (1–7) once clicked.

    Example:
        >>> page = LikertPage(client.gui, ["The robot accomplished the task well"], on_next=print)
        >>> page.missing
        ['The robot accomplished the task well']
        >>> page.close()
    """

    gui: viser.GuiApi
    statements: Sequence[str]
    on_next: Callable[[dict[str, int]], None]
    title: str = "Your rating"
    answers: dict[str, int] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.modal = self.gui.add_modal(self.title)
        with self.modal:
            self.gui.add_markdown(help_text("likert"))
            for statement in self.statements:
                group = self.gui.add_button_group(ui_labels.likert_label(statement), ui_labels.LIKERT_OPTIONS)
                group.on_click(self._chooser(statement, group))
            self.message = self.gui.add_markdown("")
            button = self.gui.add_button(ui_labels.LIKERT_NEXT)
        button.on_click(self._next)

    def _chooser(self, statement: str, group: viser.GuiButtonGroupHandle) -> Callable:
        async def choose(event: viser.GuiEvent) -> None:
            try:  # the wire may carry any value, not only the buttons' "1".."7"
                value = check_rating(event.target.value)
            except InvalidSessionInputError as exc:
                self.refuse(f"{statement}: {exc.problem}")
                return
            self.answers[statement] = value
            group.label = ui_labels.likert_label(statement, str(value))

        return choose

    @property
    def missing(self) -> list[str]:
        """Statements not answered yet, in page order."""
        return [s for s in self.statements if s not in self.answers]

    async def _next(self, _event: viser.GuiEvent) -> None:
        if self.missing:
            self.refuse(f"Please answer every statement first ({len(self.missing)} left).")
            return
        self.on_next(dict(self.answers))


@dataclass
class TlxPage(_Page):
    """NASA-TLX: six 0–100 sliders (step 5) with their end labels and questions, then "Submit".

    Example:
        >>> page = TlxPage(client.gui, on_submit=print)
        >>> page.values()["effort"]   # every slider starts in the middle of 0-100
        50
        >>> page.close()
    """

    gui: viser.GuiApi
    on_submit: Callable[[dict[str, float]], None]

    def __post_init__(self) -> None:
        self.modal = self.gui.add_modal("Workload (NASA-TLX)")
        self.sliders: dict[str, viser.GuiSliderHandle] = {}
        with self.modal:
            self.gui.add_markdown(help_text("tlx"))
            for scale in ui_labels.TLX:
                self.gui.add_markdown(f"**{scale.label}** — {scale.question}")
                self.sliders[scale.key] = self.gui.add_slider(
                    scale.label,
                    min=0,
                    max=100,
                    step=TLX_STEP,
                    initial_value=50,
                    marks=((0, scale.low), (100, scale.high)),
                )
            self.message = self.gui.add_markdown("")
            button = self.gui.add_button(ui_labels.TLX_SUBMIT)
        button.on_click(self._submit)

    def values(self) -> dict[str, float]:
        """The current slider values per session key, as the page sent them (unchecked)."""
        return {key: s.value for key, s in self.sliders.items()}

    async def _submit(self, _event: viser.GuiEvent) -> None:
        try:  # the wire may carry any slider value: a page with a bad one is refused whole
            answers = check_tlx(self.values())
        except InvalidSessionInputError as exc:
            self.refuse(str(exc))
            return
        self.on_submit(answers)
