import math

import numpy as np
import pytest

from planner import Context, InvalidContextError, InvalidTrajectoryError, Trajectory, load_scenario, scenario_names

GOOD = {
    "start": [0.45, 0.5, 0.1],
    "goal": [0.45, -0.56, 0.32],
    "obstacle": {"center": [0.5, -0.02, 0.12], "radius": 0.12},
    "table_height": 0.0,
    "robot_base": [0, 0, 0],
}


def test_round_trip_and_distance():
    ctx = Context.from_dict(GOOD)
    assert Context.from_dict(ctx.to_dict()).to_dict() == ctx.to_dict()
    assert ctx.start_goal_distance == pytest.approx(math.dist(GOOD["start"], GOOD["goal"]))


def test_scenarios_match_paper_distances():
    assert scenario_names() == ["scenario-1", "scenario-2", "scenario-3"]
    dists = [load_scenario(n).start_goal_distance for n in scenario_names()]
    assert dists == pytest.approx([1.08, 0.74, 0.88], abs=0.01)


@pytest.mark.parametrize(
    "change, field",
    [
        ({"goal": [0.45, 0.5, 0.1]}, "goal"),
        ({"start": [0.5, -0.02, 0.15]}, "start"),
        ({"goal": [0.4, -0.3, -0.05]}, "goal"),
        ({"start": [float("nan"), 0, 0.1]}, "start"),
        ({"start": [0.1, 0.2]}, "start"),
        ({"obstacle": {"center": [0.5, 0, 0.1], "radius": -1}}, "obstacle.radius"),
        ({"obstacle": {"center": [0.5, 0, 0.1]}}, "obstacle.radius"),
        ({"colour": "red"}, "colour"),
        ({"table_height": "low"}, "table_height"),
    ],
)
def test_bad_context_names_the_field(change, field):
    with pytest.raises(InvalidContextError) as info:
        Context.from_dict({**GOOD, **change})
    assert info.value.field == field


def test_unknown_scenario():
    with pytest.raises(InvalidContextError, match="unknown scenario"):
        load_scenario("scenario-9")


def test_trajectory_validation():
    traj = Trajectory.from_dict({"t": [0, 1, 2], "x": [[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0]]})
    assert traj.duration == 2.0 and traj.length == pytest.approx(0.2)
    with pytest.raises(InvalidTrajectoryError, match="strictly increasing") as info:
        Trajectory.from_dict({"t": [0, 1, 1], "x": [[0, 0, 0]] * 3})
    assert info.value.field == "t"
    with pytest.raises(InvalidTrajectoryError) as info:
        Trajectory.from_dict({"t": [0, 1], "x": [[0, 0, 0], [0, np.inf, 0]]})
    assert info.value.field == "x"
