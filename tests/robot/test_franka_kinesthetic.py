"""A hand pushes franky-sim's FR3 (a MuJoCo force on its hand) while FrankaArm records: the demo follows and teaches."""

from __future__ import annotations

import threading
import time

import mujoco
import numpy as np
import pytest

from planner import Context, Trajectory, Weights, learn, validate_demonstration
from robot import PandaSim
from robot.franka import FrankaArm
from tests.robot.franky_sim import embedded_sim

pytestmark = pytest.mark.franka
HAND_TO_TCP = 0.1034  # m along the hand's z: franky's end-effector frame with the Franka Hand


def _polyline_distance(points: np.ndarray, path: np.ndarray) -> np.ndarray:
    a, b = path[:-1], path[1:]
    ab = b - a
    out = []
    for p in points:
        s = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.einsum("ij,ij->i", ab, ab), 0.0, 1.0)
        out.append(np.min(np.linalg.norm(a + s[:, None] * ab - p, axis=1)))
    return np.array(out)


def _arc(start: np.ndarray, over: np.ndarray, goal: np.ndarray, n: int = 200) -> np.ndarray:
    """The quadratic Bézier start → (pulled toward ``over``) → goal: a smooth push, no corner to cut."""
    s = np.linspace(0.0, 1.0, n)[:, None]
    return (1 - s) ** 2 * start + 2 * s * (1 - s) * over + s**2 * goal


class Hand:
    """A person's hand on the FR3's hand: a 2000 N/m, 120 N s/m spring (≤ 80 N) toward a target moving on ``path``."""

    def __init__(self, sim, path: np.ndarray, seconds: float) -> None:
        self.model, self.data = sim.model, sim.data
        self.body = self.model.body("robot0_hand").id
        self.path, self.seconds = path, seconds
        self.done = threading.Event()
        self.truth: list[tuple[float, np.ndarray]] = []  # (sim time, TCP) as MuJoCo has it
        self.thread = threading.Thread(target=self._push, daemon=True)

    def tcp(self) -> np.ndarray:
        d = self.data
        return d.xpos[self.body] + d.xmat[self.body].reshape(3, 3) @ [0.0, 0.0, HAND_TO_TCP]

    def _push(self) -> None:
        t0 = self.data.time
        knots = np.linspace(0.0, 1.0, len(self.path))
        velocity = np.zeros(6)
        while not self.done.is_set():
            s = min((self.data.time - t0) / self.seconds, 1.0)
            s = 3 * s**2 - 2 * s**3
            target = np.array([np.interp(s, knots, self.path[:, i]) for i in range(3)])
            mujoco.mj_objectVelocity(self.model, self.data, mujoco.mjtObj.mjOBJ_BODY, self.body, velocity, 0)
            force = 2000.0 * (target - self.tcp()) - 120.0 * velocity[3:]
            norm = np.linalg.norm(force)
            self.data.xfrc_applied[self.body, :3] = force * min(1.0, 80.0 / max(norm, 1e-9))
            self.truth.append((self.data.time, self.tcp().copy()))
            time.sleep(0.001)
        self.data.xfrc_applied[self.body] = 0.0


def _path_vector(weights: Weights) -> np.ndarray:
    path = weights.to_dict()["path"]
    return np.concatenate([np.atleast_1d(np.asarray(v, dtype=float)) for v in path.values()])


def _simulated_drag(ctx: Context, path: np.ndarray) -> Trajectory:
    """The same push on the MuJoCo Panda: its hand target moves along ``path`` in 4 s, then 1.5 s at rest."""
    sim = PandaSim(ctx)
    sim.set_mode("kinesthetic")
    sim.start_recording()
    knots = np.linspace(0.0, 1.0, len(path))
    for k in range(1, 81):
        s = k / 80
        s = 3 * s**2 - 2 * s**3
        sim.set_hand_target([np.interp(s, knots, path[:, i]) for i in range(3)])
        sim.step(0.05)
    sim.step(1.5)
    return sim.stop_recording()


