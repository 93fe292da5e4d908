"""Labels of the browser app's GUI elements and scene nodes: a contract between the viser
app (which creates them) and the headless client (which finds them by label).

Change a label here and both sides follow; never type one of these strings elsewhere.
"""

from __future__ import annotations

# sign-in
PARTICIPANT_ID = "Participant ID"
SIGN_IN = "Sign in"

# protocol
SCENARIO = "Scenario"  # dropdown of scenario names
CONTINUE = "Continue"  # advance to the next protocol step once its instructions are followed
STATUS = "Status"  # read-only text: last outcome, e.g. "Demonstration rejected: t: must be ..."
SESSION_STATE = "Session state"  # read-only text: json.dumps(TeachingSession.state()), compact

# kinesthetic / velocity demonstration
DEMO_KIND = "Demonstration kind"  # dropdown: "path" | "velocity" | "both"
START_DEMO = "Start demonstration"
STOP_DEMO = "Stop demonstration"
DISCARD_DEMO = "Discard demonstration"
HANDLE_NODE = "/demo/handle"  # transform gizmo at the end effector that the user drags
CARRIED_NODE = "/carried"  # box of the held object at the TCP (the planner's own dimensions)
SPEED_NEAR = "Speed near obstacle (m/s)"
SPEED_FAR = "Speed far from obstacle (m/s)"
USE_SLIDER_SPEEDS = "Use slider speeds"

# learning, planning, execution
LEARN = "Learn from this demonstration"
PLAN = "Plan"
EXECUTE = "Execute"
EXECUTION_SPEED = (
    "Execution speed"  # button group "1×" | "2×" | "4×"; once chosen its label reads "Execution speed: 4×"
)


def execution_speed_label(choice: str) -> str:
    """Label of the "Execution speed" button group once ``choice`` (e.g. "4×") is chosen."""
    return f"{EXECUTION_SPEED}: {choice}"


# questionnaires
LIKERT_NEXT = "Next"  # a Likert item is a button group labelled with the statement, options "1".."7"
TLX_SUBMIT = "Submit"
TLX_SCALES = {  # session key -> slider label
    "mental": "Mental demand",
    "physical": "Physical demand",
    "temporal": "Temporal demand",
    "performance": "Performance",
    "effort": "Effort",
    "frustration": "Frustration",
}

# Likert items: the button group's label is the statement, and shows the choice once one is made.
LIKERT_OPTIONS = ("1", "2", "3", "4", "5", "6", "7")
_LIKERT_CHOICE = " — your answer: "


def likert_label(statement: str, choice: str | None = None) -> str:
    """Label of a Likert item's button group: the statement, plus the choice once made."""
    return statement if choice is None else f"{statement}{_LIKERT_CHOICE}{choice}"


def likert_statement(label: str) -> str:
    """The statement a Likert item's label belongs to (inverse of :func:`likert_label`)."""
    return label.split(_LIKERT_CHOICE, 1)[0]


# scene editing and experimenter panel
EDIT_SCENE = "Edit scene"  # checkbox: shows gizmos on start, goal and obstacle
EXPORT = "Export this participant's data"  # experimenter panel: downloads their CSV tables as a zip
FREE_PLAY = "Free play (no study protocol)"  # sign-in checkbox: opens a free-play session instead of the study


# Refusals: how the app words an outcome it did not accept (in "Status" or on a modal page's
# message line). The server writes them only through these helpers; the client recognises them
# with :func:`is_refusal`, so the two cannot drift apart.
_REFUSED = " refused: "
_FAILED = " failed unexpectedly ("
_REJECTED = "Demonstration rejected: "
_PAGE = "**"


def signed_in(participant: str) -> str:
    """The Status after a sign-in: the client waits for exactly this before its first action."""
    return f"Signed in as {participant}."


def refused(action: str, why: object) -> str:
    """An expected refusal of ``action`` (a title, e.g. "Learn"): "Learn refused: why"."""
    return f"{action}{_REFUSED}{why}"


def failed_unexpectedly(action: str, exc: BaseException) -> str:
    """A bug while doing ``action``: named, with the promise that stored data is untouched."""
    return f"{action}{_FAILED}{type(exc).__name__}: {exc}); your data so far is safe."


def demonstration_rejected(why: object) -> str:
    """A recorded demonstration that cannot be learned from (nothing stored)."""
    return f"{_REJECTED}{why}. Press {START_DEMO} to try again."


def page_refusal(why: object) -> str:
    """A modal page's message line when its answer is not accepted: the reason in bold."""
    return f"{_PAGE}{why}{_PAGE}"


def is_refusal(text: str) -> bool:
    """Whether a Status text or page message is one of the refusals above."""
    return _REFUSED in text or _FAILED in text or text.startswith(_REJECTED) or text.startswith(_PAGE)


def refusal_reason(text: str) -> str:
    """The refusal's text without a page message's bold markers."""
    return text.strip("* ")
