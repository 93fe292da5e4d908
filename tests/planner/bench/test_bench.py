"""The planner bench's planning figures and its target lines (``prefteach bench``)."""

from planner.bench.benchmarks import REPEATS, _planning, _verdicts
from planner.bench.cases import study_cases


def test_planning_reports_percentiles_cpu_and_load_and_each_target_says_pass_or_fail():
    cases = study_cases(presets=[])[:2]  # the untrained weights in two study scenarios
    out = _planning(cases)
    assert out["cases"] == 2 and out["repeats"] == REPEATS and len(out["values"]) == 2
    assert 0 < out["cpu_p50_ms"] <= out["cpu_p99_ms"]
    assert out["p50_ms"] <= out["p90_ms"] <= out["p99_ms"] <= out["max_ms"]
    assert len(out["load_average_1min"]) == 2
    met = {"plan p50 <= 30 ms": True, "plan p90 <= 60 ms": False, "optimality": False, "corrections": True}
    corrections = {"side_flips": {"a": 0, "b": 1}, "max_error_rise": {"a": 0.01, "b": 0.03}}
    lines = _verdicts(out, {"misses": 2, "worst_shortfall": 0.012}, corrections, met)
    assert [line.split()[0] for line in lines] == ["PASS", "FAIL", "FAIL", "PASS"]
    assert lines[0].startswith("PASS plan p50 <= 30 ms: ") and "load" in lines[0]
    assert "2 misses, worst shortfall 1.20 %" in lines[2] and "1 side flips, largest error rise 0.030" in lines[3]
