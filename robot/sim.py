"""PandaSim: one simulated, impedance-controlled Panda in one task context, stepped at 1 kHz.

Modes (what the 1 kHz controller does each tick):

- ``"hold"``: stiff impedance (K = gains.stiffness) at a fixed point, gripper down.
- ``"kinesthetic"``: gravity compensation only; the user's hand (:func:`robot.modes.hand_force`) pulls the
  TCP toward :meth:`set_hand_target`'s target, gripper held down. No target: it floats where released.
- ``"velocity"``: :class:`robot.modes.LineGuide`: the user shows *speed* along the straight start→goal
  line. The obstacle is not solid in this mode: where the line crosses it (scenario 1) the arm passes.
- ``"execute"``: impedance tracking of a timed plan (:meth:`start_execution`), statistics kept; a hand
  target is a push (:func:`robot.modes.push_force`) the controller yields to.

The hand force is applied as a physical external force (``qfrc_applied = Jᵀ F``), the way a person pushes
a real arm, so it is not limited by the motors' torques. One per browser client, used by one thread at a time.
"""

from __future__ import annotations

import math
import time as _time
from collections.abc import Sequence

import mujoco
import numpy as np

from planner import Context, Trajectory
from planner.arrays import FloatArray
from robot._validate import as_number, as_point
from robot.contacts import current_contacts
from robot.controller import ImpedanceController, ImpedanceGains
from robot.exceptions import InvalidRobotInputError, ModeError, SimulationError
from robot.ik import PandaIK
from robot.model import FINGER_OPENING_M, TIMESTEP_S
from robot.modes import FREE_DAMPING, LineGuide, Mode, as_mode, hand_force, push_force
from robot.recorder import TcpRecorder
from robot.reference import TrajectoryReference
from robot.rollback import StateGuard
from robot.scene import apply_context, build_scene, set_obstacle_solid
from robot.tracking import ExecutionResult, ExecutionRun, ExecutionTracker
from robot.workspace import check_plan

Point = Sequence[float] | FloatArray  # x, y, z (m or N)
SETTLE_S = 0.5  # s held at the goal after a plan before the final error is measured
MAX_STEP_S = 60.0  # a single step() call; longer means a unit mistake


