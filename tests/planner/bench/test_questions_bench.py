"""The questions bench's verdicts (the figures themselves come from `prefteach bench`)."""

from planner.bench.questions import _summary


def _row(flaw, none, ig, rnd, side_kept, dh):
    errors = {"projected": none, "none": none, "information_gain@10": ig, "random@10": rnd}
    return {
        "flaw": flaw,
        "errors": {k: {"study": v, "new": v, "all": v} for k, v in errors.items()},
        "repair": {"information_gain@10": {"side_kept": side_kept, "height_error_m": dh, "asked": 10}},
    }


def test_each_target_says_pass_or_fail_with_its_figure():
    rows = [_row(None, 0.1, 0.05, 0.08, True, 0.0), _row("low", 0.2, 0.06, 0.07, True, -0.05)]
    out = _summary(rows, [0.3, 0.5, float("nan"), 1.4], (10,))
    assert out["targets"][0].startswith("PASS questions: after 10, information gain < random < no questions")
    assert out["targets"][1].startswith("FAIL") and out["targets"][1].endswith("0 of 1")  # 5 cm low: not repaired
    assert out["targets"][2].startswith("FAIL questions: latency p90 <= 1 s")
    assert out["repaired"] == "0/1"
