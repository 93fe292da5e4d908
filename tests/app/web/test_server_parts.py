"""The browser app's pure parts: slider demonstrations, plan drawing, workspace clamp, pacing."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest

from app import ui_labels
from app.domain.snapshot import trajectory_of
from app.domain.speed_sliders import slider_demonstration
from app.web.arms import clamp_to_workspace
from app.web.gui.plots import flatten_weights, profile
from app.web.live import MIN_PERIOD_S, LiveLoop
from app.web.scene.task_scene import camera_pose
from app.web.scene.traces import MARKER_INTERVAL_S, line_segments, speed_colors, speeds, time_markers
from planner import NEAR_DISTANCE_M, Trajectory, load_scenario, validate_demonstration


def test_slider_demonstration_is_slow_near_the_obstacle_and_valid():
    ctx = load_scenario("scenario-1")
    doc = slider_demonstration(ctx, near=0.05, far=0.3)
    validate_demonstration(ctx, Trajectory.from_dict(doc))  # the planner accepts it as it is
    v = speeds(Trajectory.from_dict(doc))
    near = np.linalg.norm(np.asarray(doc["x"]) - ctx.obstacle_center, axis=1) < NEAR_DISTANCE_M - 0.02
    assert near.any() and (~near).any()
    assert np.median(v[near]) == pytest.approx(0.05, rel=0.2)
    assert v[~near].max() == pytest.approx(0.3, rel=0.1)
    assert v[0] < 0.05 and v[-1] < 0.05  # starts and ends at rest
    assert np.allclose(doc["x"][0], ctx.start) and np.allclose(doc["x"][-1], ctx.goal)


def test_slider_demonstration_refuses_speeds_outside_the_sliders():
    with pytest.raises(ValueError, match="speed near obstacle"):
        slider_demonstration(load_scenario("scenario-1"), near=float("nan"), far=0.3)
    with pytest.raises(ValueError, match="speed far from obstacle"):
        slider_demonstration(load_scenario("scenario-1"), near=0.1, far=5.0)


def test_time_markers_are_equally_spaced_in_time_and_crowd_where_slow():
    t = np.linspace(0.0, 2.0, 201)
    x = np.stack([np.where(t < 1, 0.05 * t, 0.05 + 0.4 * (t - 1)), 0 * t, 0 * t], axis=1)  # slow, then fast
    marks = time_markers(Trajectory(t=t, x=x))
    assert len(marks) == int(round(2.0 / MARKER_INTERVAL_S)) + 1
    gaps = np.linalg.norm(np.diff(marks, axis=0), axis=1)
    assert gaps[:3].max() < gaps[-3:].min() / 4


def test_speed_colours_run_from_blue_to_red_and_segments_pair_points():
    colors = speed_colors(np.array([0.0, 10.0]))
    assert colors[0, 2] > colors[0, 0] and colors[1, 0] > colors[1, 2]
    segs = line_segments(np.arange(12.0).reshape(4, 3))
    assert segs.shape == (3, 2, 3) and np.array_equal(segs[1, 0], segs[0, 1])


def test_trajectory_of_reads_a_plan_document_or_a_bare_trajectory():
    bare = {"t": [0, 1], "x": [[0, 0, 0], [1, 0, 0]]}
    assert trajectory_of({"id": 3, "trajectory": bare}).duration == 1.0
    assert trajectory_of(bare).length == 1.0


def test_drag_targets_outside_the_workspace_are_clamped_above_the_table():
    out = clamp_to_workspace(np.array([5.0, -9.0, -1.0]), table_height=0.1)
    assert out[0] <= 0.9 and out[1] >= -0.8 and out[2] >= 0.1


def test_profiles_and_weight_history_line_up():
    t = np.linspace(0, 1, 11)
    traj = Trajectory(t=t, x=np.stack([t, 0 * t, 0.2 + 0 * t], axis=1))
    height, speed = profile(traj, table_height=0.0, n=5)
    assert np.allclose(height, 0.2) and np.allclose(speed, 1.0)
    assert flatten_weights({"path": {"height": 1, "rbf": [3, 4]}, "velocity": {}}) == {"height": 1.0, "‖rbf‖": 5.0}


def test_camera_sees_start_goal_and_obstacle_from_across_the_table():
    ctx = load_scenario("scenario-1")
    position, look_at = camera_pose(ctx)
    assert position[0] > 1.0 and position[2] > look_at[2]  # in front of the robot, looking down
    view = (look_at - position) / np.linalg.norm(look_at - position)
    for p in (ctx.start, ctx.goal, ctx.obstacle_center):
        d = (p - position) / np.linalg.norm(p - position)
        assert np.degrees(np.arccos(d @ view)) < 45  # inside the browser's horizontal field of view
    # aimed right of the task's middle: the control panel covers the right of the page
    assert look_at[1] > np.mean([ctx.start[1], ctx.goal[1], ctx.obstacle_center[1]])


def _pixel(point, position, look_at, width, height, fov_deg=75.0):
    """Where the browser draws ``point``: viser's camera (75° vertical field of view, z up) over the whole page."""
    forward = (look_at - position) / np.linalg.norm(look_at - position)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    d = np.asarray(point) - position
    t = np.tan(np.radians(fov_deg) / 2)
    return (
        width / 2 + (d @ right) / (d @ forward) / (t * width / height) * width / 2,
        height / 2 - (d @ up) / (d @ forward) / t * height / 2,
    )


