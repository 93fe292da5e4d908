"""What a participant reads about their step: a plain title, the progress line, one line of
instructions, and what to do next after each outcome. Read from the session state only.

Example:
    >>> state = {"mode": "study", "step": "e1-scenario-1-path", "step_kind": "path",
    ...          "experiment": "experiment-1", "scenario": "scenario-1", "allowed": ["demonstrate"]}
    >>> step_title(state), progress(state)
    ('Experiment 1 · scenario 1 of 3 · show the path you like', 'Step 2 of 13')
"""

from __future__ import annotations

from typing import Any

from app import ui_labels
from app.domain.protocol import GROUND_TRUTH_PER_SCENARIO, SCENARIOS
from app.domain.roster import position
from app.domain.study_file import DONE

_WHAT = {
    "path": "show the path you like",
    "velocity": "show the speed you like",
    "review": "watch, rate and correct the robot",
    "ground-truth": "show the given preferences",
    "rate": "rate the robot's three trajectories",
}
_INSTRUCTIONS = {
    "familiarisation": "Drag the arrows at the gripper, try a demonstration, Plan and Execute: nothing here is "
    "learned. Press Continue when you are ready.",
    "path": "Press Start demonstration, drag the gripper from the green start to the blue goal the way you like, "
    "then press Stop demonstration and Learn from this demonstration.",
    "velocity": "Press Start demonstration and move the arm along the straight line as fast or slow as you like "
    "near and far from the bag (or set the two speed sliders), then Stop and Learn.",
    "review": "Press Plan, then Execute to watch the robot, and rate it; correct it with a new path "
    "demonstration, or press Continue when you are satisfied.",
    "tlx": "Answer the six workload questions on the page, then press Submit.",
    "ground-truth": f"Demonstrate {GROUND_TRUTH_PER_SCENARIO} times: pass the bag on the side nearer the robot, "
    "stay far from it and keep high above the table.",
    "rate": "Plan and Execute each of the robot's three trajectories and rate how well it kept to these preferences.",
    "done": "The study is complete. Thank you! You may close this page.",
    "free": "Pick any scenario; demonstrate, learn, plan, execute and rate in any order.",
}


def step_title(state: dict[str, Any]) -> str:
    """E.g. "Experiment 1 · scenario 1 of 3 · show the path you like"."""
    kind = state.get("step_kind")
    if kind == "familiarisation":
        return "Getting started · get to know the robot"
    if kind == "done":
        return "Finished · thank you"
    if kind == "free":
        return "Free play · no study protocol"
    experiment = f"Experiment {str(state.get('experiment', '')).rsplit('-', 1)[-1]}"
    if kind == "tlx":
        return f"{experiment} · questionnaire · rate your workload"
    scenario = state.get("scenario")
    where = f"scenario {SCENARIOS.index(scenario) + 1} of {len(SCENARIOS)}" if scenario in SCENARIOS else "scenario"
    return f"{experiment} · {where} · {_WHAT.get(str(kind), str(kind))}"


def progress(state: dict[str, Any]) -> str:
    """The progress line: "Step 3 of 13" (free play: "Free play")."""
    if state.get("mode") == "free":
        return "Free play"
    if state.get("step_number") is not None:  # the dashboard's row counted the participant's own steps
        return ui_labels.progress_line(int(state["step_number"]), int(state["step_count"]))
    steps, step = state.get("steps"), state.get("step")
    if isinstance(steps, list) and step in steps:  # a session's state lists the participant's own steps
        return ui_labels.progress_line(steps.index(step) + 1, len(steps) - (1 if steps[-1] == DONE else 0))
    return ui_labels.progress_line(*position(str(state.get("mode")), str(step)))


def instructions(state: dict[str, Any]) -> str:
    """One line: what this step asks."""
    return _INSTRUCTIONS.get(str(state.get("step_kind")), "")


def counts(state: dict[str, Any]) -> str:
    """What the step has counted so far, e.g. "demonstrations 2 of 4" ("" if it counts nothing)."""
    done = state.get("progress") or {}
    if "ground_truth_needed" in done:
        return f"demonstrations {done.get('ground_truth', 0)} of {done['ground_truth_needed']}"
    if "to_show" in done:
        return f"trajectories shown {done.get('shown', 0)} of {done['to_show']}"
    return ""


