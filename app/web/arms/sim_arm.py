"""One participant's simulated arm as the browser drives it: drag, demonstrate, play a plan.

A thin, thread-safe shell around :class:`robot.PandaSim` (the gizmo callbacks run on viser's
event loop, the paced loop on its own thread): one lock, and hand targets clamped to the
workspace so a drag far off the table only stretches the virtual spring, never the simulation.
It runs in the arm's own process (:mod:`app.web.arms.sim_process`); :class:`app.web.arms.tab_sim_arm.TabSimArm`
is the server's handle on it.
"""

from __future__ import annotations

import threading
from typing import TYPE_CHECKING

import numpy as np

from app.web.arms.push_watch import EndedPush, PushWatch
from app.web.arms.tab_arm import ArmSnapshot, TabArmBase
from planner import GRIPPER_DOWN_REACH, Context, Trajectory
from robot import PandaSim
from robot.exceptions import PushLimitError, SimulationError

if TYPE_CHECKING:
    from robot import ExecutionResult

# Hand targets are clamped to this box (robot-base frame, m): the planner's waypoint box with a
# margin, so the arm can still reach every start and goal but a wild drag cannot fling it.
WORKSPACE_LOW = np.array([0.1, -0.8, 0.0])
WORKSPACE_HIGH = np.array([0.9, 0.8, 0.8])
_ANCHOR = np.array([0.5, 0.0, 0.15])  # default reachable point in front of the base (table-relative z)
_BISECTIONS = 20  # 1 m / 2^20 ≈ 1 µm: the pulled-back target sits on the reach boundary
REST_SPEED = 1e-4  # m/s: an idle arm slower than this at two ticks in a row is at rest and no longer stepped


def clamp_to_workspace(
    xyz: np.ndarray, table_height: float, robot_base: np.ndarray | None = None, anchor: np.ndarray | None = None
) -> np.ndarray:
    """``xyz`` clipped into the workspace box, never below the table top, then pulled back along
    the line to ``anchor`` (a reachable point: the task's start) until the arm reaches it
    gripper-down by the planner's own model, :data:`planner.GRIPPER_DOWN_REACH`.

    A target beyond reach (a box corner such as (0.1, −0.8, 0.8) is 0.93 m from the shoulder)
    stretches the arm into its singular, fully extended pose, from which it was seen to collapse
    onto the table edge after a few seconds; a reachable target only stretches the virtual spring.
    """
    base = np.zeros(3) if robot_base is None else np.asarray(robot_base, dtype=float)
    low = WORKSPACE_LOW + np.array([0.0, 0.0, table_height + 0.01])
    high = WORKSPACE_HIGH + np.array([0.0, 0.0, table_height])
    target = np.clip(np.asarray(xyz, dtype=float), low, high)
    home = base + _ANCHOR + np.array([0.0, 0.0, table_height]) if anchor is None else np.asarray(anchor, dtype=float)
    if _reachable(target, base) or not _reachable(home, base):
        return target
    near, far = 0.0, 1.0  # fractions of the way from home to target: reachable, not reachable
    for _ in range(_BISECTIONS):
        mid = 0.5 * (near + far)
        near, far = (mid, far) if _reachable(home + mid * (target - home), base) else (near, mid)
    return np.clip(home + near * (target - home), low, high)


def _reachable(point: np.ndarray, base: np.ndarray) -> bool:
    return bool(GRIPPER_DOWN_REACH.contains(point[None], base)[0])


