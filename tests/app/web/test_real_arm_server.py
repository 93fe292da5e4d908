"""``prefteach serve --robot franka:HOST`` against franky-sim, driven by headless clients as two browser tabs.

One server start and one story (the real-time runs are the expensive part on CI's 2 cores):
tab A (the experimenter's free play) takes the arm with its demonstration, learns, plans, executes,
and stops an execution mid-way from the page; tab B (a study participant) watches the arm move,
is told it waits, is refused when it asks for the arm, and gets it once A closed. The hand's
speed after the Stop is read from franky-sim's own MuJoCo data (this process embeds the simulator).
"""

from __future__ import annotations

import json
import sqlite3
import threading
import time

import numpy as np
import pytest

from app import ui_labels
from app.client.exceptions import ActionRefusedError
from app.client.headless import HeadlessClient
from app.client.server_process import ServerProcess
from app.web import wording
from planner import Trajectory, load_scenario
from tests.robot.franky_sim import embedded_sim

pytestmark = [pytest.mark.franka, pytest.mark.e2e]
HALTED_M_S = 0.005  # slower than this the hand is at rest
STOP_WITHIN_S = 0.5


def _demonstration() -> Trajectory:
    """A path demonstration of scenario 2: start → over the near side of the bag → goal, minimum-jerk in 6 s."""
    ctx = load_scenario("scenario-2")
    tau = np.linspace(0.0, 1.0, 120)
    s = (10 * tau**3 - 15 * tau**4 + 6 * tau**5)[:, None]
    over = np.array([0.32, 0.15, 0.32])
    x = (1 - s) ** 2 * ctx.start + 2 * s * (1 - s) * over + s**2 * ctx.goal
    return Trajectory(t=6.0 * tau, x=x)


class HandWatch:
    """Samples franky-sim's FR3 hand (sim time, wall time, position) every 5 ms in a thread."""

    def __init__(self, sim) -> None:
        self.data, self.body = sim.data, sim.model.body("robot0_hand").id
        self.samples: list[tuple[float, float, np.ndarray]] = []
        self._stop = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self) -> None:
        while not self._stop.is_set():
            self.samples.append((float(self.data.time), time.monotonic(), self.data.xpos[self.body].copy()))
            time.sleep(0.005)  # more often only slows franky-sim's loop in this process

    def speeds(self, since_wall: float = -np.inf, window_s: float = 0.03) -> list[tuple[float, float, float]]:
        """(wall time, sim time, speed in m/s over ``window_s`` of sim time) from ``since_wall`` on."""
        rows = [r for r in list(self.samples) if r[1] >= since_wall]
        out = []
        j = 0
        for i in range(len(rows)):
            while rows[i][0] - rows[j][0] > window_s:
                j += 1
            dt = rows[i][0] - rows[j][0]
            if dt > 0.5 * window_s:
                out.append((rows[i][1], rows[i][0], float(np.linalg.norm(rows[i][2] - rows[j][2]) / dt)))
        return out

    def speed(self) -> float:
        recent = self.speeds(time.monotonic() - 0.2)
        return recent[-1][2] if recent else 0.0

    def position(self) -> np.ndarray:
        return self.samples[-1][2]

    def close(self) -> None:
        self._stop.set()
        self.thread.join(2.0)


@pytest.fixture(scope="module")
def story(tmp_path_factory):
    """Run the whole two-tab session once; the tests below check what it recorded."""
    db = str(tmp_path_factory.mktemp("real-arm") / "study.sqlite")
    seen: dict = {}
    with embedded_sim() as (host, sim), ServerProcess(db, extra=("--robot", f"franka:{host}")) as server:
        watch = HandWatch(sim)
        seen["log"] = server.log
        a = HeadlessClient(server.experimenter_url, "FA01", free_play=True, timeout=240.0, speed=0.6)
        b = HeadlessClient(server.url, "FB01", timeout=60.0)
        try:
            a.connect()
            b.connect()
            seen["b_before"] = b.arm_notice()
            a.set_scenario("scenario-2")
            seen["demonstrate"] = a.demonstrate(_demonstration(), "path")
            seen["a_holding"], seen["b_waiting"] = a.arm_notice(), b.arm_notice()
            try:
                b.demonstrate(_demonstration(), "path")
            except ActionRefusedError as exc:
                seen["b_refused"] = str(exc)
            seen["b_state"] = b.state()
            a.learn("path")
            seen["plan"] = a.plan()
            seen["stop"] = _stopped_execution(a, b, watch)
            seen["a_after_stop"] = a.state()
            wall = time.monotonic()
            seen["executed"] = a.execute(timeout=300.0)
            seen["execute_wall_s"] = time.monotonic() - wall
            seen["execute_status"] = a.status()
            a.close()
            deadline = time.monotonic() + 10.0
            while time.monotonic() < deadline and b.arm_notice() != wording.arm_notice("none"):
                time.sleep(0.1)
            seen["b_after_a_closed"] = b.arm_notice()
        finally:
            a.close()
            b.close()
            watch.close()
    with sqlite3.connect(db) as conn:
        conn.row_factory = sqlite3.Row
        seen["executions"] = [dict(r) for r in conn.execute("SELECT * FROM executions")]
        seen["failed"] = [dict(r) for r in conn.execute("SELECT * FROM events WHERE kind = 'execution_failed'")]
        seen["demonstrations"] = [dict(r) for r in conn.execute("SELECT * FROM demonstrations")]
    return seen


