"""The experimenter's dashboard: every participant's progress, new IDs, skipping a step, the export.

Layout only; :mod:`app.web.dashboard` wires the buttons and refreshes the list.
"""

from __future__ import annotations

import json
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import viser

from app import ui_labels
from app.domain.protocol import SCENARIOS
from app.domain.questions import LEVELS
from app.domain.roster import ParticipantSummary
from app.web import wording
from app.web.gui.assets import help_text

NOBODY = "(nobody signed in yet)"  # the skip dropdown's only option before anyone signed in
TRAINING_CHOICES = (ui_labels.TRAINING_ALTERNATE, SCENARIOS[0], SCENARIOS[-1])
# the belief's preferences, in the order of the experimenter's table, with their column titles
PREFERENCES = {
    "height": "height",
    "side": "side",
    "clearance": "clearance",
    "speed_near": "speed near",
    "speed_far": "speed far",
}
BAR_CELLS = 10  # characters of one confidence bar: a tenth of confidence each


def ago(seconds: float) -> str:
    """A rough age for a list refreshed every few seconds: "just now", "4 min ago", "2 h ago".

    Example:
        >>> ago(20), ago(250), ago(7300)
        ('just now', '4 min ago', '2 h ago')
    """
    if seconds < 60:
        return "just now"
    if seconds < 3600:
        return f"{int(seconds // 60)} min ago"
    return f"{int(seconds // 3600)} h ago"


def table(rows: Sequence[ParticipantSummary], online: Sequence[str], now: float | None = None) -> str:
    """The participants as a markdown table: ID, where they are, progress, last activity, open in a tab now.

    Example:
        >>> row = ParticipantSummary("P01", "study", "e1-tlx", "tlx", "experiment-1", "scenario-3", None, 0.0, 100.0)
        >>> print(table([row], online=["P01"], now=400.0).splitlines()[-1])
        | P01 | Experiment 1 · questionnaire · rate your workload | Step 7 of 13 | 5 min ago | yes |
    """
    if not rows:
        return "_No participants yet: create IDs below, or a participant signs in with the ID you gave them._"
    now = time.time() if now is None else now
    lines = ["| ID | step | progress | last activity | open now |", "|---|---|---|---|---|"]
    for r in rows:
        if not r.started:
            where, n_of_m, last = "not signed in yet", "—", "—"
        else:
            state = r.to_dict()
            where, n_of_m = wording.step_title(state), wording.progress(state)
            last = ago(now - r.last_activity) if r.last_activity is not None else "—"
        lines.append(f"| {r.participant} | {where} | {n_of_m} | {last} | {'yes' if r.participant in online else ''} |")
    return "\n".join(lines)


def bar(confidence: float) -> str:
    """One confidence in [0, 1] as a text bar and a percentage, e.g. ``"███████░░░ 70 %"``.

    Example:
        >>> bar(0.7), bar(0.0)
        ('███████░░░ 70 %', '░░░░░░░░░░ 0 %')
    """
    full = int(round(min(max(confidence, 0.0), 1.0) * BAR_CELLS))
    return "█" * full + "░" * (BAR_CELLS - full) + f" {100 * confidence:.0f} %"


def confidence_table(confidences: Mapping[str, Mapping[str, float]]) -> str:
    """What the robot is unsure of, per participant with a belief: a bar per preference (markdown).

    Example:
        >>> c = {"height": 0.2, "side": 0.95, "clearance": 0.5, "speed_near": 0.9, "speed_far": 0.85}
        >>> print(confidence_table({"F01": c}).splitlines()[-1])
        | F01 | ██░░░░░░░░ 20 % | ██████████ 95 % | █████░░░░░ 50 % | █████████░ 90 % | ████████░░ 85 % |
    """
    if not confidences:
        return "_Nobody has answered a question yet: the robot's confidences show here once someone is asked._"
    sure, rough = LEVELS[0][0], LEVELS[1][0]
    lines = [
        f"Share of the robot's belief samples that agree on each preference: {sure:.0%} and more is sure, "
        f"under {rough:.0%} unsure.",
        "",
        "| ID | " + " | ".join(PREFERENCES.values()) + " |",
        "|---" * (len(PREFERENCES) + 1) + "|",
    ]
    for pid, c in confidences.items():
        lines.append(f"| {pid} | " + " | ".join(bar(c[key]) for key in PREFERENCES) + " |")
    return "\n".join(lines)


