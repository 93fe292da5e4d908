import json

import matplotlib.image as mpimg
import numpy as np
import pytest

from app.cli.main import main
from app.simulated_study import comparison
from app.simulated_study.comparison import demonstration, demonstrator, run_method
from app.simulated_study.exceptions import StudyConfigError
from app.simulated_study.experiment2 import run_experiment2
from app.simulated_study.participants import make_participants
from app.simulated_study.scenes import (
    MIN_SHIFT,
    SHIFT_BINS,
    is_admissible,
    new_scenes,
    phase_shift,
    random_scenes,
    same_phase_scenes,
    training_scene,
)
from planner import Weights, plan
from planner.reward.metrics import obstacle_side


def _strip_timings(doc):
    if isinstance(doc, dict):
        return {k: _strip_timings(v) for k, v in doc.items() if not k.endswith("_s")}
    if isinstance(doc, list):
        return [_strip_timings(v) for v in doc]
    return doc


def test_participants_differ_and_alternate_training_scenarios():
    people = make_participants(6, seed=3)
    assert [p.training_scenario for p in people[:2]] == ["scenario-1", "scenario-3"]
    assert len({round(p.predefined.height_m, 4) for p in people}) == 6
    assert all(p.predefined.side == "close" for p in people)
    assert make_participants(6, seed=3) == people and make_participants(6, seed=4) != people


@pytest.mark.parametrize("n, seed, field", [(1, 0, "participants"), (4, -1, "seed"), (True, 0, "participants")])
def test_bad_settings_name_the_field(n, seed, field):
    with pytest.raises(StudyConfigError, match=field):
        make_participants(n, seed)


@pytest.mark.parametrize(
    "flag, value", [("--participants", "1"), ("--repeats", "0"), ("--processes", "0"), ("--random-scenes", "0")]
)
def test_cli_refuses_bad_settings_with_one_line(capsys, flag, value, tmp_path):
    out = tmp_path / "never-written"
    with pytest.raises(SystemExit) as exc:
        main(["study", "--out", str(out), flag, value])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert flag[2:] in err and "Traceback" not in err and not out.exists()