class PandaSim:
    """A MuJoCo Panda with table, obstacle and markers of ``context``; starts in ``"hold"`` at the start.

    Example:
        >>> from planner import load_scenario
        >>> sim = PandaSim(load_scenario("scenario-1"))      # arm at the start (0.45, 0.5, 0.1), mode "hold"
        >>> sim.set_mode("kinesthetic"); sim.start_recording()
        >>> sim.set_hand_target([0.45, 0.3, 0.15]); sim.step(1.0)
        >>> demo = sim.stop_recording()                      # planner.Trajectory (t, x, v) at 100 Hz
        >>> demo.x.shape, bool(abs(demo.x[-1, 1] - 0.3) < 0.01)   # the hand pulled it 20 cm along y
        ((101, 3), True)
    """

    def __init__(self, context: Context, gains: ImpedanceGains | None = None, record_period_steps: int = 10) -> None:
        if not isinstance(context, Context):
            raise InvalidRobotInputError("context", f"expected a planner.Context, got {type(context).__name__}")
        self.context = context
        self._build(context, gains or ImpedanceGains())
        self.recorder = TcpRecorder(record_period_steps)
        self._zero3 = np.zeros(3)
        self._hand_target: FloatArray | None = None
        self._external = np.zeros(3)
        self._pushing = False
        self._applied = False
        self._time_debt = 0.0
        self._steps = 0
        self._mode: Mode = "hold"
        self._hold_point = np.zeros(3)
        self._run: ExecutionRun | None = None  # the current or last plan execution
        self.reset()

    # ---- scene and state -------------------------------------------------------------------
    def set_context(self, context: Context) -> None:
        """Move table, obstacle, markers (and base) to an edited context; the arm stays where it is."""
        if not isinstance(context, Context):
            raise InvalidRobotInputError("context", f"expected a planner.Context, got {type(context).__name__}")
        if self._mode == "execute":
            raise ModeError("cannot edit the scene while a plan executes; switch to 'hold' first")
        if not np.array_equal(context.robot_base, self.context.robot_base):
            self._rebuild(context)
            set_obstacle_solid(self.scene, self._mode != "velocity")
        else:
            apply_context(self.scene, context, self.data)
        self.context = context
        mujoco.mj_forward(self.model, self.data)
        if self._mode == "velocity":
            self._guide = LineGuide(context.start, context.goal, self.controller.gains)

    def _build(self, context: Context, gains: ImpedanceGains) -> None:
        self.scene = build_scene(context)
        self.model = self.scene.model
        self.data = mujoco.MjData(self.model)
        self.ik = PandaIK(self.scene)
        self.controller = ImpedanceController(self.scene, self.data, gains)
        joint_ids = self.model.dof_jntid[self.scene.arm_dof]
        self.joint_low = self.model.jnt_range[joint_ids, 0].copy()
        self.joint_high = self.model.jnt_range[joint_ids, 1].copy()

    def _rebuild(self, context: Context) -> None:
        # a moved base changes the static kinematic tree: recompile, keep the joint angles
        q = self.joint_positions
        self._build(context, self.controller.gains)
        self._place(q)
        self._hold_point = self.tcp_position.copy()

    def reset(self, position: Point | None = None) -> None:
        """Place the arm by IK at ``position`` (default: the context's start), at rest, mode ``"hold"``."""
        target = self.context.start if position is None else as_point(position, "position")
        result = self.ik.require_reachable(target, what=f"reset position {np.round(target, 3).tolist()}")
        self._place(result.q)
        self.set_mode("hold")

    def _place(self, q: FloatArray) -> None:
        d, s = self.data, self.scene
        mujoco.mj_resetData(self.model, d)
        d.qpos[s.arm_qpos] = q
        d.qpos[s.finger_qpos] = FINGER_OPENING_M
        d.qpos[s.finger_qpos + 1] = FINGER_OPENING_M
        d.ctrl[7] = FINGER_OPENING_M
        self._steps = 0
        self._time_debt = 0.0
        self._run = None
        mujoco.mj_forward(self.model, d)
        self._guard = StateGuard(self.model, d)

    def set_gains(self, gains: ImpedanceGains) -> None:
        """New impedance gains (validated by :class:`ImpedanceGains`: absurd values raise there)."""
        if not isinstance(gains, ImpedanceGains):
            raise InvalidRobotInputError("gains", f"expected ImpedanceGains, got {type(gains).__name__}")
        self.controller.set_gains(gains)
        if self._mode == "velocity":
            self._guide = LineGuide(self.context.start, self.context.goal, gains)

    # ---- modes -----------------------------------------------------------------------------
    @property
    def mode(self) -> Mode:
        """The current mode (see the module docstring)."""
        return self._mode

    def set_mode(self, mode: str, trajectory: Trajectory | None = None) -> None:
        """Switch mode; ``"execute"`` needs ``trajectory`` (same as :meth:`start_execution`)."""
        new_mode = as_mode(mode)
        if new_mode == "execute":
            if trajectory is None:
                raise InvalidRobotInputError("trajectory", "mode 'execute' needs a planner.Trajectory")
            self.start_execution(trajectory)
            return
        self._hold_point = self.tcp_position.copy()
        self._hand_target = None
        self._mode = new_mode
        # the velocity demonstration's path is the straight line, which may cross the obstacle (scenario 1)
        set_obstacle_solid(self.scene, new_mode != "velocity")
        mujoco.mj_forward(self.model, self.data)  # contacts() reflects the change at once
        if new_mode == "velocity":
            self._guide = LineGuide(self.context.start, self.context.goal, self.controller.gains)

    def set_hand_target(self, xyz: Point | None) -> None:
        """Where the user's hand pulls the TCP (kinesthetic/velocity; while executing, a push); None lets go."""
        if self._mode == "hold":
            raise ModeError("a hand target needs mode 'kinesthetic', 'velocity' or 'execute' (now 'hold')")
        self._hand_target = None if xyz is None else as_point(xyz, "hand_target")

    def apply_external_force(self, force: Point) -> None:
        """A constant external force (N, world) on the TCP until changed; [0, 0, 0] removes it."""
        self._external = as_point(force, "force")
        self._pushing = bool(self._external.any())

    # ---- execution ---------------------------------------------------------------------------
    def check_trajectory(self, trajectory: Trajectory) -> tuple[TrajectoryReference, FloatArray]:
        """The 1 kHz reference and start joints; :class:`WorkspaceError` / :class:`UnreachableTargetError`
        if the plan cannot run (nothing moves)."""
        if not isinstance(trajectory, Trajectory):
            raise InvalidRobotInputError(
                "trajectory", f"expected a planner.Trajectory, got {type(trajectory).__name__}"
            )
        ref = TrajectoryReference(trajectory, TIMESTEP_S)
        return ref, check_plan(self.scene, self.ik, ref, self.context.table_height)

    def start_execution(self, trajectory: Trajectory, settle_s: float = SETTLE_S, *, from_here: bool = False) -> None:
        """Check the plan, place the arm at its first point and track it from the next step on;
        ``from_here``: an executing arm goes on along it from where it is (a re-plan from its state)."""
        as_number(settle_s, "settle_s", 0.0, 10.0)
        if from_here and self._mode != "execute":
            raise ModeError(f"only an executing arm goes on along a new plan (now {self._mode!r})")
        ref, q_start = self.check_trajectory(trajectory)  # raises before any change
        if not from_here:
            self._place(q_start)
        self._mode = "execute"
        set_obstacle_solid(self.scene, True)
        tracker = ExecutionTracker(ref, self.time, settle_s, self.joint_low, self.joint_high)
        self._run = ExecutionRun(self.scene, tracker, self.recorder.period_steps, self.tcp_position)

    def reference_now(self) -> tuple[FloatArray, FloatArray, float]:
        """The executed plan's reference position (m), velocity (m/s) and time into it (s) now."""
        if self._run is None or self._mode != "execute":
            raise ModeError("no plan is executing; call start_execution(trajectory) first")
        return self._run.reference(self.time)

    @property
    def execution_finished(self) -> bool:
        """True once the plan and its settle time are over (the arm then holds the last point)."""
        return self._run is not None and self._run.finished(self.time)

    @property
    def execution_remaining_s(self) -> float:
        """Simulated seconds left of the plan and its settle time (0 when finished or not executing)."""
        return 0.0 if self._run is None else self._run.remaining_s(self.time)

    def execution_result(self, wall_seconds: float | None = None) -> ExecutionResult:
        """Statistics of the current/last run; ``wall_seconds`` (default: time stepping) sets the realtime factor."""
        if self._run is None:
            raise ModeError("no plan has been executed; call start_execution(trajectory) first")
        return self._run.result(self.time, self.context, self.tcp_position, wall_seconds)

    # ---- recording ---------------------------------------------------------------------------
    def start_recording(self) -> None:
        """Record the TCP path from now on (at t = 0, then every ``record_period_steps`` steps)."""
        self.recorder.start(self.time)
        self.recorder.sample(self.time, self.tcp_position, self.tcp_velocity)

    def stop_recording(self) -> Trajectory:
        """The recorded demonstration as a Trajectory (t from 0, x, v)."""
        return self.recorder.stop()

    @property
    def recording(self) -> bool:
        """Whether a recording is running."""
        return self.recorder.active

    # ---- stepping ----------------------------------------------------------------------------
    def step(self, seconds: float) -> None:
        """Advance ``seconds`` of simulated time in 1 ms physics + control ticks (rounded to whole ticks)."""
        seconds = as_number(seconds, "seconds", 0.0, MAX_STEP_S)  # longer: step in smaller chunks
        # carry the sub-tick remainder: 30 Hz frames of 33.3 ms must not run the clock 1 % slow
        n = int(math.floor((seconds + self._time_debt) / TIMESTEP_S + 1e-6))
        self._time_debt = max(0.0, seconds + self._time_debt - n * TIMESTEP_S)
        warnings = self._guard.warnings()
        wall0, cpu0 = _time.perf_counter(), _time.process_time()
        for _ in range(n):
            self._tick()
        if self._run is not None:
            self._run.wall_s += _time.perf_counter() - wall0
            self._run.cpu_s += _time.process_time() - cpu0
        if self._guard.diverged(warnings):  # MuJoCo itself resets the data and only counts a warning
            self._roll_back()
            raise SimulationError("the physics diverged (non-finite state); rolled back and switched to 'hold'")
        self._guard.save()

    def _tick(self) -> None:
        m, d, s = self.model, self.data, self.scene
        mujoco.mj_step1(m, d)
        mode = self._mode
        ctl = self.controller
        x = d.site_xpos[s.tcp_site]
        # the hand acts on last tick's velocity (1 ms old): a person's hand is far slower than that
        force = None
        if self._hand_target is not None:
            v = ctl.tcp_velocity[:3]
            if mode == "execute":  # a push: the hand moves with the arm, so its spring alone acts
                force = push_force(self._hand_target, x)
            elif mode == "kinesthetic":
                force = hand_force(self._hand_target, x, v)
            else:
                force = self._guide.hand_force(self._hand_target, x, v)
        accounting = False
        run = self._run
        if mode == "execute":
            if run is None:  # start_execution makes the run before it switches the mode
                raise ModeError("mode 'execute' has no plan; call start_execution(trajectory)")
            ref, tracker = run.ref, run.tracker
            elapsed = d.time - tracker.start_time
            k = ref.index(elapsed)
            x_ref = ref.x[k]
            ratio = ctl.apply(x_ref, ref.v[k], ref.a[k], ctl.stiffness, ctl.damping, True)
            # statistics cover the plan and its settle time only: stepping past the end changes nothing
            accounting = not run.finished(d.time)
            if accounting:
                tracker.tick(elapsed, math.dist(x_ref, x), ratio, d.qpos[s.arm_qpos], d.nl > 0)
        elif mode == "hold":
            ctl.apply(self._hold_point, self._zero3, None, ctl.stiffness, ctl.damping)
        elif mode == "kinesthetic":
            ctl.apply(x, self._zero3, None, 0.0, FREE_DAMPING)
        else:
            g = self._guide
            along = None if force is None else (g.direction, float(force @ g.direction))
            ctl.apply(g.anchor(x), self._zero3, None, g.stiffness, g.damping, line_force=along)
        if force is not None or self._pushing:
            total = self._external if force is None else force + self._external
            d.qfrc_applied[:] = ctl._jac[:3].T @ total
            self._applied = True
        elif self._applied:
            d.qfrc_applied[:] = 0.0
            self._applied = False
        mujoco.mj_step2(m, d)
        self._steps += 1
        if accounting and run is not None:
            run.contacts.update(d, d.time - run.tracker.start_time)
        if self._steps % self.recorder.period_steps == 0:
            if self.recorder.active:
                self.recorder.sample(d.time, d.site_xpos[s.tcp_site], ctl.tcp_velocity[:3])
            if accounting and run is not None:
                run.executed.sample(d.time, d.site_xpos[s.tcp_site], ctl.tcp_velocity[:3])

    def _roll_back(self) -> None:
        self._guard.restore()
        self._external = np.zeros(3)
        self._pushing = self._applied = False
        self._run = None
        self.set_mode("hold")

    # ---- read-outs ---------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulated time (s) since the last reset/placement."""
        return float(self.data.time)

    @property
    def tcp_position(self) -> FloatArray:
        """TCP position (3,) in the world frame (m)."""
        return np.array(self.data.site_xpos[self.scene.tcp_site])

    @property
    def tcp_velocity(self) -> FloatArray:
        """TCP linear velocity (3,) in m/s."""
        jacp = np.zeros((3, self.model.nv))
        mujoco.mj_jacSite(self.model, self.data, jacp, None, self.scene.tcp_site)
        v: FloatArray = jacp @ self.data.qvel
        return v

    @property
    def joint_positions(self) -> FloatArray:
        """The 7 arm joint angles (rad)."""
        return np.array(self.data.qpos[self.scene.arm_qpos])

    def viewer_configuration(self) -> FloatArray:
        """8 values for ``ViserUrdf.update_cfg``: the 7 joints and finger 1's opening (m)."""
        return np.append(self.joint_positions, self.data.qpos[self.scene.finger_qpos])

    def contacts(self) -> list[dict[str, object]]:
        """Penetrating contacts right now: ``[{"with": "obstacle"|"table"|"self", "depth_m", "position", "links"}]``."""
        found = current_contacts(self.scene, self.data)
        return [{"with": k, "depth_m": d, "position": pos, "links": links} for k, d, pos, links in found]
