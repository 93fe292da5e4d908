"""Plan execution: tracking quality on the study's default plans, the JSON contract, bad plans."""

from __future__ import annotations

import json
import time

import numpy as np
import pytest

from app.cli.main import main
from planner import Weights, load_scenario, plan, scenario_names
from robot import PandaSim, execute_plan
from robot.exceptions import InvalidRobotInputError, UnreachableTargetError, WorkspaceError
from tests.robot.helpers import min_jerk

CONTRACT_KEYS = {
    "rms_error_m",
    "max_error_m",
    "final_error_m",
    "realtime_factor",
    "max_torque_ratio",
    "joint_limit_violations",
    "contacts",
    "executed",
}


# The planner keeps its tool envelope (planner.model.tool.TOOL: hand, fingers, wrist, held object) off
# the obstacle and the table, not just the TCP point: scenario-2's plan once passed 4 cm from the
# sphere with the TCP 2 cm above the table, and the hand dug 4 cm into the sphere's bulge.
@pytest.mark.parametrize("name", scenario_names())
def test_default_plans_track_within_millimetres_without_obstacle_contact(name):
    ctx = load_scenario(name)
    traj = plan(ctx, Weights()).trajectory
    result = execute_plan(ctx, traj)
    assert result.rms_error_m <= 0.005
    assert result.max_error_m <= 0.015
    assert result.final_error_m <= 0.002
    assert result.joint_limit_violations == 0
    assert result.max_torque_ratio <= 1.0
    assert [c for c in result.contacts if c.kind in ("obstacle", "table")] == []
    assert result.to_dict()["min_gripper_clearance_m"] > 0
    assert result.executed.t[-1] == pytest.approx(traj.duration + 0.5, abs=0.02)
    assert np.linalg.norm(result.executed.x[-1] - ctx.goal) < 2e-3


def test_result_dictionary_keeps_the_contract(scenario1):
    traj = min_jerk(scenario1.start, scenario1.goal, 4.0, lift=0.25)
    doc = json.loads(json.dumps(execute_plan(scenario1, traj, settle_s=0.2).to_dict()))
    assert CONTRACT_KEYS <= set(doc)
    assert isinstance(doc["joint_limit_violations"], int) and doc["realtime_factor"] > 0
    assert doc["rms_error_m"] < 0.005 and doc["max_error_m"] >= doc["rms_error_m"]
    assert len(doc["executed"]["t"]) == len(doc["executed"]["x"]) == 421  # 0 … 4.2 s at 100 Hz
    assert (
        doc["executed"]["t"][0] == 0.0 and np.linalg.norm(np.subtract(doc["executed"]["x"][0], scenario1.start)) < 1e-3
    )
    assert np.allclose(np.diff(doc["executed"]["t"]), 0.01)


def test_a_plan_through_the_obstacle_reports_the_contact(scenario1):
    c = scenario1.obstacle_center
    r = scenario1.obstacle_radius
    traj = min_jerk(c + [-r - 0.05, 0.25, 0.0], c + [-r - 0.05, -0.25, 0.0], 3.0)
    bump = scenario1.replace(obstacle_center=c + [-0.06, 0.0, 0.0])  # move it into the path
    doc = execute_plan(bump, traj, settle_s=0.0).to_dict()
    hits = [e for e in doc["contacts"] if e["with"] == "obstacle"]
    assert len(hits) >= 1 and hits[0]["depth_m"] > 0 and 0.5 < hits[0]["t"] < 2.5
    assert "panda_hand" in hits[0]["links"]  # the report names the link that hit: the hand, in front
    assert doc["max_error_m"] > 0.01  # pushed off its path by the obstacle
    assert doc["min_gripper_clearance_m"] < 0


