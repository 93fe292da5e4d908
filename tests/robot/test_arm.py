"""The one Arm interface: both backends offer it, the simulator's stop() behaves as a real arm's, specs parse."""

from __future__ import annotations

import json
import threading

import numpy as np
import pytest

from planner import Trajectory
from robot import Arm, SimArm, open_arm, parse_robot
from robot.controller import ImpedanceGains
from robot.exceptions import RobotSpecError, StopRequestedError
from robot.franka import FrankaArm
from robot.franka.impedance import mode_impedance
from tests.robot.helpers import min_jerk

ARM_MEMBERS = [name for name in dir(Arm) if not name.startswith("_")]


def test_both_backends_offer_every_member_of_the_interface(scenario1):
    assert isinstance(SimArm(scenario1), Arm)
    missing = [name for name in ARM_MEMBERS if not hasattr(FrankaArm, name)]
    assert missing == []


@pytest.mark.parametrize("spec", ["", "sim:1", "franka", "franka:", "franka: 10.0.0.2", "panda:10.0.0.2"])
def test_bad_robot_specs_name_the_known_forms(spec):
    with pytest.raises(RobotSpecError, match="franka:HOST"):
        parse_robot(spec)


def test_stop_from_another_thread_ends_a_paced_simulated_execution_in_a_hold(scenario1):
    arm = SimArm(scenario1, pace=1.0)
    traj = min_jerk(scenario1.start, scenario1.start + [0.0, -0.3, 0.1], 3.0)
    threading.Timer(0.5, arm.stop).start()
    with pytest.raises(StopRequestedError) as caught:
        arm.execute(scenario1, traj)
    assert arm.mode == "hold" and caught.value.tcp is not None
    held = arm.current_tcp()
    arm.advance(0.5)
    assert np.linalg.norm(arm.current_tcp() - held) < 0.005
    result = arm.execute(scenario1, Trajectory(t=[0, 0.5], x=[held, held + [0, -0.02, 0]]))  # usable again
    assert result.to_dict()["robot"] == "sim"


def test_the_simulators_report_names_it_and_keeps_its_numbers(scenario1):
    doc = json.loads(
        json.dumps(
            open_arm("sim", scenario1)
            .execute(scenario1, min_jerk(scenario1.start, scenario1.start + [0.0, -0.1, 0.0], 1.0))
            .to_dict()
        )
    )
    assert doc["robot"] == "sim" and doc["realtime_factor"] > 0 and doc["contacts"] == []


@pytest.mark.parametrize("mode", ["hold", "kinesthetic", "velocity"])
@pytest.mark.parametrize("hand", [False, True])
def test_each_modes_impedance_is_symmetric_positive_semidefinite(mode, hand):
    u = np.array([0.3, -0.8, 0.52])
    k, d = mode_impedance(mode, ImpedanceGains(), direction=u / np.linalg.norm(u), hand=hand)
    for m in (k, d):
        assert np.array_equal(m, m.T) and np.linalg.eigvalsh(m).min() >= 0.0
