"""``prefteach serve``: start the browser teaching app."""

from __future__ import annotations

import argparse
import sys
import threading

from app.cli.exceptions import CommandError

HELP = (
    "Start the browser teaching app (viser) on http://HOST:PORT; one participant session per tab. "
    "Prints the experimenter link, whose tab has the dashboard."
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from app.web.defaults import (
        DEFAULT_HOST,
        DEFAULT_MAX_PARTICIPANTS,
        DEFAULT_PORT,
        DEFAULT_SCENARIO,
        default_db_path,
    )
    from app.web.logs import DEFAULT_LEVEL, LEVELS

    parser.add_argument(
        "--host", default=DEFAULT_HOST, help=f"address to bind (default {DEFAULT_HOST}: this machine only)"
    )
    parser.add_argument(
        "--port", type=int, default=DEFAULT_PORT, help=f"port (default {DEFAULT_PORT}; 0 = any free port)"
    )
    parser.add_argument("--db", default=None, help=f"study database (default {default_db_path()})")
    parser.add_argument("--scenario", default=DEFAULT_SCENARIO, help="scene shown before sign-in and in free play")
    parser.add_argument(
        "--experimenter-token",
        default=None,
        metavar="TOKEN",
        help="secret of the experimenter link (16-128 letters, digits, '-', '_'; default: a new one at every start)",
    )
    parser.add_argument(
        "--robot",
        default="sim",
        metavar="ROBOT",
        help="the arm: 'sim' (default: each tab its simulated Panda) or 'franka:HOST' (one real Franka arm "
        "through franky, held by one tab at a time; e.g. franka:172.16.0.2)",
    )
    parser.add_argument(
        "--require-created-ids",
        action="store_true",
        help="participants may sign in only with IDs created on the experimenter's dashboard",
    )
    parser.add_argument(
        "--max-participants",
        type=int,
        default=DEFAULT_MAX_PARTICIPANTS,
        metavar="N",
        help=f"at most N signed in at once; beyond it a sign-in gets 'The study server is full' (default "
        f"{DEFAULT_MAX_PARTICIPANTS}: 8 took 1.2 of a 2-core machine's cores, see the README)",
    )
    parser.add_argument(
        "--log-file",
        default=None,
        metavar="FILE",
        help="append the server's log here (created owner-only, 0600; default: stderr); it never holds the secret",
    )
    parser.add_argument(
        "--log-level",
        type=str.upper,
        choices=LEVELS,
        default=DEFAULT_LEVEL,
        metavar="LEVEL",
        help=f"least severe records logged: {', '.join(LEVELS)} (default {DEFAULT_LEVEL})",
    )


def run(args: argparse.Namespace) -> int:
    from app.web.access import check_token, new_token
    from app.web.defaults import default_db_path
    from app.web.exceptions import ServerConfigError
    from app.web.logs import configure_logging
    from app.web.server import TeachingServer
    from planner import load_scenario
    from robot.connect import parse_robot

    if not 0 <= args.port <= 65535:  # checked here too, so the message names the option
        raise CommandError(f"--port: must be between 0 and 65535, got {args.port}")
    if args.max_participants < 1:
        raise CommandError(f"--max-participants: must be at least 1, got {args.max_participants}")
    load_scenario(args.scenario)  # unknown names end here with the list of known ones
    parse_robot(args.robot)  # a malformed --robot ends here, before anything connects
    db = args.db or str(default_db_path())
    if args.experimenter_token is not None:
        try:
            check_token(args.experimenter_token)
        except ServerConfigError:
            raise CommandError(
                "--experimenter-token: must be 16-128 letters, digits, '-' or '_' (leave it out for a new one)"
            ) from None
    token = args.experimenter_token or new_token()  # made here: the log must know what to leave out
    try:
        configure_logging(level=args.log_level, log_file=args.log_file, secrets=(token,))
    except OSError as exc:
        raise CommandError(f"--log-file: cannot open {args.log_file!r}: {exc.strerror or exc}") from None
    try:
        server = TeachingServer(
            db,
            host=args.host,
            port=args.port,
            scenario=args.scenario,
            experimenter_token=token,
            require_created_ids=args.require_created_ids,
            max_participants=args.max_participants,
            robot=args.robot,
        )
    except OSError as exc:
        raise CommandError(f"cannot serve on {args.host}:{args.port}: {exc.strerror or exc}") from None
    print(
        f"prefteach: serving http://{args.host}:{server.port}  (database {db}; Ctrl-C stops)",
        file=sys.stderr,
        flush=True,
    )
    print(f"prefteach: robot arm: {server.arms.describe()}", file=sys.stderr, flush=True)
    print(
        f"prefteach: experimenter link {server.experimenter_url}  (keep it to yourself: it opens the dashboard)",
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
