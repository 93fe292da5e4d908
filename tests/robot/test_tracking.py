"""Execution statistics: joint-limit ticks, RMS over the plan only, contact episodes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robot.contacts import EPISODE_GAP_S, ContactEvent
from robot.reference import TrajectoryReference
from robot.tracking import ExecutionTracker
from tests.robot.helpers import min_jerk


def _tracker(duration: float = 1.0) -> ExecutionTracker:
    ref = TrajectoryReference(min_jerk([0.4, 0.0, 0.2], [0.5, 0.0, 0.2], duration), 0.001)
    return ExecutionTracker(ref, start_time=0.0, settle_s=0.5, joint_low=-np.ones(7), joint_high=np.ones(7))


def test_joint_limit_ticks_are_counted_only_past_a_limit():
    tr = _tracker()
    inside, past = np.zeros(7), np.array([0, 0, 0, 1.01, 0, 0, 0])
    tr.tick(0.001, 0.0, 0.2, inside, limits_active=True)
    tr.tick(0.002, 0.0, 0.2, past, limits_active=True)
    tr.tick(0.003, 0.0, 0.2, past, limits_active=True)
    assert tr.joint_limit_violations == 2


def test_rms_and_max_cover_the_plan_but_not_the_settle_time():
    tr = _tracker(duration=1.0)
    for k in range(1, 1001):
        tr.tick(k * 0.001, 0.003, 0.5, np.zeros(7), False)
    tr.tick(1.2, 0.05, 1.3, np.zeros(7), False)  # settling: counts for torque and final error only
    assert tr.rms_error == pytest.approx(0.003) and tr.max_error == pytest.approx(0.003)
    assert tr.max_torque_ratio == pytest.approx(1.3) and tr.final_error == pytest.approx(0.05)
    result = tr.result(
        now=1.5, wall_s=0.1, contacts=[ContactEvent("table", 0.3, 0.002)], executed=_tracker().ref.trajectory
    )
    doc = result.to_dict()
    assert doc["realtime_factor"] == pytest.approx(15.0)
    assert doc["contacts"] == [{"with": "table", "t": 0.3, "depth_m": 0.002, "links": []}]
    assert math.isfinite(doc["final_error_m"])


def test_contact_episodes_merge_short_gaps(scenario1):
    from robot import PandaSim
    from robot.contacts import ContactMonitor

    sim = PandaSim(scenario1)
    sim.set_context(scenario1.replace(obstacle_center=scenario1.start + [0.0, 0.0, 0.16]))
    monitor = ContactMonitor(sim.scene)
    monitor.update(sim.data, 0.10)
    monitor.update(sim.data, 0.10 + EPISODE_GAP_S / 2)  # bouncing contact: same episode
    monitor.update(sim.data, 0.50)  # after a long gap: a new one
    assert [(e.kind, e.t) for e in monitor.events] == [("obstacle", 0.10), ("obstacle", 0.50)]
    assert all(e.depth_m > 0.01 for e in monitor.events)
