"""JSON client scripts: a list of steps, each one key naming what the participant does.

The whole script is checked before the client connects, so a typo never leaves a participant
half-way through a protocol step. Each kind of step is one row of :data:`KINDS`: its argument's
shape, its check and what the client does; the list of kinds below is written from that table.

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


@dataclass(frozen=True)
class StepKind:
    """One kind of script step: ``{name: argument}`` with the argument shaped as ``shape`` says.

    ``check(item, at)`` raises :class:`ScriptError` naming the field (``at`` is e.g.
    ``steps[3].rate``) and returns the parsed trajectory of a step that carries one; ``run``
    does the step with a client and returns its JSON-able result.

    Example:
        >>> KINDS["rate"].shape
        '{"rate": {"statement": ..., "value": 1-7}}'
    """

    name: str
    shape: str
    check: Callable[[dict[str, Any], str], Trajectory | None]
    run: Callable[[HeadlessClient, ScriptStep], Any]
    also: tuple[str, ...] = ()  # keys the step may carry beside its kind's


def _true(item: dict[str, Any], at: str) -> None:
    if item[at.rsplit(".", 1)[1]] is not True:
        raise ScriptError(at, "must be true")


def _scenario(item: dict[str, Any], at: str) -> None:
    if not (isinstance(item["scenario"], str) and item["scenario"]):
        raise ScriptError(at, "must be a scenario name such as 'scenario-1'")


def _part(arg: Any, at: str) -> None:
    if arg not in PARTS:
        raise ScriptError(at, f"must be one of {', '.join(PARTS)}, got {arg!r}")


def _demonstrate(item: dict[str, Any], at: str) -> Trajectory:
    _part(item["demonstrate"], at)
    where = at.rsplit(".", 1)[0]
    if "trajectory" not in item:
        raise ScriptError(f"{where}.trajectory", "is required with demonstrate")
    try:
        return Trajectory.from_dict(item["trajectory"])
    except PlannerError as exc:
        raise ScriptError(f"{where}.trajectory", str(exc)) from None


def _learn(item: dict[str, Any], at: str) -> None:
    _part(item["learn"], at)


def _number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _execute(item: dict[str, Any], at: str) -> None:
    arg = item["execute"]
    if arg is True:
        return
    _need(arg, at, ("speed",))
    if not (_number(arg["speed"]) and arg["speed"] > 0):
        raise ScriptError(
            f"{at}.speed",
            f"must be a positive factor of real time (the app offers {ui_labels.EXECUTION_SPEEDS_OFFERED}), "
            f"got {arg['speed']!r}",
        )


def _push(item: dict[str, Any], at: str) -> None:
    arg = item["push"]
    _need(arg, at, ("at_s", "duration_s", "force_n"))
    for key in ("at_s", "duration_s"):
        if not (_number(arg[key]) and arg[key] >= 0):
            raise ScriptError(f"{at}.{key}", f"must be seconds ≥ 0, got {arg[key]!r}")
    force = arg["force_n"]
    if not (isinstance(force, list) and len(force) == 3 and all(_number(f) and abs(f) < 1e6 for f in force)):
        raise ScriptError(f"{at}.force_n", f"must be three numbers [fx, fy, fz] in newtons, got {force!r}")


def _run_push(client: HeadlessClient, step: ScriptStep) -> Any:
    arg = step.arg
    state = client.execute_with_push(arg["at_s"], arg["duration_s"], arg["force_n"])
    pushes = state.get("pushes") or {}
    return {**_brief(state), "pushes": pushes.get("count"), "noted": pushes.get("last")}


def _rate(item: dict[str, Any], at: str) -> None:
    arg = item["rate"]
    _need(arg, at, ("statement", "value"))
    if not isinstance(arg["statement"], str) or not arg["statement"]:
        raise ScriptError(f"{at}.statement", "must be the statement text")
    value, lo, hi = arg["value"], ui_labels.LIKERT_MIN, ui_labels.LIKERT_MAX
    if not (_number(value) and isinstance(value, int) and lo <= value <= hi):
        raise ScriptError(f"{at}.value", f"must be an integer {lo}..{hi}, got {value!r}")


def _tlx(item: dict[str, Any], at: str) -> None:
    arg = item["tlx"]
    _need(arg, at, tuple(ui_labels.TLX_SCALES))
    for key in ui_labels.TLX_SCALES:
        if not (_number(arg[key]) and 0 <= arg[key] <= 100):
            raise ScriptError(f"{at}.{key}", f"must be a number 0..100, got {arg[key]!r}")


def _speeds(item: dict[str, Any], at: str) -> None:
    arg = item["speeds"]
    _need(arg, at, ("near", "far"))
    for key in ("near", "far"):
        if not (_number(arg[key]) and arg[key] > 0):
            raise ScriptError(f"{at}.{key}", f"must be a positive speed in m/s, got {arg[key]!r}")


def _compare(item: dict[str, Any], at: str) -> None:
    if item["compare"] not in (*ui_labels.ANSWER_LABELS, "undo"):
        raise ScriptError(at, f"must be one of {', '.join(ui_labels.ANSWER_LABELS)} or undo, got {item['compare']!r}")


def _run_compare(client: HeadlessClient, step: ScriptStep) -> Any:
    state = client.undo_answer() if step.arg == "undo" else client.compare(step.arg)
    questions = state.get("questions") or {}
    return {**_brief(state), "answered": questions.get("answered"), "unsure": questions.get("uncertainty_line")}


def _run_demonstrate(client: HeadlessClient, step: ScriptStep) -> Any:
    if step.trajectory is None:  # parse_script gives every demonstrate step its trajectory
        raise ScriptError(f"steps[{step.index - 1}].demonstrate", "has no trajectory")
    return client.demonstrate(step.trajectory, step.arg)


def _run_plan(client: HeadlessClient, _step: ScriptStep) -> Any:
    plan = client.plan()
    return {"id": plan.get("id"), "duration_s": _duration(plan)}


def _run_execute(client: HeadlessClient, step: ScriptStep) -> Any:
    return _brief(client.execute(None if step.arg is True else float(step.arg["speed"])))


KINDS: dict[str, StepKind] = {
    kind.name: kind
    for kind in (
        StepKind("scenario", '{"scenario": "scenario-1"}', _scenario, lambda c, s: _brief(c.set_scenario(s.arg))),
        StepKind(
            "demonstrate",
            '{"demonstrate": "path"|"velocity"|"both", "trajectory": {"t": [...], "x": [...]}}',
            _demonstrate,
            _run_demonstrate,
            also=("trajectory",),
        ),
        StepKind("learn", '{"learn": "path"|"velocity"|"both"}', _learn, lambda c, s: _brief(c.learn(s.arg))),
        StepKind("plan", '{"plan": true}', _true, _run_plan),
        StepKind("execute", '{"execute": true} or {"execute": {"speed": 4}}', _execute, _run_execute),
        StepKind(
            "push",
            '{"push": {"at_s": T, "duration_s": D, "force_n": [fx, fy, fz]}} (presses Execute, pushes during it)',
            _push,
            _run_push,
        ),
        StepKind(
            "rate",
            '{"rate": {"statement": ..., "value": 1-7}}',
            _rate,
            lambda c, s: c.rate(s.arg["statement"], s.arg["value"]),
        ),
        StepKind("tlx", '{"tlx": {"mental": 0-100, ...}}', _tlx, lambda c, s: _brief(c.submit_tlx(s.arg))),
        StepKind("continue", '{"continue": true}', _true, lambda c, s: _brief(c.continue_())),
        StepKind(
            "speeds",
            '{"speeds": {"near": m/s, "far": m/s}}',
            _speeds,
            lambda c, s: c.set_speeds(s.arg["near"], s.arg["far"]),
        ),
        StepKind("discard", '{"discard": true}', _true, lambda c, s: {"status": c.discard()}),
        StepKind("compare", '{"compare": "a"|"b"|"same"|"undo"} (free play)', _compare, _run_compare),
        StepKind("state", '{"state": true} (records the session state)', _true, lambda c, s: c.state()),
    )
}
__doc__ = (
    (__doc__ or "")
    + "\nKinds (a contract; more may be added):\n\n"
    + "\n".join(f"- ``{k.shape}``" for k in KINDS.values())
)


def parse_script(doc: Any) -> list[ScriptStep]:
    """Validate a script document; raises :class:`ScriptError` naming e.g. ``steps[3].rate.value``."""
    if not isinstance(doc, list) or not doc:
        raise ScriptError("steps", "a script is a non-empty JSON list of steps")
    return [_parse_step(i, item) for i, item in enumerate(doc)]


def _parse_step(i: int, item: Any) -> ScriptStep:
    where = f"steps[{i}]"
    if not isinstance(item, dict):
        raise ScriptError(where, f"must be an object with one key, got {type(item).__name__}")
    keys = [k for k in item if k in KINDS]
    extra = set(item) - set(keys) - (set(KINDS[keys[0]].also) if len(keys) == 1 else set())
    if len(keys) != 1 or extra:
        raise ScriptError(
            where, f"needs exactly one of {', '.join(KINDS)} (got {', '.join(map(str, item)) or 'nothing'})"
        )
    kind = KINDS[keys[0]]
    trajectory = kind.check(item, f"{where}.{kind.name}")
    return ScriptStep(i + 1, kind.name, item[kind.name], trajectory)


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
    return KINDS[step.kind].run(client, step)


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
