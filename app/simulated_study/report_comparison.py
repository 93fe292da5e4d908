"""The comparison study's part of ``report.md``: tables, per-scene marks and figures."""

from __future__ import annotations

import os
from typing import Any

from app.simulated_study import figures, markdown
from app.simulated_study.comparison import CLEARANCE_TOLERANCE, METHODS, first_runs
from app.simulated_study.scenes import MIN_SHIFT
from planner import Context, Trajectory
from planner.reward import DEFAULT_PARAMS

LABELS = {"ours": "Ours", "dmp": "DMP", "phi": "PHI_φorig", "phi_ours": "PHI_φours"}
FILES = {
    "comparison": "comparison_top_view.png",
    "same_phase": "comparison_same_phase_top_view.png",
    "by_shift": "comparison_velocity_by_shift.png",
}


def draw_comparison_figures(result: dict[str, Any], out: str) -> dict[str, str]:
    """Top views of the training + new scenes and of the control set; the velocity-by-shift bars."""
    cmp = result["raw"]["comparison"]
    methods = first_runs(cmp)
    for key, sets in (("comparison", ("training", "new")), ("same_phase", ("same_phase",))):
        panels = []
        for set_name in sets:
            for name in methods["ours"]["scene_sets"][set_name]:
                rows = {m: methods[m]["scene_sets"][set_name][name] for m in METHODS}
                trajs = {
                    m: Trajectory.from_dict(r["trajectory"]) for m, r in rows.items() if r["trajectory"] is not None
                }
                if name == "training":
                    trajs = {"demonstration": Trajectory.from_dict(cmp["demonstration"]), **trajs}
                    if rows["phi"].get("intermediate_trajectory"):
                        trajs["phi_tau_0.45"] = Trajectory.from_dict(rows["phi"]["intermediate_trajectory"])
                shift = rows["ours"]["phase_shift"]
                panels.append(
                    figures.Panel(f"{name} (shift {shift:+.2f})", Context.from_dict(cmp["scenes"][name]), trajs)
                )
        figures.top_view(panels, os.path.join(out, FILES[key]), near_distance=DEFAULT_PARAMS.near_distance)
    rates = {
        m: {b: (c["velocity_kept"], c["velocity_judged"]) for b, c in row["random"]["by_shift"].items()}
        for m, row in result["comparison"].items()
    }
    figures.kept_by_shift(rates, os.path.join(out, FILES["by_shift"]))
    return FILES


def _cell(row: dict[str, Any]) -> str:
    if row["failed"] is not None:
        return "—"
    velocity = "·" if row["velocity_kept"] is None else ("V" if row["velocity_kept"] else "")
    marks = ("S" if row["side_kept"] else "") + ("C" if row["clearance_kept"] else "") + velocity
    return (marks or "none") + (" ✗" if row["collision"] else "")


def _count_row(label: str, c: dict[str, Any], extra: str = "") -> str:
    ratio = "—" if c["speed_ratio_mean"] is None else f"{c['speed_ratio_mean']:.2f}"
    clearance = "—" if c["clearance_error_mean_m"] is None else f"{100 * c['clearance_error_mean_m']:.1f}"
    n = c["scenes"]
    return (
        f"| {label} |{extra} {c['side_kept']}/{n} | {c['clearance_kept']}/{n} | {clearance} | "
        f"{c['velocity_kept']}/{n} ({c['velocity_not_judged']}) | {ratio} | {c['collisions']} | {c['failed']} |"
    )


def _per_scene(methods: dict[str, Any], set_name: str) -> list[str]:
    lines = markdown.header(["scene", "shift", *(LABELS[m] for m in methods)])
    for scene, marks in methods["ours"]["scene_sets"][set_name].items():
        cells = (_cell(methods[m]["scene_sets"][set_name][scene]) for m in methods)
        lines.append(markdown.row(scene, f"{marks['phase_shift']:+.2f}", *cells))
    return lines


