"""``prefteach execute``: run a plan on the simulated Panda headless and report how it went."""

from __future__ import annotations

import argparse
import sys

from app.cli.context_arg import add_context_argument, load_context
from app.cli.io import add_output_arguments, read_json, write_output

HELP = "Execute a plan on the simulated impedance-controlled Panda (default: plan with default weights first)."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_context_argument(parser)
    parser.add_argument("--plan", help="plan JSON: a `prefteach plan` output or a bare trajectory {t, x, v?}")
    add_output_arguments(parser)


def run(args: argparse.Namespace) -> int:
    import planner
    from robot import execute_plan, trajectory_from_plan_document

    context = load_context(args.context)
    if args.plan:
        trajectory = trajectory_from_plan_document(read_json(args.plan, "plan"))
    else:
        print("planning with default weights ...", file=sys.stderr)
        trajectory = planner.plan(context, planner.Weights()).trajectory
    result = execute_plan(context, trajectory).to_dict()
    summary = (
        f"tracking error rms {result['rms_error_m'] * 1000:.2f} mm, max {result['max_error_m'] * 1000:.2f} mm, "
        f"final {result['final_error_m'] * 1000:.2f} mm; torque peak {result['max_torque_ratio']:.0%} of the limit; "
        f"{result['joint_limit_violations']} joint-limit ticks; {len(result['contacts'])} contacts; "
        f"{result['realtime_factor']:.1f}x real time"
    )
    write_output(result, as_json=args.json, out=args.out, summary=summary)
    return 0
