"""``prefteach check-study``: check a study file and print the steps each participant will see."""

from __future__ import annotations

import argparse
from typing import Any

from app.cli.io import add_json_flag, write_output

HELP = "Check a study file (TOML) and print each of the first N participants' conditions and steps, in their order."
DEFAULT_PARTICIPANTS = 6


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", help="the study file (TOML; keys in docs/study-file.md)")
    parser.add_argument(
        "--participants",
        type=int,
        default=DEFAULT_PARTICIPANTS,
        help=f"how many participant IDs to show, P01 onwards (default {DEFAULT_PARTICIPANTS})",
    )
    add_json_flag(parser, "the study's title and every participant's conditions and steps")


def run(args: argparse.Namespace) -> int:
    from app.cli.exceptions import CommandError
    from app.domain.study_file import load_study

    if args.participants < 1:
        raise CommandError(f"--participants needs at least 1, got {args.participants}")
    study = load_study(args.file)
    doc = {"study": study.title, "participants": [_participant(study, n) for n in range(args.participants)]}
    write_output(doc, as_json=args.json, out=None, summary=_summary(doc))
    return 0


def _participant(study: Any, number: int) -> dict[str, Any]:
    from app.domain.study_file import participant_steps
    from app.web import wording

    conditions, steps = participant_steps(study, number)

    def title(step: Any) -> str:
        if step.title is not None:
            return str(step.title)
        state = {"step_kind": step.kind, "experiment": step.experiment or "", "scenario": step.scenario}
        return wording.step_title(state)

    return {
        "id": f"P{number + 1:02d}",  # the IDs the dashboard creates, in sign-in order
        "conditions": list(conditions),
        "steps": [
            {"id": s.id, "title": title(s), "kind": s.kind, "scene": s.scenario, "condition": s.condition}
            for s in steps
        ],
    }


def _summary(doc: dict[str, Any]) -> str:
    lines = [f"study: {doc['study']}"]
    for who in doc["participants"]:
        lines.append(f"{who['id']} ({', '.join(who['conditions'])}):")
        lines.extend(f"  {i:2d}. {s['id']}: {s['title']}" for i, s in enumerate(who["steps"], 1))
    return "\n".join(lines)
