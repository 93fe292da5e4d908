"""Labels of the browser app's GUI elements and scene nodes: a contract between the viser
app (which creates them) and the headless client (which finds them by label).

Change a label here and both sides follow; never type one of these strings elsewhere.
"""

from __future__ import annotations

from dataclasses import dataclass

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
EXECUTION_SPEED = "Execution speed"  # button group of EXECUTION_SPEEDS; once chosen it reads "Execution speed: 4×"
EXECUTION_SPEEDS = ("1×", "2×", "4×")  # a simulated arm's choices: real time, and faster on request


def execution_speed_factor(choice: str) -> float:
    """The factor of real time an "Execution speed" choice names: "4×" -> 4.0 (a trailing "x" too)."""
    return float(choice.rstrip("×x "))


EXECUTION_SPEEDS_OFFERED = ", ".join(f"{execution_speed_factor(c):g}" for c in EXECUTION_SPEEDS)  # "1, 2, 4"


def execution_speed_label(choice: str) -> str:
    """Label of the "Execution speed" button group once ``choice`` (e.g. "4×") is chosen."""
    return f"{EXECUTION_SPEED}: {choice}"


# a real arm (prefteach serve --robot franka:HOST): one tab at a time holds it
ROBOT_ARM = "Robot arm"  # read-only text: whether this tab holds the real arm, waits for it, or it is offline
STOP_ROBOT = "Stop robot"  # halts the real arm in a hold (any tab; mid-execution too)

# comparison questions (free play): two motions drawn in two colours, the participant picks one
ASK_QUESTION = "Ask me a question"
ANSWER_LABELS = {"a": "A", "b": "B", "same": "About the same"}  # answer (as stored) -> its button
UNDO_ANSWER = "Undo last answer"
UNDO_PUSH = "Undo last push"
PUSHES_FOLDER = "Pushes while it moves"
OPEN_NEXT_SCENE = "Open that scene"  # free play: the scene the robot is least sure of
QUESTION_NODES = {"a": "/question/a", "b": "/question/b"}  # the two motions' lines in the scene

# questionnaires
LIKERT_NEXT = "Next"  # a Likert item is a button group labelled with the statement, options "1".."7"
TLX_SUBMIT = "Submit"


@dataclass(frozen=True)
class TlxScale:
    """One NASA-TLX subscale (Hart & Staveland 1988): the session's key, the slider's label, the
    question shown above it and the words at its ends (0 and 100).

    Example:
        >>> TLX[3].key, TLX[3].low, TLX[3].high
        ('performance', 'Perfect', 'Failure')
        >>> list(TLX_SCALES)[:2], TLX_SCALES["mental"]
        (['mental', 'physical'], 'Mental demand')
    """

    key: str
    label: str
    question: str
    low: str = "Very low"
    high: str = "Very high"


TLX = (
    TlxScale("mental", "Mental demand", "How mentally demanding was the task?"),
    TlxScale("physical", "Physical demand", "How physically demanding was the task?"),
    TlxScale("temporal", "Temporal demand", "How hurried or rushed was the pace of the task?"),
    TlxScale(
        "performance",
        "Performance",
        "How successful were you in accomplishing what you were asked to do?",
        low="Perfect",
        high="Failure",
    ),
    TlxScale("effort", "Effort", "How hard did you have to work to accomplish your level of performance?"),
    TlxScale("frustration", "Frustration", "How insecure, discouraged, irritated, stressed and annoyed were you?"),
)
TLX_SCALES = {scale.key: scale.label for scale in TLX}  # session key -> slider label, in the questionnaire's order

# Likert items: the button group's label is the statement, and shows the choice once one is made.
LIKERT_MIN, LIKERT_MAX = 1, 7  # the 7-point agreement scale
LIKERT_OPTIONS = tuple(str(i) for i in range(LIKERT_MIN, LIKERT_MAX + 1))  # the buttons: "1".."7"
_LIKERT_CHOICE = " — your answer: "


def likert_label(statement: str, choice: str | None = None) -> str:
    """Label of a Likert item's button group: the statement, plus the choice once made."""
    return statement if choice is None else f"{statement}{_LIKERT_CHOICE}{choice}"


def likert_statement(label: str) -> str:
    """The statement a Likert item's label belongs to (inverse of :func:`likert_label`)."""
    return label.split(_LIKERT_CHOICE, 1)[0]