def _stopped_execution(a: HeadlessClient, b: HeadlessClient, watch: HandWatch) -> dict:
    """Execute, press Stop robot once the hand moved 8 cm at > 10 cm/s, and time how long until it is at rest."""
    outcome: list[object] = []
    b_before = b.connection.read(lambda m: m.world_pose(ui_labels.HANDLE_NODE)[1])

    def run() -> None:
        try:
            outcome.append(a.execute(timeout=300.0))
        except ActionRefusedError as exc:
            outcome.append(exc)

    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    deadline, origin = time.monotonic() + 120.0, watch.position()
    while time.monotonic() < deadline and (watch.speed() < 0.1 or np.linalg.norm(watch.position() - origin) < 0.08):
        time.sleep(0.01)
    speed_at_stop = watch.speed()
    b_moving = b.connection.read(lambda m: m.world_pose(ui_labels.HANDLE_NODE)[1])
    sent = a.stop_robot()
    time.sleep(1.5)
    after = watch.speeds(sent)
    halted = next(
        (w for w, _t, v in after if v < HALTED_M_S and all(u < HALTED_M_S for ww, _, u in after if ww >= w)), None
    )
    sim_at_sent = after[0][1] if after else np.nan
    halted_sim = next((t for w, t, _v in after if w == halted), np.nan)
    thread.join(60.0)
    return {
        "speed_at_stop": speed_at_stop,
        "halt_wall_s": (halted - sent) if halted is not None else np.inf,
        "halt_sim_s": halted_sim - sim_at_sent,
        "max_speed_after_1s": max((v for w, _t, v in after if w > sent + 1.0), default=np.nan),
        "outcome": outcome[0] if outcome else None,
        "status": a.status(),
        "b_moved_m": float(np.linalg.norm(np.asarray(b_moving) - np.asarray(b_before))),
    }


def test_the_arm_is_one_tab_s_and_the_other_tab_waits_and_says_so(story):
    assert story["b_before"] == wording.arm_notice("none")
    assert story["a_holding"] == wording.arm_notice("this")
    assert story["b_waiting"] == wording.arm_notice("other")
    assert "held by another tab" in story["b_refused"]
    assert story["b_state"]["demonstrations"] == []  # nothing stored for the waiting tab
    assert story["stop"]["b_moved_m"] > 0.02, "the waiting tab shows the real arm moving"
    assert story["b_after_a_closed"] == wording.arm_notice("none"), "released when the holding tab closed"
    assert any("robot arm: Franka fr3" in line for line in story["log"])


def test_free_play_demonstrates_learns_plans_and_executes_on_the_real_arm(story):
    demos = [d for d in story["demonstrations"] if d["participant"] == "FA01"]
    assert len(demos) == 1 and demos[0]["learned"]
    assert story["plan"]["id"]
    assert story["executed"]["executed"] is True
    (execution,) = story["executions"]
    metrics = json.loads(execution["metrics_json"])
    assert metrics["robot"] == "franka" and metrics["realtime_factor"] is None
    assert metrics["rms_error_m"] < 0.01 and metrics["max_error_m"] < 0.025
    print(
        f"\nreal-arm execute: {story['execute_wall_s']:.1f} s wall, RMS {metrics['rms_error_m'] * 1000:.1f} mm, "
        f"max {metrics['max_error_m'] * 1000:.1f} mm; status {story['execute_status']!r}"
    )


def test_a_stop_from_the_page_halts_the_arm_within_half_a_second_and_nothing_half_done_is_stored(story):
    stop = story["stop"]
    print(
        f"\nstop at {stop['speed_at_stop']:.3f} m/s: at rest after {stop['halt_wall_s']:.3f} s wall "
        f"({stop['halt_sim_s']:.3f} s of sim time); status {stop['status']!r}"
    )
    assert stop["speed_at_stop"] >= 0.1
    # on the arm's own clock: franky-sim runs at 0.4-0.7x the wall clock here, a real arm at 1x
    assert stop["halt_sim_s"] <= STOP_WITHIN_S
    assert stop["max_speed_after_1s"] < HALTED_M_S, "held after the stop"
    assert isinstance(stop["outcome"], ActionRefusedError) and "stopped on request" in str(stop["outcome"])
    assert len(story["failed"]) == 1 and "stopped on request" in story["failed"][0]["detail_json"]
    assert "execute" in story["a_after_stop"]["allowed"]  # the participant goes on: Execute again succeeded
    assert len(story["executions"]) == 1  # only the completed run is stored


def test_a_lost_arm_is_told_once_and_reconnected_when_it_is_back():
    from app.web.arms.shared_real_arm import RECONNECT_S, SharedRealArm
    from robot.franka import FrankaArm
    from tests.robot.franky_sim import FrankySimProcess

    sim = FrankySimProcess().start()
    host = sim.host
    shared = SharedRealArm(lambda: FrankaArm(host))
    restarted = None
    try:
        sim.kill()  # the controller vanishes, as with a pulled cable
        deadline = time.monotonic() + 10.0
        while shared.offline is None and time.monotonic() < deadline:
            shared.poll()
            time.sleep(0.03)
        shared.poll()
        assert shared.fault_count == 1 and "the robot's controller" in shared.fault_text  # lost, in either words
        assert shared.arm is None and shared.offline == shared.fault_text
        restarted = FrankySimProcess(host).start()
        deadline = time.monotonic() + 15 * RECONNECT_S  # a connection under CI load may take a few attempts
        while shared.arm is None and time.monotonic() < deadline:
            time.sleep(0.1)
        assert shared.arm is not None and shared.arm.alive and shared.offline is None, shared.offline
        assert shared.fault_count == 1  # told once
    finally:
        shared.close()
        for server in (sim, restarted):
            if server is not None:
                server.stop()
