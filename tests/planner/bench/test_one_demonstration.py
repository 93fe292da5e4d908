"""One demonstration: what the default learner takes from a single demonstration in scenario 1.

The weights after the first correction of planner.bench.corrections (one fresh demonstration of each
synthetic person, untrained weights before it), planned in all three study scenarios and compared
with that scenario's ground truth (the mean of four more demonstrations). Where the robot passes the
obstacle (planner.reward.metrics.closest_approach): within 4 cm of the person's height and clearance in the
training scene, 6 cm and 5 cm in new scenes, on the person's side everywhere (both sides are
feasible in every study scenario); the distance error per scenario, as a mean over the people, ≤ 0.10.
"""

import numpy as np
import pytest

from planner import load_scenario, scenario_names
from planner.bench.corrections import TRAINING_SCENARIO
from planner.synthetic.demonstrators import PEOPLE

TRAINING_M = 0.04  # height and clearance, training scene
NEW_HEIGHT_M = 0.06
NEW_CLEARANCE_M = 0.05
MEAN_ERROR = 0.10

CASES = [(name, scenario) for name in sorted(PEOPLE) for scenario in scenario_names()]


@pytest.mark.parametrize("name, scenario", CASES)
def test_one_demonstration_places_the_pass(projected_corrections, name, scenario):
    row = projected_corrections[name]["one_demonstration"][scenario]
    height, clearance = (TRAINING_M, TRAINING_M) if scenario == TRAINING_SCENARIO else (NEW_HEIGHT_M, NEW_CLEARANCE_M)
    assert row["side"] == PEOPLE[name].side, row
    assert abs(row["height_error_m"]) <= height, row
    assert abs(row["clearance_error_m"]) <= clearance, row


@pytest.mark.parametrize("scenario", scenario_names())
def test_one_demonstration_keeps_the_path_close_on_average(projected_corrections, scenario):
    errors = [run["one_demonstration"][scenario]["distance_error"] for run in projected_corrections.values()]
    assert np.mean(errors) <= MEAN_ERROR, errors


def test_the_scenarios_are_the_studys():
    assert [load_scenario(s).name for s in scenario_names()] == ["scenario-1", "scenario-2", "scenario-3"]
