"""``prefteach client``: run one participant's JSON script against a running server."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from app.cli.io import add_json_flag, read_json, write_output

HELP = "Drive a running prefteach server as one participant, following a JSON script of steps."


EPILOG = (
    """A script is a JSON list of steps, one key each. Experiment 1's first scenario, for example:
  [{"continue": true},
   {"demonstrate": "path", "trajectory": {"t": [0, 1, 2, 3, 4, 5],
     "x": [[0.45, 0.5, 0.1], [0.42, 0.35, 0.2], [0.36, 0.05, 0.27], """
    """[0.38, -0.25, 0.3], [0.43, -0.48, 0.32], [0.45, -0.56, 0.32]]}},
   {"learn": "path"},
   {"speeds": {"near": 0.05, "far": 0.25}}, {"learn": "velocity"},
   {"execute": {"speed": 4}},
   {"rate": {"statement": "The robot accomplished the task well", "value": 6}},
   {"rate": {"statement": "The robot understood my path preferences", "value": 5}},
   {"rate": {"statement": "The robot understood my motion preferences", "value": 4}},
   {"continue": true}]
Other kinds: scenario, plan, execute, tlx {mental, physical, temporal, performance, effort,
frustration: 0-100}, discard, state. The script is checked before connecting; the first failing
step ends the run with exit code 2 and names the step."""
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.epilog = EPILOG
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.add_argument("--url", required=True, help="server address, http://host:port or ws://host:port")
    parser.add_argument("--participant", required=True, help="participant ID to sign in with")
    parser.add_argument("--script", required=True, help='JSON list of steps, e.g. [{"plan": true}]')
    add_json_flag(parser, "the results")
    parser.add_argument(
        "--timeout", type=float, default=60.0, help="seconds to wait for each answer of the server (default 60)"
    )
    parser.add_argument(
        "--speed", type=float, default=1.0, help="play demonstrations this many times faster (default 1)"
    )
    parser.add_argument("--free-play", action="store_true", help="sign in to a free-play session (no study protocol)")


def run(args: argparse.Namespace) -> int:
    from app.client.exceptions import ScriptStepFailedError
    from app.client.headless import HeadlessClient
    from app.client.script import parse_script, run_script

    steps = parse_script(read_json(args.script, "script"))  # checked before connecting

    def show(result: dict[str, Any]) -> None:
        stream = sys.stderr if args.json else sys.stdout
        outcome = json.dumps(result.get("result")) if result["ok"] else f"FAILED: {result['error']}"
        print(f"step {result['step']} {result['kind']}: {outcome}", file=stream, flush=True)

    results: list[dict[str, Any]] = []
    failure: ScriptStepFailedError | None = None
    with HeadlessClient(
        args.url, args.participant, timeout=args.timeout, speed=args.speed, free_play=args.free_play
    ) as client:
        try:
            results = run_script(client, steps, on_result=show)
        except ScriptStepFailedError as exc:
            results, failure = exc.results, exc
        state = client.state() if client.conn is not None and client.conn.connected else {}
    doc = {
        "participant": args.participant,
        "ok": failure is None,
        "steps": results,
        "final_step": state.get("step"),
        "revision": state.get("revision"),
    }
    if args.json:
        write_output(doc, as_json=True, out=None)
    if failure is not None:
        raise failure  # one line naming the step on stderr, exit code 2
    return 0
