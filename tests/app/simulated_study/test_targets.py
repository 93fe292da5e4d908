"""The study's 'only ours keeps velocity' target is judged over every comparison demonstration."""

from __future__ import annotations

from app.simulated_study.report import BASELINE_VELOCITY_SHARE, targets


def _row(kept_per_repeat: list[int], scenes: int = 9) -> dict:
    repeats = {k: {"min": scenes, "per_repeat": [scenes] * len(kept_per_repeat)} for k in ("side_kept",)}
    repeats["velocity_kept"] = {"min": min(kept_per_repeat), "per_repeat": kept_per_repeat}
    return {
        "velocity_kept": kept_per_repeat[0],
        "side_kept": scenes,
        "scenes": scenes,
        "repeats": {**repeats, "scenes": scenes, "repeats": len(kept_per_repeat)},
    }


def _result(ours: list[int], dmp: list[int]) -> dict:
    exp2 = {"scenario-1": {"optimized": {"mean": 0.05}, "dummy1": {"mean": 0.2}, "dummy2": {"mean": 0.3}}}
    return {"experiment2": exp2, "comparison": {"ours": _row(ours), "dmp": _row(dmp)}}


def test_a_baseline_keeping_velocity_in_a_few_runs_does_not_fail_the_target():
    assert BASELINE_VELOCITY_SHARE == 0.10
    assert targets(_result([9] * 5, [1, 0, 0, 0, 0]))["only_ours_keeps_velocity"]  # 1 of 45 runs: 2 %


def test_a_baseline_above_a_tenth_of_its_runs_or_ours_missing_one_fails_it():
    assert not targets(_result([9] * 5, [3, 2, 0, 0, 0]))["only_ours_keeps_velocity"]  # 5 of 45: 11 %
    assert not targets(_result([9, 9, 8, 9, 9], [0] * 5))["only_ours_keeps_velocity"]  # ours missed one run