def test_a_pushed_demonstration_is_recorded_and_teaches_the_planner():
    with embedded_sim() as (host, sim):
        arm = FrankaArm(host)
        try:
            start = arm.current_tcp()  # franky-sim's initial pose, about (0.554, 0, 0.521)
            goal = np.array([0.45, 0.30, 0.22])
            over = np.array([0.52, 0.15, 0.42])
            ctx = Context(start=start, goal=goal, obstacle_center=[0.50, 0.15, 0.18], obstacle_radius=0.08)
            path = _arc(start, over, goal)
            arm.begin_kinesthetic()
            arm.start_recording()
            hand = Hand(sim, path, seconds=4.0)
            t0 = sim.data.time
            hand.thread.start()
            while sim.data.time - t0 < 5.5:  # 4 s of pushing and 1.5 s to come to rest (robot time)
                time.sleep(0.05)
            demo = arm.stop_recording()
            hand.done.set()
            hand.thread.join()
        finally:
            arm.close()
    gaps = _polyline_distance(demo.x, path)
    truth = np.array([x for _, x in hand.truth])
    print(f"MuJoCo's own TCP: max {_polyline_distance(truth, path).max() * 1e3:.1f} mm off the path")
    print(f"pushed demo: {len(demo.t)} samples over {demo.t[-1]:.2f} s, max {gaps.max() * 1e3:.1f} mm off the path")
    steps = np.diff(demo.t)
    print(f"sample steps: median {np.median(steps) * 1e3:.1f} ms, max {steps.max() * 1e3:.1f} ms")
    assert demo.t[-1] > 5.0 and np.median(steps) == pytest.approx(0.01, abs=0.001) and steps.max() < 0.15
    assert gaps.max() < 0.01
    assert np.linalg.norm(demo.x[-1] - goal) < 0.01 and np.linalg.norm(demo.x[0] - start) < 0.002
    clean = validate_demonstration(ctx, demo)
    assert clean.x.shape[1] == 3
    before = Weights()
    # the paper's rule steps on every demonstration, so it shows what the recording teaches
    # (the default learner may hold still where a step would not bring the plan closer)
    after = learn(ctx, demo.to_dict(), before, part="path", learner="paper")
    assert after.to_dict()["path"] != before.to_dict()["path"]
    assert after.to_dict()["velocity"] == before.to_dict()["velocity"]
    learn(ctx, demo.to_dict(), before, part="path")  # and the default learner accepts it
    # the same arc dragged on the simulated Panda teaches (nearly) the same path weights
    simulated = learn(ctx, _simulated_drag(ctx, path).to_dict(), before, part="path", learner="paper")
    real_w, sim_w = _path_vector(after), _path_vector(simulated)
    cosine = float(real_w @ sim_w / (np.linalg.norm(real_w) * np.linalg.norm(sim_w)))
    print(f"path weights learned from franky-sim vs the simulated Panda: cosine {cosine:.3f}")
    assert cosine > 0.9


def test_the_velocity_mode_yields_along_the_line_only():
    with embedded_sim() as (host, sim):
        arm = FrankaArm(host)
        try:
            start = arm.current_tcp()
            goal = start + np.array([-0.10, 0.30, -0.15])
            u = (goal - start) / np.linalg.norm(goal - start)
            across = np.cross(u, [0.0, 0.0, 1.0])
            arm.begin_velocity(start, goal)
            arm.start_recording()
            body = sim.model.body("robot0_hand").id
            t0 = sim.data.time
            sim.data.xfrc_applied[body, :3] = 7.0 * u + 6.0 * across  # a clumsy push, half of it sideways
            while sim.data.time - t0 < 1.5:
                time.sleep(0.02)
            sim.data.xfrc_applied[body] = 0.0
            demo = arm.stop_recording()
        finally:
            arm.close()
    rel = demo.x - start
    along = rel @ u
    off = np.linalg.norm(rel - np.outer(along, u), axis=1)
    print(f"velocity mode: {along.max() * 100:.1f} cm along the line, at most {off.max() * 1e3:.1f} mm off it")
    # 6 N across a 2000 N/m spring: 3 mm, plus a few mm that the simulated joints' Coulomb friction holds
    # (franky-sim's fr3.xml: frictionloss 0.25-1.1 Nm, which no torque of ours compensates)
    assert along.max() > 0.05 and off.max() < 0.01
