"""``prefteach execute``: run a plan on the simulated Panda (default) or a real Franka arm and report how it went."""

from __future__ import annotations

import argparse
import sys

from app.cli.context_arg import add_context_argument, load_context
from app.cli.io import add_output_arguments, read_json, write_output

HELP = (
    "Execute a plan on the simulated impedance-controlled Panda, or on a real Franka arm with --robot franka:HOST "
    "(default: plan with default weights first)."
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_context_argument(parser)
    parser.add_argument("--plan", help="plan JSON: a `prefteach plan` output or a bare trajectory {t, x, v?}")
    parser.add_argument(
        "--robot",
        default="sim",
        help="'sim' (default: the MuJoCo Panda, as fast as it computes) or 'franka:HOST' (a real FR3 / Panda "
        "through franky at its FCI address; it first moves slowly to the plan's start, then runs it at 1x speed)",
    )
    add_output_arguments(parser)


def run(args: argparse.Namespace) -> int:
    import planner
    from robot import execute_plan, open_arm, parse_robot, trajectory_from_plan_document

    kind, _ = parse_robot(args.robot)  # a bad value fails here, before any planning
    context = load_context(args.context)
    if args.plan:
        trajectory = trajectory_from_plan_document(read_json(args.plan, "plan"))
    else:
        print("planning with default weights ...", file=sys.stderr)
        trajectory = planner.plan(context, planner.Weights()).trajectory
    prefix = ""
    if kind == "sim":
        result = execute_plan(context, trajectory).to_dict()
    else:
        arm = open_arm(args.robot, context)
        info = arm.info
        prefix = f"[franka {info.model} at {info.host}] "
        print(
            f"connected to a Franka {info.model} at {info.host}; moving to the start, then executing", file=sys.stderr
        )
        try:
            result = arm.execute(context, trajectory).to_dict()
        finally:
            arm.close()
    rate = "n/a on a real arm" if result["realtime_factor"] is None else f"{result['realtime_factor']:.1f}x real time"
    contacts = "contacts n/a" if result["contacts"] is None else f"{len(result['contacts'])} contacts"
    summary = (
        f"{prefix}tracking error rms {result['rms_error_m'] * 1000:.2f} mm, "
        f"max {result['max_error_m'] * 1000:.2f} mm, final {result['final_error_m'] * 1000:.2f} mm; "
        f"torque peak {result['max_torque_ratio']:.0%} of the limit; "
        f"{result['joint_limit_violations']} joint-limit ticks; {contacts}; {rate}"
    )
    write_output(result, as_json=args.json, out=args.out, summary=summary)
    return 0