@pytest.mark.parametrize("scenario", ["scenario-1", "scenario-2", "scenario-3"])
@pytest.mark.parametrize(("width", "height"), [(1024, 700), (1280, 800)])
def test_the_camera_frames_start_goal_and_the_whole_obstacle_left_of_the_panel(scenario, width, height):
    # the model above puts scenario-1's goal marker at (248, 402) px in a 1280×800 page, as the screenshot shows it
    ctx = load_scenario(scenario)
    position, look_at = camera_pose(ctx)
    panel = 24 * 16  # control_width="large": 24 em
    r = ctx.obstacle_radius
    rim = [ctx.obstacle_center + r * np.array(v) for v in np.vstack([np.eye(3), -np.eye(3)])]
    for point in [ctx.start, ctx.goal, *rim]:
        x, y = _pixel(point, position, look_at, width, height)
        assert 20 < x < width - panel - 20 and 20 < y < height - 20, (point, x, y)


def test_likert_labels_round_trip():
    label = ui_labels.likert_label("The robot accomplished the task well", "5")
    assert label != "The robot accomplished the task well"
    assert ui_labels.likert_statement(label) == "The robot accomplished the task well"


def test_live_loop_is_paced_and_survives_a_failing_tick():
    stamps: list[float] = []
    failed = threading.Event()

    def tick(dt: float) -> None:
        stamps.append(time.perf_counter())
        if len(stamps) == 3:
            failed.set()
            raise RuntimeError("one bad frame")

    loop = LiveLoop(tick, name="test")
    loop.start()
    deadline = time.perf_counter() + 0.5
    while time.perf_counter() < deadline:
        loop.wake()  # a flood of wake-ups must not push faster than the pacing allows
        time.sleep(0.002)
    loop.stop()
    assert failed.is_set() and len(stamps) > 5  # it kept ticking after the exception
    # never faster than the pacing over the flood (a busy machine may delay single ticks, never hasten them)
    assert (len(stamps) - 1) / (stamps[-1] - stamps[0]) <= 1.05 / MIN_PERIOD_S


def test_serve_defaults_to_the_users_data_folder_and_refuses_bad_arguments(monkeypatch, tmp_path, capsys):
    from app.cli.main import main
    from app.web.defaults import default_db_path

    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path))
    assert default_db_path() == tmp_path / "prefteach" / "study.sqlite"
    for argv, field in (
        (["--port", "70000"], "--port"),
        (["--scenario", "scenario-9"], "scenario"),
        (["--experimenter-token", "short"], "--experimenter-token"),
    ):
        with pytest.raises(SystemExit) as stop:
            main(["serve", "--db", str(tmp_path / "s.sqlite"), *argv])
        assert stop.value.code == 2 and field in capsys.readouterr().err
    not_a_db = tmp_path / "notes.txt"
    not_a_db.write_text("hello, not SQLite\n" * 100)
    with pytest.raises(SystemExit) as stop:
        main(["serve", "--port", "0", "--db", str(not_a_db)])
    assert stop.value.code == 2 and "notes.txt" in capsys.readouterr().err


def test_the_server_names_a_bad_port_before_opening_anything(tmp_path):
    from app.web.server import TeachingServer

    with pytest.raises(ValueError, match="port"):
        TeachingServer(tmp_path / "s.sqlite", port=-5)


def test_a_moved_scene_is_renamed_and_an_impossible_one_refused():
    from app.web.scene.editing import moved
    from planner import InvalidContextError

    ctx = load_scenario("scenario-1")
    once = moved(ctx, "obstacle", ctx.obstacle_center + [0.0, 0.05, 0.0])
    twice = moved(once, "goal", ctx.goal + [0.0, 0.0, 0.05])
    assert once.name == twice.name == "scenario-1-edited"  # exported data never claims the study scene
    assert np.allclose(twice.obstacle_center, ctx.obstacle_center + [0.0, 0.05, 0.0])
    with pytest.raises(InvalidContextError, match="start"):
        moved(ctx, "start", ctx.obstacle_center)  # into the obstacle


def test_side_by_side_runs_every_job_at_once_and_waits_for_all():
    from app.client.side_by_side import side_by_side

    barrier, done = threading.Barrier(4, timeout=10), []
    elapsed = side_by_side(4, lambda i: (barrier.wait(), done.append(i)), "t")  # passes only if all 4 run together
    assert sorted(done) == [0, 1, 2, 3] and elapsed >= 0


def test_drag_targets_are_pulled_into_the_arms_gripper_down_reach_and_reachable_ones_kept():
    from app.web.arms import WORKSPACE_HIGH, WORKSPACE_LOW
    from planner import GRIPPER_DOWN_REACH, scenario_names

    wild = np.random.default_rng(0).uniform([-3.0, -3.0, -1.0], [3.0, 3.0, 2.0], size=(300, 3))
    out = np.array([clamp_to_workspace(p, table_height=0.0) for p in wild])
    # beyond reach the arm stretches into its singular pose and can collapse (seen: onto the table edge)
    assert GRIPPER_DOWN_REACH.contains(out).all()
    assert np.all(out >= WORKSPACE_LOW + [0, 0, 0.01] - 1e-12) and np.all(out <= WORKSPACE_HIGH + 1e-12)
    for name in scenario_names():  # what a participant must reach is never moved
        ctx = load_scenario(name)
        for point in (ctx.start, ctx.goal):
            assert np.allclose(clamp_to_workspace(point, ctx.table_height, ctx.robot_base), point)
