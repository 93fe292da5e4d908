"""JSON client scripts: a list of steps, each one key naming what the participant does.

Kinds (a contract; more may be added): ``{"scenario": "scenario-1"}``,
``{"demonstrate": "path"|"velocity"|"both", "trajectory": {"t": [...], "x": [...]}}``,
``{"learn": "path"|"velocity"|"both"}``, ``{"plan": true}``, ``{"execute": true}`` (or
``{"execute": {"speed": 4}}``),
``{"rate": {"statement": ..., "value": 1-7}}``, ``{"tlx": {"mental": 0-100, ...}}``, and
``{"continue": true}``, ``{"speeds": {"near": m/s, "far": m/s}}``, ``{"discard": true}``,
``{"state": true}`` (records the session state). The whole script is checked before the
client connects, so a typo never leaves a participant half-way through a protocol step.

Example:
    >>> steps = parse_script([{"continue": True}, {"plan": True}])
    >>> [s.kind for s in steps]
    ['continue', 'plan']
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from app import ui_labels
from app.client.exceptions import ScriptError, ScriptStepFailedError
from app.client.headless import HeadlessClient
from app.exceptions import AppError
from planner.exceptions import PlannerError
from planner.learning import PARTS
from planner.model import Trajectory

_KINDS = (
    "scenario",
    "demonstrate",
    "learn",
    "plan",
    "execute",
    "rate",
    "tlx",
    "continue",
    "speeds",
    "discard",
    "state",
)


@dataclass(frozen=True)
class ScriptStep:
    """One validated script step: ``kind`` and its argument (already type-checked).

    ``index`` is 1-based, as errors and results report it; a ``demonstrate`` step carries its
    parsed trajectory (``t`` in s, ``x`` in m, world frame).

    Example:
        >>> moves = {"t": [0.0, 1.0, 2.0], "x": [[0.45, 0.5, 0.1], [0.5, 0.0, 0.3], [0.45, -0.5, 0.1]]}
        >>> scenario, demo, run = parse_script(
        ...     [{"scenario": "scenario-2"}, {"demonstrate": "path", "trajectory": moves}, {"execute": {"speed": 4}}]
        ... )
        >>> (demo.index, demo.kind, demo.arg, demo.trajectory.duration), (run.index, run.kind, run.arg)
        ((2, 'demonstrate', 'path', 2.0), (3, 'execute', {'speed': 4}))
    """

    index: int  # 1-based, as reported to the user
    kind: str
    arg: Any
    trajectory: Trajectory | None = None


def parse_script(doc: Any) -> list[ScriptStep]:
    """Validate a script document; raises :class:`ScriptError` naming e.g. ``steps[3].rate.value``."""
    if not isinstance(doc, list) or not doc:
        raise ScriptError("steps", "a script is a non-empty JSON list of steps")
    return [_parse_step(i, item) for i, item in enumerate(doc)]


def _parse_step(i: int, item: Any) -> ScriptStep:
    where = f"steps[{i}]"
    if not isinstance(item, dict):
        raise ScriptError(where, f"must be an object with one key, got {type(item).__name__}")
    keys = [k for k in item if k in _KINDS]
    extra = set(item) - set(keys) - ({"trajectory"} if keys == ["demonstrate"] else set())
    if len(keys) != 1 or extra:
        raise ScriptError(
            where, f"needs exactly one of {', '.join(_KINDS)} (got {', '.join(map(str, item)) or 'nothing'})"
        )
    kind = keys[0]
    arg = item[kind]
    at = f"{where}.{kind}"
    if kind == "scenario" and not (isinstance(arg, str) and arg):
        raise ScriptError(at, "must be a scenario name such as 'scenario-1'")
    if kind in ("demonstrate", "learn") and arg not in PARTS:
        raise ScriptError(at, f"must be one of {', '.join(PARTS)}, got {arg!r}")
    if kind in ("plan", "continue", "discard", "state") and arg is not True:
        raise ScriptError(at, "must be true")
    if kind == "execute" and arg is not True:
        _need(arg, at, ("speed",))
        if isinstance(arg["speed"], bool) or not isinstance(arg["speed"], (int, float)) or not arg["speed"] > 0:
            raise ScriptError(
                f"{at}.speed", f"must be a positive factor of real time (the app offers 1, 2, 4), got {arg['speed']!r}"
            )
    trajectory = None
    if kind == "demonstrate":
        if "trajectory" not in item:
            raise ScriptError(f"{where}.trajectory", "is required with demonstrate")
        try:
            trajectory = Trajectory.from_dict(item["trajectory"])
        except PlannerError as exc:
            raise ScriptError(f"{where}.trajectory", str(exc)) from None
    if kind == "rate":
        _need(arg, at, ("statement", "value"))
        if not isinstance(arg["statement"], str) or not arg["statement"]:
            raise ScriptError(f"{at}.statement", "must be the statement text")
        value = arg["value"]
        if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= 7:
            raise ScriptError(f"{at}.value", f"must be an integer 1..7, got {value!r}")
    if kind == "tlx":
        _need(arg, at, tuple(ui_labels.TLX_SCALES))
        for key in ui_labels.TLX_SCALES:
            value = arg[key]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 <= value <= 100:
                raise ScriptError(f"{at}.{key}", f"must be a number 0..100, got {value!r}")
    if kind == "speeds":
        _need(arg, at, ("near", "far"))
        for key in ("near", "far"):
            if isinstance(arg[key], bool) or not isinstance(arg[key], (int, float)) or not arg[key] > 0:
                raise ScriptError(f"{at}.{key}", f"must be a positive speed in m/s, got {arg[key]!r}")
    return ScriptStep(i + 1, kind, arg, trajectory)


def _need(arg: Any, at: str, keys: tuple[str, ...]) -> None:
    if not isinstance(arg, dict):
        raise ScriptError(at, f"must be an object with {', '.join(keys)}")
    missing = [k for k in keys if k not in arg]
    unknown = sorted(set(arg) - set(keys))
    if missing or unknown:
        raise ScriptError(
            at,
            f"needs exactly {', '.join(keys)} "
            f"(missing: {', '.join(missing) or 'none'}; unknown: {', '.join(unknown) or 'none'})",
        )


def run_step(client: HeadlessClient, step: ScriptStep) -> Any:
    """Do one step with ``client``; returns its JSON-able result."""
    arg = step.arg
    if step.kind == "scenario":
        return _brief(client.set_scenario(arg))
    if step.kind == "demonstrate":
        if step.trajectory is None:  # parse_script gives every demonstrate step its trajectory
            raise ScriptError(f"steps[{step.index - 1}].demonstrate", "has no trajectory")
        return client.demonstrate(step.trajectory, arg)
    if step.kind == "learn":
        return _brief(client.learn(arg))
    if step.kind == "plan":
        plan = client.plan()
        return {"id": plan.get("id"), "duration_s": _duration(plan)}
    if step.kind == "execute":
        return _brief(client.execute(None if arg is True else float(arg["speed"])))
    if step.kind == "rate":
        return client.rate(arg["statement"], arg["value"])
    if step.kind == "tlx":
        return _brief(client.submit_tlx(arg))
    if step.kind == "continue":
        return _brief(client.continue_())
    if step.kind == "speeds":
        return client.set_speeds(arg["near"], arg["far"])
    if step.kind == "discard":
        return {"status": client.discard()}
    return client.state()


def run_script(
    client: HeadlessClient, steps: list[ScriptStep], on_result: Callable[[dict[str, Any]], None] | None = None
) -> list[dict[str, Any]]:
    """Run steps in order; each result goes to ``on_result`` as it happens.

    Stops at the first failure with :class:`ScriptStepFailedError` (results so far are in
    its ``results`` attribute).
    """
    results: list[dict[str, Any]] = []
    for step in steps:
        try:
            result = {"step": step.index, "kind": step.kind, "ok": True, "result": run_step(client, step)}
        except AppError as exc:
            results.append({"step": step.index, "kind": step.kind, "ok": False, "error": str(exc)})
            if on_result:
                on_result(results[-1])
            failure = ScriptStepFailedError(step.index, step.kind, exc)
            failure.results = results
            raise failure from None
        results.append(result)
        if on_result:
            on_result(result)
    return results


def _brief(state: dict[str, Any]) -> dict[str, Any]:
    """The part of the session state a step's reader cares about."""
    plan = state.get("plan") or {}
    return {
        "step": state.get("step"),
        "revision": state.get("revision"),
        "plan_id": plan.get("id") if isinstance(plan, dict) else None,
        "allowed": state.get("allowed"),
    }


def _duration(plan: dict[str, Any]) -> float | None:
    t = (plan.get("trajectory") or plan).get("t") if isinstance(plan, dict) else None
    return float(t[-1] - t[0]) if t else None
