"""A scripted participant that walks a TeachingSession through the study, one action at a time.

Demonstrations come from the planner's synthetic demonstrators (via-point splines, not the
planner's own model). Used by the session tests and, as ``python -m tests.app.domain.session_driver``,
by the durability test's child process.
"""

from __future__ import annotations

import json
import sys

import numpy as np

from app.domain.protocol import TLX_SCALES
from app.domain.session import TeachingSession
from planner import Context, Trajectory
from planner.synthetic.demonstrators import PRESETS, Demonstrator

FREE = PRESETS["close-high-wide"]  # experiment 1: the participant's own taste
PREDEFINED = Demonstrator(side="close", height_m=0.30, clearance_m=0.15)  # close side, far, high
TLX = {k: 20.0 + 5 * i for i, k in enumerate(TLX_SCALES)}
RATING = 6


def ideal_arm(context: Context, trajectory: Trajectory) -> dict:
    """An arm that tracks the plan exactly: for bookkeeping tests (the real arm runs in test_session_flow)."""
    return {"rms_error_m": 0.0, "max_error_m": 0.0, "contacts": [], "executed": trajectory.to_dict()}


def velocity_demo(context: Context, rng: np.random.Generator, near: float = 0.06, far: float = 0.22) -> Trajectory:
    """A straight start → goal demonstration, slow within 15 cm of the obstacle surface, at ≈ 50 Hz."""
    s = np.linspace(0.0, 1.0, 400)
    x = context.start + s[:, None] * (context.goal - context.start)
    clearance = np.linalg.norm(x - context.obstacle_center, axis=1) - context.obstacle_radius
    speed = np.where(clearance < 0.15, near, far) * np.clip(np.minimum(s, 1 - s) * 20, 0.05, 1.0)
    ds = np.linalg.norm(np.diff(x, axis=0), axis=1)
    t = np.concatenate([[0.0], np.cumsum(ds / speed[1:])])
    keep = np.concatenate([[0], np.flatnonzero(np.diff(np.floor(t / 0.02)) > 0) + 1, [len(t) - 1]])
    keep = np.unique(keep)
    return Trajectory(t=t[keep], x=x[keep] + rng.normal(0, 0.001, (keep.size, 3)))


def step_once(
    session: TeachingSession, rng: np.random.Generator, corrections: dict[str, int] | None = None
) -> str | None:
    """Do the next action the protocol allows; its name (``None`` once the study is done).

    ``corrections`` asks for that many corrective demonstrations per experiment-1 scenario.
    """
    st = session.state()
    kind, allowed, ctx = st["step_kind"], st["allowed"], Context.from_dict(st["context"])
    if kind == "done":
        return None
    if kind == "familiarisation" or (
        kind == "review" and "advance" in allowed and not _wants_correction(st, corrections)
    ):
        session.advance()
        return "advance"
    if kind == "tlx":
        session.submit_tlx(TLX)
        return "submit_tlx"
    if "demonstrate" in allowed:
        if kind == "velocity":
            session.add_demonstration(velocity_demo(ctx, rng).to_dict(), "velocity")
        else:
            who = PREDEFINED if kind == "ground-truth" else FREE
            session.add_demonstration(who.demonstrate(ctx, rng).to_dict(), "path")
        return "demonstrate"
    if "plan" in allowed:
        session.plan()
        return "plan"
    if "rate" in allowed and st["statements"]:
        session.rate(st["plan"]["id"], st["statements"][0], RATING)
        return "rate"
    if "execute" in allowed:
        session.execute()
        return "execute"
    raise AssertionError(f"driver stuck at {st['step']} (allowed: {allowed})")


def _wants_correction(st: dict, corrections: dict[str, int] | None) -> bool:
    wanted = (corrections or {}).get(st["scenario"], 0)
    done = sum(1 for d in st["demonstrations"] if d["step"] == st["step"] and d["purpose"] == "correction")
    return done < wanted


def run_until(
    session: TeachingSession, step: str, rng: np.random.Generator, corrections: dict[str, int] | None = None
) -> int:
    """Act until the session reaches ``step``; the number of actions taken."""
    n = 0
    while session.state()["step"] != step:
        if step_once(session, rng, corrections) is None:
            raise AssertionError(f"study ended before reaching {step}")
        n += 1
    return n


def confirmed(session: TeachingSession) -> dict:
    """What a participant has been shown as confirmed: the facts the durability test checks."""
    st = session.state()
    return {
        "revision": st["revision"],
        "step": st["step"],
        "weights": st["weights"],
        "demonstrations": [d["id"] for d in st["demonstrations"]],
        "history": [h["id"] for h in st["history"]],
    }


def main(argv: list[str]) -> int:
    """Child process: ``db participant seed [--pause] [--until STEP]`` — act, printing each confirmed
    state as a JSON line; with ``--pause`` wait for a line on stdin before each action."""
    db, participant, seed = argv[0], argv[1], int(argv[2])
    until = argv[argv.index("--until") + 1] if "--until" in argv else "done"
    session = TeachingSession.open(db, participant, executor=ideal_arm)
    rng = np.random.default_rng(seed)
    print(json.dumps({"action": "opened", **confirmed(session)}), flush=True)
    while session.state()["step"] != until:
        if "--pause" in argv and not sys.stdin.readline():
            return 0
        action = step_once(session, rng)
        print(json.dumps({"action": action, **confirmed(session)}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
