"""``prefteach serve``: start the browser teaching app."""

from __future__ import annotations

import argparse
import sys
import threading

from app.cli.exceptions import CommandError

HELP = "Start the browser teaching app (viser) on http://HOST:PORT; one participant session per tab."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from app.web.server import DEFAULT_HOST, DEFAULT_PORT, DEFAULT_SCENARIO, default_db_path

    parser.add_argument(
        "--host", default=DEFAULT_HOST, help=f"address to bind (default {DEFAULT_HOST}: this machine only)"
    )
    parser.add_argument(
        "--port", type=int, default=DEFAULT_PORT, help=f"port (default {DEFAULT_PORT}; 0 = any free port)"
    )
    parser.add_argument("--db", default=None, help=f"study database (default {default_db_path()})")
    parser.add_argument("--scenario", default=DEFAULT_SCENARIO, help="scene shown before sign-in and in free play")


def run(args: argparse.Namespace) -> int:
    from app.web.server import TeachingServer, default_db_path
    from planner import load_scenario

    if not 0 <= args.port <= 65535:  # checked here too, so the message names the option
        raise CommandError(f"--port: must be between 0 and 65535, got {args.port}")
    load_scenario(args.scenario)  # unknown names end here with the list of known ones
    db = args.db or str(default_db_path())
    try:
        server = TeachingServer(db, host=args.host, port=args.port, scenario=args.scenario)
    except OSError as exc:
        raise CommandError(f"cannot serve on {args.host}:{args.port}: {exc.strerror or exc}") from None
    print(
        f"prefteach: serving http://{args.host}:{server.port}  (database {db}; Ctrl-C stops)",
        file=sys.stderr,
        flush=True,
    )
    try:
        threading.Event().wait()
    except KeyboardInterrupt:
        print("prefteach: stopping", file=sys.stderr)
    finally:
        server.stop()
    return 0
