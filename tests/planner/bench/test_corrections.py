"""Repeated corrections: once learned, a preference is not lost (planner.bench.corrections, projected learner).

Every synthetic person (planner.synthetic.demonstrators.PEOPLE: tighter than the hand allows, or at the edge
of the reach, moving by minimum-jerk strokes) gives ten successive fresh demonstrations in scenario
1; the robot learns from each and plans. Once the plan passes on the person's side it never passes
on the other again; the distance error never rises more than TARGET_ERROR_RISE above the lowest so
far; afterwards, the plans in the other study scenarios keep the side within TARGET_TRANSFER_ERROR.
(The paper's rule on the same demonstrations: test_corrections_paper.py.)
"""

import pytest

from planner.bench.corrections import N_CORRECTIONS, TARGET_ERROR_RISE, TARGET_TRANSFER_ERROR
from planner.synthetic.demonstrators import PEOPLE


@pytest.fixture()
def projected(projected_corrections):
    return projected_corrections


@pytest.mark.parametrize("name", sorted(PEOPLE))
def test_a_kept_side_is_never_lost_again(projected, name):
    kept = [step["side_kept"] for step in projected[name]["steps"]]
    assert len(kept) == N_CORRECTIONS and any(kept)
    first = kept.index(True)
    assert all(kept[first:]), kept
    assert projected[name]["side_flips"] == 0


@pytest.mark.parametrize("name", sorted(PEOPLE))
def test_the_error_never_rises_above_the_best_so_far(projected, name):
    errors = [step["distance_error"] for step in projected[name]["steps"]]
    best = errors[0]
    for error in errors:
        best = min(best, error)
        assert error <= best + TARGET_ERROR_RISE, errors
    assert projected[name]["max_error_rise"] <= TARGET_ERROR_RISE


@pytest.mark.parametrize("name", sorted(PEOPLE))
def test_after_the_corrections_new_scenes_keep_the_side_and_the_path(projected, name):
    for scenario, row in projected[name]["transfer"].items():
        assert row["side"] == PEOPLE[name].side, (scenario, row)
        assert row["distance_error"] <= TARGET_TRANSFER_ERROR, (scenario, row)
    assert projected[name]["ok"]


def test_the_weights_stop_growing(projected):
    for name, run in projected.items():
        norms = [step["weight_norm"] for step in run["steps"]]
        assert norms[-1] <= 1.5 * norms[1], (name, norms)  # bounded: no growth with each correction