def test_paced_execution_keeps_to_the_wall_clock_and_calls_back(scenario1):
    traj = min_jerk(scenario1.start, scenario1.start + [0.0, -0.05, 0.03], 0.4)
    frames = []
    wall = time.perf_counter()
    execute_plan(scenario1, traj, settle_s=0.0, pace=1.0, frame_hz=20, on_frame=lambda s: frames.append(s.time))
    assert time.perf_counter() - wall >= 0.4
    assert len(frames) == 8 and frames[-1] == pytest.approx(0.4)


def _plan_below_table(ctx):
    return min_jerk(ctx.start, ctx.start + [0.1, 0.0, -0.12], 2.0)


@pytest.mark.parametrize(
    "make, error, text",
    [
        (_plan_below_table, WorkspaceError, "below the table"),
        (
            lambda c: min_jerk(c.start, [1.2, 0.0, 0.2], 4.0),
            UnreachableTargetError,
            "out of the Panda's gripper-down reach",
        ),
        (lambda c: min_jerk(c.start, c.goal, 0.3), WorkspaceError, "m/s"),
        (lambda c: min_jerk(c.start, c.goal, 1000.0, samples=400), WorkspaceError, "are the times in seconds"),
    ],
)
def test_bad_plans_are_refused_and_leave_the_simulator_as_it_was(scenario1, make, error, text):
    sim = PandaSim(scenario1)
    sim.step(0.2)
    before, t = sim.tcp_position, sim.time
    with pytest.raises(error, match=text):
        sim.check_trajectory(make(scenario1))  # what the app can ask before offering "execute"
    with pytest.raises(error, match=text):
        sim.start_execution(make(scenario1))
    assert sim.mode == "hold" and sim.time == t
    assert np.allclose(sim.tcp_position, before)
    sim.step(0.1)  # still runs


def test_execute_refuses_non_trajectories_and_bad_pacing(scenario1):
    traj = min_jerk(scenario1.start, scenario1.goal, 4.0, lift=0.25)
    with pytest.raises(InvalidRobotInputError, match="trajectory"):
        PandaSim(scenario1).start_execution({"t": [0, 1]})
    with pytest.raises(InvalidRobotInputError, match="pace"):
        execute_plan(scenario1, traj, pace=float("nan"))


def test_cli_runs_a_bare_trajectory_and_a_plan_document(tmp_path, capsys, scenario1):
    traj = min_jerk(scenario1.start, scenario1.goal, 4.0, lift=0.25)
    bare = tmp_path / "bare.json"
    bare.write_text(json.dumps(traj.to_dict()))
    wrapped = tmp_path / "plan.json"
    wrapped.write_text(json.dumps({"trajectory": traj.to_dict(), "waypoints": []}))
    for path in (bare, wrapped):
        assert main(["execute", "--context", "scenario-1", "--plan", str(path), "--json"]) == 0
        doc = json.loads(capsys.readouterr().out)
        assert CONTRACT_KEYS <= set(doc) and doc["rms_error_m"] < 0.005


def test_cli_reports_bad_plans_in_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"t": [0, 1, 2], "x": [[0.4, 0.5, 0.1], [0.5, 0.0, -0.5], [0.45, -0.5, 0.3]]}))
    with pytest.raises(SystemExit) as exit_info:
        main(["execute", "--context", "scenario-1", "--plan", str(bad)])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert "below the table" in err and "Traceback" not in err and err.count("\n") == 1


def test_stepping_past_the_end_does_not_change_the_result(scenario1):
    sim = PandaSim(scenario1)
    sim.start_execution(min_jerk(scenario1.start, scenario1.start + [0.1, -0.1, 0.05], 1.0), settle_s=0.2)
    while not sim.execution_finished:
        sim.step(0.25)  # overshoots the 1.2 s end by 50 ms
    first = sim.execution_result().to_dict()
    sim.step(1.0)
    again = sim.execution_result().to_dict()
    for key in ("rms_error_m", "max_error_m", "final_error_m", "max_torque_ratio", "executed", "duration_s"):
        assert first[key] == again[key], key
    assert first["duration_s"] == pytest.approx(1.2) and first["executed"]["t"][-1] <= 1.2