def heading(state: dict[str, Any]) -> str:
    """The panel's markdown heading: title, progress line (with the step's counts), instructions."""
    line = " · ".join(part for part in (progress(state), counts(state)) if part)
    return f"**{step_title(state)}**\n\n{line}\n\n{instructions(state)}"


def what_now(state: dict[str, Any]) -> str:
    """The next thing to do, judged from what the step allows now."""
    kind, allowed = state.get("step_kind"), set(state.get("allowed") or ())
    done = state.get("progress") or {}
    has_plan, executed = bool(state.get("plan")), bool(state.get("executed"))
    if kind in ("done", "tlx"):
        return instructions(state)
    if "rate" in allowed and state.get("statements") and executed:
        return "Please rate what you just saw on the page that opened."
    if "execute" in allowed and has_plan and not executed:
        return "Press Execute to watch the robot carry out its plan."
    if kind == "review" and "advance" in allowed:
        return "Correct the robot with a new path demonstration, or press Continue if you are satisfied."
    if kind == "rate" and "plan" in allowed:
        return f"Press Plan to see trajectory {done.get('shown', 0) + 1} of {done.get('to_show', 3)}."
    if kind == "ground-truth":
        needed = done.get("ground_truth_needed", GROUND_TRUTH_PER_SCENARIO)
        return f"Press Start demonstration for demonstration {done.get('ground_truth', 0) + 1} of {needed}."
    if kind == "review" and "plan" in allowed and not has_plan:
        return "Press Plan to see the robot's plan."
    return instructions(state) if kind != "free" else ""


def moved_on(state: dict[str, Any]) -> str:
    """The Status line for a new step: "Now step 4 of 13 — <title>. <what to do>"."""
    if state.get("step_kind") == "done":
        return "That was the last step. " + instructions(state)
    where = progress(state)
    return f"Now {where[:1].lower()}{where[1:]}: {step_title(state)}. {what_now(state)}".rstrip()


def joined(*parts: str) -> str:
    """Status sentences, blanks left out."""
    return " ".join(p.strip() for p in parts if p and p.strip())


# The page a tab shows when its arm's process died (its title is ui_labels.ARM_STOPPED).
ARM_STOPPED_HOW_TO_RESUME = (
    "Reload this page and sign in with the same participant ID: you continue where you were, "
    "with everything you confirmed."
)


def arm_notice(holder: str, offline: str | None = None) -> str:
    """The "Robot arm" line of a real arm's page: ``holder`` is "this", "other" or "none" (tab).

    Example:
        >>> arm_notice("other")[:53]
        'Another tab holds the robot arm: you see it move here'
    """
    if offline is not None:
        return f"The robot arm is not connected ({offline}). prefteach reconnects every few seconds."
    if holder == "this":
        return (
            f"This tab holds the robot arm. It moves only when you press {ui_labels.START_DEMO} or "
            f"{ui_labels.EXECUTE}, or drag the arrows; {ui_labels.STOP_ROBOT} halts it."
        )
    if holder == "other":
        return (
            "Another tab holds the robot arm: you see it move here, but only that tab moves it. "
            "Please wait: the arm is free again once that tab is closed."
        )
    return f"The robot arm is free: press {ui_labels.START_DEMO} or {ui_labels.EXECUTE} to take it in this tab."


def arm_approaching() -> str:
    """What a real arm's tab is told when Start demonstration first brings the arm to the start."""
    return (
        "The robot arm moves slowly to the green start first: a demonstration begins there. "
        f"{ui_labels.STOP_ROBOT} halts it."
    )


def arm_stopped(dropped_recording: bool) -> str:
    """The one message after a press of Stop robot outside an execution (Execute's status says it there)."""
    dropped = (
        f" The demonstration being recorded was dropped; press {ui_labels.START_DEMO} to record a new one."
        if dropped_recording
        else ""
    )
    return f"Stopped: the robot arm holds where it is.{dropped}"


def arm_fault(why: str, dropped_recording: bool) -> str:
    """The one message for a fault of the real arm outside an execution (a reflex, a lost connection)."""
    dropped = " The demonstration being recorded was dropped." if dropped_recording else ""
    return f"The robot arm stopped: {why}.{dropped}"


def data_not_saved(why: str) -> str:
    """The text of the page every tab shows once the study database cannot be written (its title is
    ``ui_labels.DATA_NOT_SAVED``): stop, nothing from now on is kept, fetch the experimenter."""
    return (
        "**Please stop and fetch the experimenter.** From now on nothing you do on this page can be saved. "
        f"For the experimenter: {why}"
    )
