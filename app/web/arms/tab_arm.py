"""What a browser tab holds of its arm, whichever arm it is: the :class:`TabArm` protocol, the
:class:`ArmSnapshot` it shows after every tick, and :class:`TabArmBase`, the state every arm keeps.

Example:
    >>> from planner import load_scenario
    >>> class Still(TabArmBase):   # the least an arm is: a mode and the context it works in
    ...     pass
    >>> arm = Still(load_scenario("scenario-1"))
    >>> arm.mode, arm.context.name
    ('hold', 'scenario-1')
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

from planner import Context, Trajectory

if TYPE_CHECKING:
    from robot import ExecutionResult


class TabArmBase:
    """The mode (``hold``, ``kinesthetic``, ``velocity``, ``execute``) and the context an arm works in.

    Every arm keeps both where the tab reads them, on every gizmo event and tick, without asking the
    arm itself (a process or a robot away); the subclass changes ``_mode`` and ``_context``.
    See the module's example.
    """

    def __init__(self, context: Context) -> None:
        self._context = context
        self._mode = "hold"

    @property
    def mode(self) -> str:
        return self._mode

    @property
    def context(self) -> Context:
        return self._context

    # pushes during execution: an arm that cannot feel them (the real arm, for now) never has one
    def let_go(self) -> None:
        """The hand leaves the arrows."""

    def take_push(self) -> Any:
        """A push that ended during the execution (an :class:`app.web.arms.push_watch.EndedPush`), once; or None."""
        return None

    def continue_with(self, plan: Trajectory) -> None:
        """Go on along ``plan``, re-planned from the state a push left the arm in."""

    def resume_plan(self) -> None:
        """Go on along the plan being executed (nothing was learned from the push)."""


@dataclass(frozen=True)
class ArmSnapshot:
    """What the browser shows of the arm after one tick: 8 viewer joints, TCP (m), sim time (s).

    ``q`` are the viewer's joint values (7 arm joints in rad, the finger opening in m), ``tcp``
    the tool centre point in the world frame, ``executing`` whether a plan is still playing.

    Example:
        >>> from planner import load_scenario
        >>> from app.web.arms.sim_arm import SimArm
        >>> context = load_scenario("scenario-1")
        >>> snap = SimArm(context).advance(1 / 30)   # one 30 Hz tick of a holding arm
        >>> snap.q.shape, round(snap.time, 3), snap.executing
        ((8,), 0.033, False)
        >>> bool(np.linalg.norm(snap.tcp - context.start) < 0.001)   # held at the task's start
        True
    """

    q: np.ndarray
    tcp: np.ndarray
    time: float
    executing: bool


@runtime_checkable
class TabArm(Protocol):
    """What a tab does with its arm: :class:`app.web.arms.tab_sim_arm.TabSimArm`'s public methods.

    Positions in metres (world frame), times in seconds; ``advance(dt)`` is called by the tab's
    live loop every ≈ 1/30 s and returns what the page shows.
    """

    @property
    def mode(self) -> str: ...

    @property
    def context(self) -> Context: ...

    def check_reachable(self, context: Context) -> None: ...

    def set_context(self, context: Context) -> None: ...

    def reset(self) -> None: ...

    def begin_drag(self, mode: str) -> None: ...

    def hold(self) -> None: ...

    def set_hand_target(self, xyz: np.ndarray) -> np.ndarray: ...

    def start_recording(self) -> None: ...

    @property
    def recording(self) -> bool: ...

    def stop_recording(self) -> dict[str, list]: ...

    def cancel_recording(self) -> None: ...

    def recorded_points(self) -> np.ndarray: ...

    def play(self, plan: Trajectory, speed: float = 1.0) -> None: ...

    @property
    def execution_finished(self) -> bool: ...

    def finish_execution(self) -> ExecutionResult: ...

    def advance(self, dt: float) -> ArmSnapshot: ...

    def let_go(self) -> None: ...

    def take_push(self) -> Any: ...

    def continue_with(self, plan: Trajectory) -> None: ...

    def resume_plan(self) -> None: ...

    def close(self) -> None: ...
