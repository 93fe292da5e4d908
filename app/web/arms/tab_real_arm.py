"""A tab's counterpart of :class:`app.web.arms.tab_sim_arm.TabSimArm` on the server's one real Franka arm.

Same public methods, so the tab and its actions do not know which arm runs. What differs:

- one tab at a time holds the arm (:mod:`app.web.arms.shared_real_arm`); it takes it with its first request
  to move it and keeps it until it closes. Every tab shows the arm's pose from its streamed state;
  the "Robot arm" line (:class:`app.web.gui.arm_panel.ArmPanel`) says who holds it;
- nothing moves the arm on its own. Start demonstration (:meth:`TabRealArm.reset`) first moves it
  slowly (≤ 0.2 m/s, over the obstacle) to the task's start, as Execute does, since a
  demonstration must begin there; then it is made compliant. Pushed by hand (K = 0, gravity
  compensated) it records a kinesthetic demonstration; a gizmo drag moves a virtual hand (a
  300 N/m spring, ≤ 30 N) that follows the gizmo at most :data:`TELEOP_SPEED_M_S`: a slow,
  low-stiffness teleoperated one. Both are recorded on the robot's clock at 100 Hz;
- Execute runs :meth:`robot.franka.FrankaArm.execute` at 1× speed only (it refuses, before moving,
  a plan outside the connected arm's gripper-down reach or limits, then approaches the start);
- Stop robot (any tab) halts the arm in a hold; a fault outside an execution (a reflex, a lost
  connection) is told once in the holding tab, and a recording it interrupted is dropped.

Example (offline parts; tests/app/web/test_real_arm_server.py drives one against franky-sim):
    >>> hand = np.zeros(3)
    >>> [round(float(v), 3) for v in step_toward(hand, np.array([1.0, 0.0, 0.0]), 0.1)]   # 0.1 s at ≤ 0.25 m/s
    [0.025, 0.0, 0.0]
"""

from __future__ import annotations

import threading
from typing import Any

import numpy as np

from app.exceptions import expected_errors
from app.web import wording
from app.web.arms.factory import ArmFactory
from app.web.arms.shared_real_arm import SharedRealArm
from app.web.arms.sim_arm import clamp_to_workspace
from app.web.arms.tab_arm import ArmSnapshot, TabArmBase
from app.web.defaults import EXECUTION_SPEEDS
from app.web.exceptions import ActionNotPossibleError
from app.web.gui.arm_panel import ArmPanel
from planner import Context, Trajectory
from robot.franka.approach import AT_START_M
from robot.model import FINGER_OPENING_M

TELEOP_SPEED_M_S = 0.25  # the gizmo's virtual hand moves at most this fast: the arm follows slowly
REAL_ARM_SPEEDS = EXECUTION_SPEEDS[:1]  # a real arm runs its plan at real time ("1×") only


def step_toward(point: np.ndarray, target: np.ndarray, dt: float, speed: float = TELEOP_SPEED_M_S) -> np.ndarray:
    """``point`` moved toward ``target`` by at most ``speed`` × ``dt`` (m)."""
    gap = np.asarray(target, dtype=float) - point
    dist = float(np.linalg.norm(gap))
    reach = speed * dt
    return np.asarray(target, dtype=float) if dist <= reach else point + gap * (reach / dist)