def test_an_unusable_out_folder_is_refused_before_the_run(tmp_path, capsys):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    with pytest.raises(SystemExit) as exc:
        main(["study", "--out", str(blocker / "report"), "--participants", "2"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "out:" in err and "study: 1/" not in err


@pytest.mark.slow  # runs experiment 2 twice
def test_experiment2_is_reproducible_and_the_optimised_path_beats_the_dummies():
    person = make_participants(2, seed=5)[1]
    first, again = run_experiment2(person), run_experiment2(person)
    assert first == again
    for name, row in first["scenarios"].items():
        assert row["optimized"]["distance_error"] < min(
            row["dummy1"]["distance_error"], row["dummy2"]["distance_error"]
        ), name


def test_comparison_scenes_need_the_demonstration_to_teach_the_side():
    # the untrained robot passes the training obstacle on the far side: the close-side demo carries information
    train = training_scene()
    assert obstacle_side(train, plan(train, Weights()).trajectory) == "far"
    assert obstacle_side(train, demonstration(0)) == "close"
    names = [c.name for c in new_scenes()]
    assert sorted(n.split("-")[0] for n in names) == ["goal"] * 3 + ["obstacle"] * 3 + ["start"] * 3


def test_every_comparison_scene_keeps_the_rules_and_the_new_ones_move_the_obstacle_along_the_motion():
    assert all(is_admissible(c) for c in [training_scene(), *new_scenes()])
    assert all(abs(phase_shift(c)) >= MIN_SHIFT for c in new_scenes())
    control = same_phase_scenes()
    assert max(abs(phase_shift(c)) for c in control if not c.name.startswith("same-obstacle")) < 0.1
    sample = random_scenes(np.random.default_rng(4), 40)
    assert all(is_admissible(c) for c in sample) and len({c.name for c in sample}) == 40
    assert [c.to_dict() for c in sample[:5]] == [c.to_dict() for c in random_scenes(np.random.default_rng(4), 5)]
    shifts = np.abs([phase_shift(c) for c in sample])
    assert (shifts < SHIFT_BINS[1]).any() and (shifts >= SHIFT_BINS[2]).any()  # both regimes are sampled


def test_repeats_are_other_people_with_the_same_three_preferences():
    people = [demonstrator(0, r) for r in range(4)]
    assert people[0] == comparison.DEMONSTRATOR and len({p.clearance_m for p in people}) == 4
    assert all(p.side == "close" and p.speed_near < p.speed_far for p in people)
    assert demonstrator(0, 2) == demonstrator(0, 2) != demonstrator(1, 2)


@pytest.mark.slow  # runs the comparison twice
def test_dmp_in_the_comparison_is_reproducible_and_replays_the_demonstrated_slowdown():
    row, again = run_method("dmp", 0, n_random=3), run_method("dmp", 0, n_random=3)
    assert _strip_timings(row) == _strip_timings(again)
    training = row["scene_sets"]["training"]["training"]
    assert training["side_kept"] and training["velocity_kept"]
    assert set(row["scene_sets"]["random"]) == {"random-1", "random-2", "random-3"}
    assert all(r["trajectory"] is None and "phase_shift" in r for r in row["scene_sets"]["random"].values())


@pytest.mark.slow  # runs a whole simulated study
def test_study_command_writes_the_report_and_prints_the_contract(tmp_path, capsys):
    out = tmp_path / "study"
    assert (
        main(
            [
                "study",
                "--out",
                str(out),
                "--participants",
                "2",
                "--seed",
                "1",
                "--repeats",
                "2",
                "--random-scenes",
                "3",
                "--json",
            ]
        )
        == 0
    )
    doc = json.loads(capsys.readouterr().out)
    for scenario in ("scenario-1", "scenario-2", "scenario-3"):
        for kind in ("optimized", "dummy1", "dummy2"):
            cell = doc["experiment2"][scenario][kind]
            assert cell["min"] <= cell["mean"] <= cell["max"]
        assert doc["experiment2"][scenario]["optimized"]["mean"] < doc["experiment2"][scenario]["dummy1"]["mean"]
    for method in ("ours", "dmp", "phi"):
        row = doc["comparison"][method]
        assert row["scenes"] == 9 and 0 <= row["side_kept"] <= 9 and 0 <= row["collisions"] <= 9
    assert doc["comparison"]["ours"]["velocity_kept"] > doc["comparison"]["phi"]["velocity_kept"] == 0
    assert doc["comparison"]["ours"]["side_kept"] == 9
    for method, row in doc["comparison"].items():
        assert row["repeats"]["repeats"] == 2 and len(row["repeats"]["velocity_kept"]["per_repeat"]) == 2
        assert row["repeats"]["velocity_kept"]["per_repeat"][0] == row["velocity_kept"]
        assert sum(b["scenes"] for b in row["random"]["by_shift"].values()) == row["random"]["scenes"] == 2 * 3, method
        assert row["same_phase"]["scenes"] == 9
    report = (out / "report.md").read_text()
    assert "Seed **1**" in report and "--seed 1" in report and "--repeats 2" in report
    for png in (
        "comparison_top_view.png",
        "comparison_same_phase_top_view.png",
        "comparison_velocity_by_shift.png",
        "experiment2_spider.png",
        "experiment1_feedback.png",
        "experiment2_top_view.png",
    ):
        img = mpimg.imread(out / png)[..., :3]
        assert img.shape[0] > 200 and float((img.min(axis=-1) < 0.9).mean()) > 0.01, png
        assert png in report
    assert json.loads((out / "summary.json").read_text())["seed"] == 1
    # the code that made the numbers, in the report and both JSON documents
    from app.provenance import describe, provenance

    assert f"Made by {describe(provenance())}." in report
    for summary in (doc, json.loads((out / "summary.json").read_text())):
        assert {k: summary[k] for k in ("prefteach_version", "git_commit")} == provenance()


def test_a_scene_without_a_plan_is_recorded_and_the_comparison_goes_on(monkeypatch):
    from planner import OptimizationError

    real_plan = comparison.plan

    def plan_or_fail(ctx, weights):
        if ctx.name == "goal-2":
            raise OptimizationError("no collision-free path in this region")
        return real_plan(ctx, weights)

    monkeypatch.setattr(comparison, "plan", plan_or_fail)
    row = comparison.run_method("ours", 0, n_random=2)
    run = {"repeats": {"ours": [row]}}
    failed = row["scene_sets"]["new"]["goal-2"]
    assert "no collision-free path" in failed["failed"] and failed["trajectory"] is None
    summary = comparison.summarise_comparison(run)["ours"]
    assert summary["failed"] == 1 and summary["side_kept"] <= 8 and summary["scenes"] == 9


def test_the_scenes_docstring_example_runs():
    import doctest

    import app.simulated_study.scenes

    result = doctest.testmod(app.simulated_study.scenes)
    assert result.attempted > 0 and result.failed == 0


@pytest.mark.slow  # runs a whole simulated study
def test_the_study_bench_times_a_small_study_with_its_targets():
    from app.bench.simulated_study import QUICK, run_benchmarks
    from app.simulated_study.runner import StudyConfig

    assert (QUICK.participants, QUICK.repeats, QUICK.random_scenes) == (4, 1, 5)
    small = StudyConfig(participants=2, seed=1, repeats=1, random_scenes=2)  # the command test's people
    figures = run_benchmarks(quick=True, config=small)
    assert figures["config"] == {
        "participants": 2,
        "seed": 1,
        "processes": figures["config"]["processes"],
        "repeats": 1,
        "random_scenes": 2,
    }
    assert figures["study_wall_s"] > 0 and figures["report_wall_s"] > 0
    assert (
        figures["targets"]["ours_beats_both_dummies_everywhere"] and figures["targets"]["ours_keeps_side_in_all_scenes"]
    )