class SimArm(TabArmBase):
    """The per-client simulated Panda: modes ``hold``, ``kinesthetic``, ``velocity``, ``execute``.

    ``advance(dt)`` steps the 1 kHz physics by ``dt`` wall seconds times the playback speed
    (1 except while executing faster than real time). An idle arm (not executing, not recording,
    nobody pulling it) that is at rest is not stepped: a participant reading or rating costs no physics.

    Example:
        >>> from planner import load_scenario
        >>> arm = SimArm(load_scenario("scenario-1"))
        >>> arm.begin_drag("kinesthetic")
        >>> target = arm.set_hand_target(np.array([0.45, 0.1, 0.25]))
        >>> for _ in range(60):   # two seconds of 30 Hz ticks
        ...     snap = arm.advance(1 / 30)
        >>> bool(np.linalg.norm(snap.tcp - target) < 0.05)   # the compliant arm follows the hand
        True
    """

    def __init__(self, context: Context) -> None:
        super().__init__(context)
        self._lock = threading.Lock()
        self._sim = PandaSim(context)  # starts in "hold" at the context's start
        self._watch = PushWatch(self._sim)
        self._speed = 1.0
        self._resting = False
        self._slow_ticks = 0  # consecutive ticks an idle arm moved slower than REST_SPEED

    @property
    def resting(self) -> bool:
        """Whether the arm is idle and at rest (:meth:`advance` does not step it)."""
        return self._resting

    def check_reachable(self, context: Context) -> None:
        """Raise ``robot.UnreachableTargetError`` (naming start or goal) if the arm cannot reach them."""
        with self._lock:
            for what in ("start", "goal"):
                self._sim.ik.require_reachable(getattr(context, what), what=f"the {what} of the edited scene")

    def set_context(self, context: Context) -> None:
        """Rebuild the scene for an edited or new context and put the arm back at its start."""
        with self._lock:
            self._set_mode("hold")  # the simulator refuses scene edits mid-execution
            self._context = context
            self._sim.set_context(context)
            self._sim.reset()
            self._set_mode("hold")

    def reset(self) -> None:
        """Arm at the context's start, gripper down, holding still."""
        with self._lock:
            self._sim.reset()
            self._set_mode("hold")

    def begin_drag(self, mode: str) -> None:
        """Make the arm compliant: ``"kinesthetic"`` (everywhere) or ``"velocity"`` (along start→goal)."""
        with self._lock:
            if self._mode != mode:
                self._set_mode(mode)

    def hold(self) -> None:
        """Stiff again where the arm is now."""
        with self._lock:
            self._set_mode("hold")

    def set_hand_target(self, xyz: np.ndarray) -> np.ndarray:
        """Pull the TCP toward ``xyz`` (clamped into the workspace); returns the target used."""
        ctx = self._context
        target = clamp_to_workspace(xyz, ctx.table_height, ctx.robot_base, anchor=ctx.start)
        with self._lock:
            if self._mode in ("kinesthetic", "velocity", "execute"):  # while executing: a push
                self._sim.set_hand_target(target)
                self._wake()
        return target

    def let_go(self) -> None:
        """The hand leaves the arrows: no more pull (a push during execution ends)."""
        with self._lock:
            if self._mode != "hold":
                self._sim.set_hand_target(None)

    def take_push(self) -> EndedPush | None:
        """A push that ended during the execution, once; the arm waits for :meth:`continue_with`."""
        with self._lock:
            return self._watch.take()

    def continue_with(self, plan: Trajectory) -> None:
        """Go on along ``plan``, which starts at the state the push left the arm in (no jump)."""
        with self._lock:
            if self._mode == "execute":
                self._watch.continue_with(plan)

    def resume_plan(self) -> None:
        """Go on along the plan being executed (nothing was learned from the push)."""
        with self._lock:
            self._watch.resume()

    def start_recording(self) -> None:
        """Record the TCP path (sim time, 100 Hz) from now on."""
        with self._lock:
            self._sim.start_recording()
            self._wake()

    @property
    def recording(self) -> bool:
        return self._sim.recording

    def stop_recording(self) -> dict[str, list]:
        """End the recording: ``{"t", "x", "v"}`` from t = 0; raises ``robot.exceptions.ModeError``
        when fewer than 2 samples were taken."""
        with self._lock:
            return self._sim.stop_recording().to_dict()

    def cancel_recording(self) -> None:
        """Drop a recording in progress, if any."""
        from robot.exceptions import ModeError

        with self._lock:
            if self._sim.recording:
                try:
                    self._sim.stop_recording()
                except ModeError:  # fewer than 2 samples: nothing to keep anyway
                    pass

    def recorded_points(self) -> np.ndarray:
        """The TCP path recorded so far, (N, 3)."""
        with self._lock:
            snap = self._sim.recorder.snapshot()
        return np.zeros((0, 3)) if snap is None else np.asarray(snap.x)

    def play(self, plan: Trajectory, speed: float = 1.0) -> None:
        """Execute ``plan`` on the impedance controller from its first point, ``speed`` × real time."""
        with self._lock:
            self._sim.set_mode("hold")
            self._watch.begin(plan)
            self._mode = "execute"
            self._speed = float(speed)
            self._wake()

    @property
    def execution_finished(self) -> bool:
        """True once a plan played by :meth:`play` (and its settle time) is over."""
        return self._mode != "execute"

    def finish_execution(self) -> ExecutionResult:
        """Run what is left of the current execution at full speed, then its result (metrics)."""
        with self._lock:
            held = self._watch.held
            self._watch.resume()  # a push still waiting for its plan teaches nothing now
            while not self._sim.execution_finished:
                self._sim.step(0.1)
            self._set_mode("hold")
            if held is not None:
                x = self._sim.tcp_position
                raise PushLimitError(held, (float(x[0]), float(x[1]), float(x[2])))
            return self._sim.execution_result()

    def advance(self, dt: float) -> ArmSnapshot:
        """Step the simulation by ``dt`` wall seconds; a finished execution returns to hold.

        An idle arm at rest is not stepped (nothing would move): idle tabs cost no physics.
        """
        with self._lock:
            scale = self._speed if self._mode == "execute" else 1.0
            if not self._resting:
                try:
                    self._watch.step(dt * scale) if self._mode == "execute" else self._sim.step(dt * scale)
                except SimulationError:  # diverged and rolled back: stiff again where it was, keep going
                    self._set_mode("hold")
                self._note_rest()
            executing = self._sim.mode == "execute" and not self._sim.execution_finished
            if self._mode == "execute" and not executing:
                self._set_mode("hold")
            return ArmSnapshot(
                q=np.asarray(self._sim.viewer_configuration(), dtype=float),
                tcp=np.array(self._sim.tcp_position, dtype=float),
                time=float(self._sim.time),
                executing=executing,
            )

    def _note_rest(self) -> None:
        # recording samples the clock and an execution follows its plan: both must keep stepping;
        # two slow ticks in a row, not one, so a turning point of a swinging arm is not taken for rest
        idle = self._mode != "execute" and not self._sim.recording
        slow = idle and float(np.linalg.norm(self._sim.tcp_velocity)) < REST_SPEED
        self._slow_ticks = self._slow_ticks + 1 if slow else 0
        self._resting = self._slow_ticks >= 2

    def _wake(self) -> None:
        self._resting = False
        self._slow_ticks = 0

    def _set_mode(self, mode: str) -> None:
        self._sim.set_mode(mode)
        self._mode = mode
        self._speed = 1.0
        self._wake()