_TABLE_HEADER = (
    "| method |{} side kept | clearance within {:.0f} cm | mean clearance error (cm) "
    "| velocity kept (not judged) | mean near/far speed ratio | collisions | no plan |"
)


def comparison_markdown(result: dict[str, Any], files: dict[str, str]) -> list[str]:
    """The comparison section's lines: what is counted, the new scenes, the repeats, the random
    scenes and the control set, each a section of its own."""
    cfg, cmp, raw = result["config"], result["comparison"], result["raw"]["comparison"]
    methods = first_runs(raw)
    return [
        *_criteria(cfg),
        *_new_scenes(cmp, methods, files),
        *_repeats(cfg, cmp, raw["demonstrators"]),
        *_random_scenes(cfg, cmp, files),
        *_control_set(cmp, methods, files),
        *_notes(cfg, raw["demo_metrics"]),
    ]


def _criteria(cfg: dict[str, Any]) -> list[str]:
    return [
        "## Comparison study — one demonstration: close side, stay close, slow near the obstacle",
        "",
        f"Near = within d_c = {DEFAULT_PARAMS.near_distance * 100:.1f} cm of the obstacle centre. "
        "Criteria, fixed before the methods ran: side kept on the demonstrated side; "
        f"clearance within {100 * CLEARANCE_TOLERANCE:.0f} cm of the demonstration's; "
        "velocity kept when the near/far speed ratio is closer to the demonstration's than to 1 "
        "(constant speed), 'not judged' (and not kept) when the path never comes within d_c.",
        "",
        "**Training scene (a deviation from the paper).** Scenario 1 with the obstacle 10 cm nearer the robot: in "
        "scenario 1 as shipped the untrained robot already passes on the close side, and coactive learning learns "
        "from the difference between demonstration and plan, so a close-side demonstration there would teach "
        "nothing about the side.",
        "",
        '**Which scenes test the velocity preference.** "Slow near the obstacle" and "slow at mid-motion" look the '
        "same wherever the obstacle is met at the same point of the motion as in training. Each scene's *phase shift* "
        "is how far (as a fraction of the straight start→goal line) the point nearest the obstacle moved from the "
        "training scene's. The nine new scenes move the goal, the start or the obstacle so that "
        f"|shift| ≥ {MIN_SHIFT}; the control set — nine scenes that move them mostly sideways and in height, "
        "where slowing near the obstacle and slowing at mid-motion cannot be told apart — keeps |shift| ≤ 0.07 "
        f"for the goal and start moves. {cfg['random_scenes']} random scenes per repeat (a fixed distribution, "
        "`app.simulated_study.scenes.random_scenes`) show the effect of the shift without anyone choosing the scenes.",
        "",
    ]