# scene editing
EDIT_SCENE = "Edit scene"  # checkbox: shows gizmos on start, goal and obstacle


# where a participant is: the panel's heading shows a plain step title, this line, and one line of instructions
def progress_line(number: int, count: int) -> str:
    """The progress line, e.g. "Step 3 of 13"; past the last step "All 13 steps done"."""
    return f"Step {number} of {count}" if number <= count else f"All {count} steps done"


# experimenter access. `prefteach serve` prints the experimenter link: the page's ``websocket`` parameter
# tells viser's browser client where to connect, and the websocket path there carries the secret.
EXPERIMENTER_PATH = "/experimenter/"


def experimenter_link(url: str, token: str) -> str:
    """The experimenter's link for the app at ``url`` (``http://host:port``) and the secret ``token``."""
    base = url.rstrip("/")
    websocket = "ws" + base.removeprefix("http") if base.startswith("http") else base
    return f"{base}/?websocket={websocket}{EXPERIMENTER_PATH}{token}"


# experimenter tab (only a tab opened with the experimenter link has these)
DASHBOARD_TAB = "Participants"  # tab of the dashboard
FREE_PLAY_TAB = "Free play"  # tab where the experimenter signs in to a free-play (or any) session
FREE_PLAY = "Free play (no study protocol)"  # sign-in checkbox of the experimenter's tab only
DASHBOARD_STATE = "Dashboard state"  # hidden text: json {"participants": [ParticipantSummary.to_dict()], "online"}
DASHBOARD_STATUS = "Last dashboard action"  # read-only text: what the last dashboard button did
NEW_IDS_COUNT = "Number of new IDs"
NEW_IDS_PREFIX = "ID prefix"
NEW_IDS_TRAINING = "Experiment 2 trains on"  # dropdown: TRAINING_ALTERNATE or a scenario name
TRAINING_ALTERNATE = "alternating (by sign-in order)"
CREATE_IDS = "Create participant IDs"
SKIP_WHO = "Participant to move on"  # dropdown of signed-in participants
SKIP_STEP = "Skip their current step"
EXPORT_ALL = "Export all participants' data"  # downloads prefteach-study.zip: every table as CSV
RUN_ANALYSIS = "Run the analysis"  # downloads prefteach-analysis.zip: report.md, figures, statistics as CSV
INVALID_LINK = "This experimenter link is not valid"  # title of the only page a wrong secret gets
SERVER_FULL = "The study server is full"  # title of the page a sign-in beyond --max-participants gets
DATA_NOT_SAVED = "Data can no longer be saved"  # title of the page every tab gets when the database file is lost
ARM_STOPPED = "Your arm's process stopped; sign in again to resume."  # title of the page a lost arm leaves


# Refusals: how the app words an outcome it did not accept (in "Status" or on a modal page's
# message line). The server writes them only through these helpers; the client recognises them
# with :func:`is_refusal`, so the two cannot drift apart.
_REFUSED = " refused: "
_FAILED = " failed unexpectedly ("
_REJECTED = "Demonstration rejected: "
_PAGE = "**"


def signed_in(participant: str) -> str:
    """How the Status after a sign-in starts (what to do next follows): the client waits for it."""
    return f"Signed in as {participant}."


def already_open(participant: str) -> str:
    """Why a sign-in is refused while the ID is open in another tab (a reload, once the old tab closed, resumes)."""
    return (
        f"{participant} is already open in another tab or window. Close that one first, or check your ID "
        "with the experimenter."
    )


def not_created(participant: str) -> str:
    """Why a sign-in is refused when the experimenter requires IDs they created."""
    return f"{participant} is not one of the participant IDs for this study. Check the ID you were given."


def server_full(capacity: int) -> str:
    """Why a sign-in is refused when ``capacity`` participants are already signed in (starts with SERVER_FULL)."""
    return (
        f"{SERVER_FULL} ({capacity} signed in, as many as it serves at full speed). "
        "Reload this page in a few minutes, or ask the experimenter."
    )


def recording_capped(seconds: float) -> str:
    """Status when a demonstration stopped by itself at the longest a recording may run."""
    return f"The demonstration stopped by itself after {seconds:g} s, the longest a recording may run."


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