class TabRealArm(TabArmBase):
    """One tab's view of the shared real arm (module doc); ``tab``: who it is (default the viser client id).

    ``advance(dt)`` returns the streamed pose (TCP in m, 7 joints in rad and the finger opening,
    the robot's clock in s) and puts who holds the arm on the tab's "Robot arm" line.

    Example (a stand-in for the connected :class:`robot.franka.FrankaArm`, holding still):
        >>> from planner import load_scenario
        >>> from robot.arm import ArmInfo
        >>> class Still:
        ...     alive, recording, info = True, False, ArmInfo(robot="franka", model="fr3")
        ...     def pose(self): return np.array([0.45, 0.5, 0.1]), np.zeros(7), 1.5
        ...     def advance(self, seconds): pass
        >>> shared = SharedRealArm(Still)
        >>> arm = TabRealArm(shared, client, load_scenario("scenario-1"), tab=1)
        >>> snap = arm.advance(1 / 30)
        >>> snap.q.shape, snap.tcp.tolist(), snap.time, snap.executing
        ((8,), [0.45, 0.5, 0.1], 1.5, False)
        >>> shared.claim(2)   # another tab takes the arm: this one waits, and its page says so
        >>> _ = arm.advance(1 / 30); arm.panel.notice.value[:32]
        'Another tab holds the robot arm:'
        >>> arm.reset()
        Traceback (most recent call last):
        ...
        app.web.exceptions.ArmInUseError: the robot arm is held by another tab: ...
    """

    def __init__(self, shared: SharedRealArm, client: Any, context: Context, tab: int | None = None) -> None:
        super().__init__(context)
        self._shared = shared
        self._client = client
        self._tab: int = client.client_id if tab is None else tab
        self._gizmo: np.ndarray | None = None  # where the gizmo is (clamped)
        self._hand: np.ndarray | None = None  # the virtual hand, on its way there
        self._recording = False
        self._run: threading.Thread | None = None
        self._outcome: list[Any] = []
        self._faults_seen = shared.fault_count
        self._clock = shared.pose()[2]
        self.panel = ArmPanel(client.gui, self.stop)
        self._show_notice()  # from the first frame: the page never shows an empty "Robot arm" line

    # ---- what every TabArm offers ---------------------------------------------------------
    def check_reachable(self, context: Context) -> None:
        """Raise ``robot.UnreachableTargetError`` if the connected model cannot reach start or goal gripper-down."""
        from robot.franka.limits import joint_limits
        from robot.ik import PandaIK
        from robot.scene import build_scene

        ik = PandaIK(build_scene(context), joint_limits=joint_limits(self._shared.model))
        for what in ("start", "goal"):
            ik.require_reachable(getattr(context, what), what=f"the {what} of the edited scene (for this arm)")

    def set_context(self, context: Context) -> None:
        """A new scene: the arm stays where it is (it moves when a demonstration or Execute asks)."""
        self._context = context
        if self._holds() and self._mode in ("kinesthetic", "velocity"):
            self.hold()

    def reset(self) -> None:
        """Take the arm and bring it slowly to the task's start (blocking), then hold there."""
        self._take()
        self.cancel_recording()
        self._drive(lambda arm: arm.hold())
        if float(np.linalg.norm(self._shared.pose()[0] - self._context.start)) > AT_START_M:
            self._client.add_notification("Robot arm", wording.arm_approaching(), auto_close_seconds=8.0)
        self._mode = "execute"
        try:
            self._shared.motion(lambda arm: arm.move_to_start(self._context))
        finally:
            self._mode = "hold"

    def begin_drag(self, mode: str) -> None:
        """Compliant: ``"kinesthetic"`` (transparent) or ``"velocity"`` (along start→goal).

        A waiting tab's drag does nothing (its gizmo snaps back to the arm)."""
        if self._shared.held_by_other(self._tab) or self._mode == mode:
            return
        self._take()
        ctx = self._context
        begin = (lambda arm: arm.begin_velocity(ctx.start, ctx.goal)) if mode == "velocity" else None
        self._drive(begin or (lambda arm: arm.begin_kinesthetic()))
        self._mode, self._hand, self._gizmo = mode, None, None

    def hold(self) -> None:
        """Stiff again where the arm is now."""
        if self._holds():
            self._drive(lambda arm: arm.hold())
        self._mode, self._hand, self._gizmo = "hold", None, None

    def set_hand_target(self, xyz: np.ndarray) -> np.ndarray:
        """Where the gizmo is (clamped into the workspace); the virtual hand follows it slowly."""
        ctx = self._context
        target = clamp_to_workspace(xyz, ctx.table_height, ctx.robot_base, anchor=ctx.start)
        if self._mode in ("kinesthetic", "velocity") and self._holds():
            self._gizmo = target
        return target

    def start_recording(self) -> None:
        """Record the TCP (robot time, 100 Hz) from now on."""
        self._take()
        self._drive(lambda arm: arm.start_recording())
        self._recording = True

    @property
    def recording(self) -> bool:
        return self._recording

    def stop_recording(self) -> dict[str, list]:
        """End the recording: ``{"t", "x", "v"}`` from t = 0 on the robot's clock."""
        self._recording = False
        traj = self._drive(lambda arm: arm.stop_recording())
        doc: dict[str, list] = traj.to_dict()
        return doc

    def cancel_recording(self) -> None:
        """Drop a recording in progress, if any."""
        if self._recording and self._holds():
            try:
                self._drive(lambda arm: arm.stop_recording() if arm.recording else None)
            except expected_errors():  # fewer than 2 samples, or the arm is gone: nothing to keep anyway
                pass
        self._recording = False

    def recorded_points(self) -> np.ndarray:
        arm = self._shared.arm
        if not self._recording or arm is None:
            return np.zeros((0, 3))
        points: np.ndarray = arm.recorded_points()
        return points

    def play(self, plan: Trajectory, speed: float = 1.0) -> None:
        """Execute ``plan`` on the real arm (approach first, at 1× speed); the run goes on in a thread."""
        if speed != 1.0:
            raise ActionNotPossibleError(f"a real arm executes at 1× speed only (asked {speed:g}×)")
        self._take()
        context, self._outcome, self._mode, self._hand, self._gizmo = self._context, [], "execute", None, None

        def run() -> None:
            try:
                self._outcome.append(self._shared.motion(lambda arm: arm.execute(context, plan)))
            except Exception as exc:  # noqa: BLE001 - finish_execution raises it on the action's thread
                self._outcome.append(exc)

        self._run = threading.Thread(target=run, name=f"franka-execute-{self._tab}", daemon=True)
        self._run.start()

    @property
    def execution_finished(self) -> bool:
        return self._run is None or not self._run.is_alive()

    def finish_execution(self) -> Any:
        """Wait for the run to end; its :class:`robot.ExecutionResult`, or the fault that ended it."""
        if self._run is not None:
            self._run.join()
        self._run, self._mode = None, "hold"
        outcome = self._outcome[0] if self._outcome else ActionNotPossibleError("no plan was executed")
        if isinstance(outcome, BaseException):
            raise outcome
        return outcome

    def advance(self, dt: float) -> ArmSnapshot:
        """The arm's pose as streamed; the holding tab also moves its virtual hand and tells new faults.

        ``dt`` (wall s) is not used: the virtual hand moves by the robot's clock.
        """
        shared = self._shared
        shared.poll()
        tcp, q, t = shared.pose()
        robot_dt, self._clock = max(0.0, t - self._clock), t  # the hand's pace is the robot's, not the page's
        if self._holds():
            self._follow_gizmo(tcp, robot_dt)
            self._tell_faults()
        self._show_notice()
        return ArmSnapshot(q=np.append(q, FINGER_OPENING_M), tcp=tcp, time=t, executing=not self.execution_finished)

    def close(self) -> None:
        """The tab closed: nothing of its own to end (the server releases the shared arm it held)."""

    def _show_notice(self) -> None:
        """Say on the "Robot arm" line whether this tab holds the arm, another does, or it is free."""
        holder = self._shared.holder
        who = "this" if holder == self._tab else "other" if holder is not None else "none"
        self.panel.show(wording.arm_notice(who, self._shared.offline))

    # ---- what only a real arm has -----------------------------------------------------------
    def stop(self) -> None:
        """Stop robot was pressed (any tab, viser's event loop): halt the arm in a hold, say so once."""
        dropped = self._shared.holder == self._tab and self._recording
        executing = not self.execution_finished
        self._shared.halt(by=self._tab)
        if self._shared.holder == self._tab:
            self._mode, self._hand, self._gizmo, self._recording = "hold", None, None, False
        if not executing:  # an execution's own status tells its stop
            self._client.add_notification(
                "Robot arm stopped", wording.arm_stopped(dropped), color="yellow", auto_close_seconds=10.0
            )

    def _holds(self) -> bool:
        return self._shared.holder == self._tab

    def _take(self) -> None:
        self._shared.claim(self._tab)

    def _drive(self, call: Any) -> Any:
        with self._shared.lock:
            return call(self._shared.driving())

    def _follow_gizmo(self, tcp: np.ndarray, dt: float) -> None:
        if self._gizmo is None or self._mode not in ("kinesthetic", "velocity"):
            return
        start = self._hand if self._hand is not None else tcp
        hand = step_toward(start, self._gizmo, dt)
        try:
            self._drive(lambda arm: arm.set_hand_target(hand))
            self._hand = hand
        except expected_errors():  # a fault meanwhile: polled and told below
            self._gizmo = None

    def _tell_faults(self) -> None:
        shared = self._shared
        if shared.fault_count == self._faults_seen:
            return
        self._faults_seen = shared.fault_count
        dropped = self._recording
        self.cancel_recording()
        self._mode, self._hand, self._gizmo = "hold", None, None
        self._client.add_notification(
            "Robot arm stopped", wording.arm_fault(shared.fault_text, dropped), color="red", auto_close_seconds=None
        )


def real_arms(spec: str, **connect: Any) -> ArmFactory:
    """The factory for a server driving the arm ``spec`` names (``"franka:HOST"``); connects now.

    ``connect`` goes to :class:`robot.franka.FrankaArm` (``tcp_offset_m``, ``realtime``, ``model``).
    Raises ``robot.exceptions.ArmConnectionError`` (or RobotSpecError) before any tab is served.
    """
    from robot.franka import FrankaArm, parse_host

    host = parse_host(spec)
    shared = SharedRealArm(lambda: FrankaArm(host, **connect))
    return ArmFactory(
        make=lambda context, client: TabRealArm(shared, client, context),
        robot="franka",
        execution_speeds=REAL_ARM_SPEEDS,
        release=shared.release,
        close=shared.close,
        describe=shared.describe,
    )
