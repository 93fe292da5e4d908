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
SPEED_NEAR = "Speed near obstacle (m/s)"
SPEED_FAR = "Speed far from obstacle (m/s)"
USE_SLIDER_SPEEDS = "Use slider speeds"

# learning, planning, execution
LEARN = "Learn from this demonstration"
PLAN = "Plan"
EXECUTE = "Execute"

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
