import matplotlib.image as mpimg
import numpy as np
import pytest

from app.simulated_study.figures import STYLES, Panel, feedback_counts, kept_by_shift, spider, top_view
from planner import Trajectory, load_scenario


def _colour_pixels(path, hex_colour, tol=0.12):
    img = mpimg.imread(path)[..., :3]
    rgb = np.array([int(hex_colour[i : i + 2], 16) / 255 for i in (1, 3, 5)])
    return int((np.abs(img - rgb).max(axis=-1) < tol).sum())


def _non_white_fraction(path):
    img = mpimg.imread(path)[..., :3]
    return float((img.min(axis=-1) < 0.9).mean())


def _line(ctx, slow_middle):
    u = np.linspace(0, 1, 80)
    speed = 1.0 - 0.7 * slow_middle * np.exp(-(((u - 0.5) / 0.15) ** 2))
    t = np.concatenate([[0], np.cumsum(1 / speed[1:])]) * 0.05
    x = ctx.start + u[:, None] * (ctx.goal - ctx.start)
    x[:, 0] -= 0.2 * np.sin(np.pi * u)
    return Trajectory(t=t, x=x)


def test_top_view_draws_every_method_and_marks_slow_parts(tmp_path):
    ctx = load_scenario("scenario-1")
    panels = [
        Panel("training", ctx, {"ours": _line(ctx, 1.0), "dmp": _line(ctx, 0.0)}),
        Panel("scene 2", load_scenario("scenario-2"), {"ours": _line(load_scenario("scenario-2"), 1.0)}),
    ]
    path = tmp_path / "top.png"
    top_view(panels, str(path), near_distance=0.225)
    assert _non_white_fraction(path) > 0.01
    assert _colour_pixels(path, STYLES["ours"][0]) > 200
    assert _colour_pixels(path, STYLES["dmp"][0]) > 100


def test_spider_and_feedback_figures_are_not_blank(tmp_path):
    errors = {
        s: {
            "optimized": {"height": 0.1, "obstacle_distance": 0.05, "obstacle_side": 0.02},
            "dummy1": {"height": 0.3, "obstacle_distance": 0.1, "obstacle_side": 0.05},
        }
        for s in ("scenario-1", "scenario-2")
    }
    spider(errors, str(tmp_path / "spider.png"))
    assert _colour_pixels(tmp_path / "spider.png", STYLES["optimized"][0]) > 100
    feedback_counts({"scenario-1": [1, 2, 1], "scenario-2": [0, 0, 1]}, str(tmp_path / "fb.png"))
    assert _non_white_fraction(tmp_path / "fb.png") > 0.01


def test_shift_bars_grow_with_the_share_kept(tmp_path):
    rates = {"ours": {"0.00–0.10": (9, 10), "≥ 0.20": (5, 5)}, "dmp": {"0.00–0.10": (4, 8), "≥ 0.20": (0, 6)}}
    kept_by_shift(rates, str(tmp_path / "all.png"))
    none = {"ours": rates["ours"], "dmp": {"0.00–0.10": (0, 8), "≥ 0.20": (0, 6)}}
    kept_by_shift(none, str(tmp_path / "none.png"))
    dmp = STYLES["dmp"][0]
    assert _colour_pixels(tmp_path / "all.png", STYLES["ours"][0]) > 500
    assert _colour_pixels(tmp_path / "all.png", dmp) > 10 * _colour_pixels(
        tmp_path / "none.png", dmp
    )  # the legend swatch alone


def test_empty_inputs_are_refused(tmp_path):
    with pytest.raises(ValueError, match="at least one"):
        top_view([], str(tmp_path / "x.png"))
    with pytest.raises(ValueError, match="at least one"):
        feedback_counts({}, str(tmp_path / "x.png"))
    with pytest.raises(ValueError, match="at least one"):
        kept_by_shift({}, str(tmp_path / "x.png"))
