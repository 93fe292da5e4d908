"""The corrections benchmark's other learner: the paper's rule reproduces the reported losses.

``run_corrections(quick=True)`` is what ``prefteach bench`` runs; here with the paper's learner only
(the projected one is asserted on every person in test_corrections.py, on the same demonstrations:
a person's demonstrations are seeded by their name).
"""

import json

import pytest

from planner.bench.corrections import QUICK_PEOPLE, run_corrections


@pytest.fixture(scope="module")
def paper():
    return run_corrections(quick=True, learners=("paper",))


def test_the_benchmark_is_json_ready_and_names_what_it_ran(paper):
    assert json.loads(json.dumps(paper)) == paper
    assert paper["people"] == list(QUICK_PEOPLE) and list(paper["runs"]) == ["paper"]
    assert set(paper["summary"]["paper"]) >= {"ok", "side_flips", "max_error_rise", "one_demonstration_worst_m"}


def test_the_papers_rule_loses_a_learned_side_and_its_weights_keep_growing(paper):
    runs = paper["runs"]["paper"]
    assert any(run["side_flips"] >= 1 for run in runs.values())  # kept, then lost: the reported failure
    assert not paper["summary"]["paper"]["ok"]
    for run in runs.values():
        norms = [step["weight_norm"] for step in run["steps"]]
        assert norms[-1] > 2 * norms[1]


def test_an_unknown_learner_is_refused_before_anything_runs():
    from planner import InvalidInputError

    with pytest.raises(InvalidInputError, match="learner"):
        run_corrections(quick=True, learners=("stable",))
