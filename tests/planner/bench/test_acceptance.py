"""Acceptance targets: learn in scenario 1 from one (mean) demonstration, plan in all three scenarios.

In every scenario the plan must keep the person's side of the obstacle, stay within a normalised
distance error of ``TARGET_DISTANCE_ERROR`` of their path, pass the obstacle within
``TARGET_HEIGHT_ERROR_M`` of their height and ``TARGET_CLEARANCE_ERROR_M`` of their clearance, and
show a clear speed preference (near < 0.7 × far, or > 1.4 × far) in its near/far speed ratio.
Ground truth in each scenario = mean of four noisy demonstrations of the same synthetic person
(planner.synthetic.demonstrators: five-via-point splines, not the planner's model). Both feature sets are
run; the targets are asserted for the default ("rbf") set, and the paper's set is reported and
checked to keep the side, with the default set at least as good on height.
"""

import numpy as np
import pytest

from planner import Weights, learn, load_scenario, metrics, plan
from planner.bench.benchmarks import TARGET_CLEARANCE_ERROR_M, TARGET_DISTANCE_ERROR, TARGET_HEIGHT_ERROR_M
from planner.synthetic.demonstrators import PRESETS, mean_demonstration

SCENARIOS = [load_scenario(f"scenario-{i}") for i in (1, 2, 3)]


def _outcome(name, feature_set, seed=0):
    person = PRESETS[name]
    rng = np.random.default_rng(seed)
    truths = [mean_demonstration(person.ground_truth(ctx, 4, rng)) for ctx in SCENARIOS]
    w = learn(SCENARIOS[0], truths[0], Weights(feature_set))
    rows = []
    for ctx, gt in zip(SCENARIOS, truths, strict=True):
        tr = plan(ctx, w).trajectory
        got, want = metrics.closest_approach(ctx, tr), metrics.closest_approach(ctx, gt)
        rows.append(
            {
                "scenario": ctx.name,
                "side": metrics.obstacle_side(ctx, tr),
                "error": metrics.distance_error(ctx, tr, gt),
                "dh": got["height"] - want["height"],
                "dq": got["clearance"] - want["clearance"],
                "ratio": metrics.speed_ratio(ctx, tr),
            }
        )
    return person, rows


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_preferences_carry_over_to_new_scenarios(name):
    person, rows = _outcome(name, "rbf")
    for row in rows:
        assert row["side"] == person.side, row
        assert row["error"] <= TARGET_DISTANCE_ERROR, row
        assert abs(row["dh"]) <= TARGET_HEIGHT_ERROR_M, row
        assert abs(row["dq"]) <= TARGET_CLEARANCE_ERROR_M, row
        if person.speed_near < 0.7 * person.speed_far:
            assert row["ratio"] is not None and row["ratio"] < 1, row
        if person.speed_near > 1.4 * person.speed_far:
            assert row["ratio"] is not None and row["ratio"] > 1, row


def test_speed_preferences_separate_slow_and_fast_near():
    _, slow = _outcome("slow-near", "rbf", seed=4)
    _, fast = _outcome("fast-near", "rbf", seed=4)
    assert all(r["ratio"] < 0.8 for r in slow) and all(r["ratio"] > 1.25 for r in fast)


def test_paper_features_keep_the_side_but_lose_height_where_the_default_holds_it():
    worst = {}
    for feature_set in ("paper", "rbf"):
        errs = []
        for name in ("far-high", "close-high-wide", "slow-near"):
            person, rows = _outcome(name, feature_set)
            assert all(r["side"] == person.side for r in rows)
            errs += [abs(r["dh"]) for r in rows]
        worst[feature_set] = max(errs)
    print("worst closest-approach height error:", worst)
    assert worst["rbf"] <= TARGET_HEIGHT_ERROR_M < worst["paper"]


@pytest.mark.parametrize("name", ["far-low-near", "fast-near"])
def test_repeated_corrections_keep_the_side_everywhere(name):
    # corrections in rotating scenes must not wash the side out (they did with the paper's
    # whole-path side feature alone: scenario 3's far side needs a long detour)
    person = PRESETS[name]
    rng = np.random.default_rng(10)
    w = Weights()
    for i in range(5):
        ctx = SCENARIOS[i % 3]
        w = learn(ctx, person.demonstrate(ctx, rng), w)
        assert all(metrics.obstacle_side(c, plan(c, w).trajectory) == person.side for c in SCENARIOS), i