def _new_scenes(cmp: dict[str, Any], methods: dict[str, Any], files: dict[str, str]) -> list[str]:
    lines = [
        "### The nine new scenes (the contract's numbers: the first demonstration)",
        "",
        _TABLE_HEADER.format(" training-scene error |", 100 * CLEARANCE_TOLERANCE)
        + " median plan time (s) | learn time (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for m, row in cmp.items():
        err = row["training"].get("distance_error")
        lines.append(
            _count_row(LABELS[m], row, f" {'—' if err is None else f'{err:.3f}'} |")
            + f" {row['plan_time_median_s']:.3f} | {row['learn_time_s']:.2f} |"
        )
    for m, row in methods.items():
        kept = [
            f"{n} (shift {sc['phase_shift']:+.2f})" for n, sc in row["scene_sets"]["new"].items() if sc["velocity_kept"]
        ]
        if m != "ours" and kept:
            lines.append(
                f"\n{LABELS[m]} still slows down near the obstacle in {', '.join(kept)}: its time-indexed replay "
                "slows down over most of the demonstration's duration, "
                "and a small shift leaves the obstacle inside that window."
            )
    return [
        *lines,
        "",
        "Per scene — S: side kept, C: clearance kept, V: slows near (· not judged), ✗: collision, —: no plan:",
        "",
        *_per_scene(methods, "training"),
        *_per_scene(methods, "new")[2:],
        "",
        f"![comparison]({files['comparison']})",
        "",
    ]


def _repeats(cfg: dict[str, Any], cmp: dict[str, Any], demonstrators: list[dict[str, Any]]) -> list[str]:
    lines = [
        f"### Over {cfg['repeats']} demonstrations (different people, same three preferences)",
        "",
        "Counts over the nine new scenes per demonstration: mean [min, max].",
        "",
        "| method | side kept | clearance kept | velocity kept | collisions | no plan |",
        "|---|---|---|---|---|---|",
    ]
    for m, counts in cmp.items():
        rep = counts["repeats"]
        keys = ("side_kept", "clearance_kept", "velocity_kept", "collisions", "failed")
        lines.append(
            markdown.row(LABELS[m], *(f"{rep[k]['mean']:.1f} [{rep[k]['min']}, {rep[k]['max']}]" for k in keys))
        )
    people = ", ".join(
        f"{100 * d['height_m']:.0f} cm high / {100 * d['clearance_m']:.1f} cm off / {100 * d['speed_near']:.0f} vs "
        f"{100 * d['speed_far']:.0f} cm/s"
        for d in demonstrators
    )
    return [*lines, "", f"The demonstrators: {people}.", ""]


def _random_scenes(cfg: dict[str, Any], cmp: dict[str, Any], files: dict[str, str]) -> list[str]:
    lines = [
        f"### Random scenes ({cfg['repeats']} × {cfg['random_scenes']}), velocity kept by absolute phase shift",
        "",
        "Velocity cells: kept / judged (scenes in the bin).",
        "",
        "| method | "
        + " | ".join(f"shift {b}" for b in next(iter(cmp.values()))["random"]["by_shift"])
        + " | side kept | clearance kept | collisions | no plan |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for m, row in cmp.items():
        rnd = row["random"]
        lines.append(
            f"| {LABELS[m]} | "
            + " | ".join(
                f"{c['velocity_kept']} / {c['velocity_judged']} ({c['scenes']})" for c in rnd["by_shift"].values()
            )
            + f" | {rnd['side_kept']}/{rnd['scenes']} | {rnd['clearance_kept']}/{rnd['scenes']} "
            f"| {rnd['collisions']} | {rnd['failed']} |"
        )
    return [*lines, "", f"![velocity by shift]({files['by_shift']})", ""]


def _control_set(cmp: dict[str, Any], methods: dict[str, Any], files: dict[str, str]) -> list[str]:
    return [
        "### Control set: nine scenes with small shifts",
        "",
        _TABLE_HEADER.format("", 100 * CLEARANCE_TOLERANCE),
        "|---|---|---|---|---|---|---|---|",
        *[_count_row(LABELS[m], row["same_phase"]) for m, row in cmp.items()],
        "",
        *_per_scene(methods, "same_phase"),
        "",
        f"![control set]({files['same_phase']})",
        "",
    ]


def _notes(cfg: dict[str, Any], demo: dict[str, Any]) -> list[str]:
    return [
        f"The first demonstration: {demo['side']} side, clearance {100 * demo['clearance']:.1f} cm, near/far speed "
        f"ratio {demo['speed_ratio']:.2f}. "
        f"Times are wall-clock on this machine, with {cfg['processes']} worker processes.",
        "",
        "Top views: markers at equal time intervals (close together = slow), line width ∝ 1 / normalised speed. "
        "In the training panel, phi_tau_0.45 is PHI_φorig with the weights it had after 45 % of the demonstration "
        "(PHI updates at every time step, so later parts of the demonstration can partly unlearn earlier ones). "
        "Training-scene error: the normalised distance error of each method's reproduction to the demonstration.",
        "",
    ]
