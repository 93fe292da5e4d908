"""Who runs a plan for the session: the caller's executor, or by default a headless simulated arm."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from planner import Context, Trajectory

# executor(context, trajectory) runs a plan; returns an object with .to_dict() or a dict of metrics
Executor = Callable[[Context, Trajectory], Any]


def simulated_executor(context: Context) -> Executor:
    """A headless :class:`robot.PandaSim`, built once for ``context`` and reused for every plan
    (rebuilding the MuJoCo scene per plan is wasted time); runs faster than real time.

    Example:
        >>> from planner import load_scenario
        >>> run = simulated_executor(load_scenario("scenario-1"))
        >>> callable(run)
        True
    """
    from robot import PandaSim, execute_plan  # local: the simulator loads only when a plan is executed

    sim = PandaSim(context)
    return lambda ctx, traj: execute_plan(ctx, traj, sim=sim)