@dataclass
class DashboardPanel:
    """The dashboard's controls, in the current GUI container (the experimenter tab's first tab).

    Example:
        >>> panel = DashboardPanel(client.gui)
        >>> row = ParticipantSummary("P02", None, None, None, None, None, "scenario-1", 0.0, None)
        >>> panel.show([row], online=[])
        >>> "not signed in yet" in panel.table.content, panel.skip_who.options
        (True, ('(nobody signed in yet)',))
    """

    gui: viser.GuiApi

    def __post_init__(self) -> None:
        g = self.gui
        self.table = g.add_markdown("")
        self.status = g.add_text(ui_labels.DASHBOARD_STATUS, "", disabled=True, multiline=True)
        self.state = g.add_text(ui_labels.DASHBOARD_STATE, "{}", disabled=True, visible=False)  # the client's copy
        with g.add_folder("What the robot is unsure of"):
            self.unsure = g.add_markdown(confidence_table({}))
        with g.add_folder("New participant IDs"):
            self.count = g.add_number(ui_labels.NEW_IDS_COUNT, 1, min=1, max=100, step=1)
            self.prefix = g.add_text(ui_labels.NEW_IDS_PREFIX, "P")
            self.training = g.add_dropdown(ui_labels.NEW_IDS_TRAINING, TRAINING_CHOICES)
            self.create = g.add_button(ui_labels.CREATE_IDS, color="green")
        with g.add_folder("Move a participant on"):
            self.skip_who = g.add_dropdown(ui_labels.SKIP_WHO, (NOBODY,))
            self.skip = g.add_button(ui_labels.SKIP_STEP, color="orange")
            g.add_markdown(
                "_Skips familiarisation, a review (the paper capped corrections at 10 minutes per scenario), "
                "a rating step or the questionnaire; logged as the experimenter's skip._"
            )
        self.export = g.add_button(
            ui_labels.EXPORT_ALL,
            hint="Every participant's tidy CSV tables as prefteach-study.zip (as prefteach export)",
        )
        self.analyze = g.add_button(
            ui_labels.RUN_ANALYSIS,
            hint="The paper's Results from everyone who finished a part (as prefteach analyze): prefteach-analysis.zip",
        )
        with g.add_folder("Help", expand_by_default=False):
            g.add_markdown(help_text("experimenter"))

    def show(
        self,
        rows: Sequence[ParticipantSummary],
        online: Sequence[str],
        confidences: Mapping[str, Mapping[str, float]] | None = None,
    ) -> None:
        """Redraw the list, the confidences (per participant with a belief) and the skip choices; the
        hidden state gets the same as JSON (``participants``, ``online``, ``confidence``)."""
        confidences = confidences or {}
        for handle, content in ((self.table, table(rows, online)), (self.unsure, confidence_table(confidences))):
            if handle.content != content:
                handle.content = content
        doc = {
            "participants": [r.to_dict() for r in rows],
            "online": list(online),
            "confidence": {pid: dict(c) for pid, c in confidences.items()},
        }
        text = json.dumps(doc, separators=(",", ":"))
        if self.state.value != text:
            self.state.value = text  # type: ignore[misc]  # viser's Props base hides the setter
        who = tuple(r.participant for r in rows if r.started and not r.finished and r.mode == "study") or (NOBODY,)
        if tuple(self.skip_who.options) != who:
            chosen = self.skip_who.value
            self.skip_who.options = who
            if chosen in who:
                self.skip_who.value = chosen  # type: ignore[misc]  # viser's Props base hides the setter

    def say(self, text: str) -> None:
        """Show what the last action did; the same text twice is sent twice (blank between)."""
        if self.status.value == text:
            self.status.value = ""  # type: ignore[misc]  # viser skips an unchanged value
        self.status.value = text  # type: ignore[misc]  # viser's Props base hides the setter
