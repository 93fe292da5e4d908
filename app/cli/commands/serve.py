"""``prefteach serve``: start the browser teaching app."""

from __future__ import annotations

import argparse
import os
import signal
import sys
import threading
from typing import TYPE_CHECKING

from app.cli.exceptions import CommandError

if TYPE_CHECKING:  # the study file's code loads only when serve runs: `prefteach --help` stays fast
    from app.domain.study_file import StudyFile

# the step kinds the web app shows in a study other than the paper's (not yet: instructions, likert, sus,
# free-text; experiment 2's ground-truth and rate steps only as the paper's own)
SERVED_KINDS = ("familiarisation", "path", "velocity", "review", "tlx", "done")
TOKEN_ENV = "PREFTEACH_EXPERIMENTER_TOKEN"  # the secret from the environment: not in /proc/PID/cmdline

HELP = (
    "Start the browser teaching app (viser) on http://HOST:PORT; one participant session per tab. "
    "Prints the experimenter link, whose tab has the dashboard."
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from app.web.defaults import (
        DEFAULT_HOST,
        DEFAULT_MAX_CONNECTIONS,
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
    parser.add_argument(
        "--study", default=None, metavar="FILE", help="the study file (TOML; default the paper's, studies/paper.toml)"
    )
    parser.add_argument("--scenario", default=DEFAULT_SCENARIO, help="scene shown before sign-in and in free play")
    parser.add_argument(
        "--experimenter-token",
        default=None,
        metavar="TOKEN",
        help="secret of the experimenter link (16-128 letters, digits, '-', '_'; default: a new one at every "
        "start); visible to every user of this machine in the process list: prefer --experimenter-token-file",
    )
    parser.add_argument(
        "--experimenter-token-file",
        default=None,
        metavar="FILE",
        help=f"read the experimenter link's secret from FILE (or set {TOKEN_ENV}); it stays out of the process list",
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
        f"{DEFAULT_MAX_PARTICIPANTS}: its cost is measured by `prefteach bench --only app`, key client.load; "
        "docs/benchmarks.md)",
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
    parser.add_argument(
        "--max-connections",
        type=int,
        default=DEFAULT_MAX_CONNECTIONS,
        metavar="N",
        help=f"at most N websockets (tabs) open at once, signed in or not; beyond it a connection is refused "
        f"at the handshake (default {DEFAULT_MAX_CONNECTIONS})",
    )
    parser.add_argument(
        "--allow-origin",
        action="append",
        default=[],
        metavar="ORIGIN",
        help="a page origin besides the server's own whose tabs may connect, e.g. https://study.lab.example "
        "for a reverse proxy (repeatable; see docs/security.md)",
    )


def run(args: argparse.Namespace) -> int:
    from app.web.access import check_token, new_token
    from app.web.defaults import default_db_path
    from app.web.exceptions import ServerConfigError
    from app.web.guard import OriginError, parse_origin
    from app.web.logs import configure_logging
    from app.web.server import TeachingServer
    from planner import load_scenario
    from robot.connect import parse_robot

    if not 0 <= args.port <= 65535:  # checked here too, so the message names the option
        raise CommandError(f"--port: must be between 0 and 65535, got {args.port}")
    if args.max_participants < 1:
        raise CommandError(f"--max-participants: must be at least 1, got {args.max_participants}")
    if args.max_connections < 1:
        raise CommandError(f"--max-connections: must be at least 1, got {args.max_connections}")
    for origin in args.allow_origin:
        try:
            parse_origin(origin)
        except OriginError as exc:
            raise CommandError(f"--allow-origin: {exc}") from None
    study = _check_study(args.study)  # a bad study file ends here, before the database or the port opens
    load_scenario(args.scenario)  # unknown names end here with the list of known ones
    parse_robot(args.robot)  # a malformed --robot ends here, before anything connects
    db = args.db or str(default_db_path())
    token, source = _experimenter_token(args)
    if token is not None:
        try:
            check_token(token)
        except ServerConfigError:
            raise CommandError(
                f"{source}: must be 16-128 letters, digits, '-' or '_' (leave it out for a new one)"
            ) from None
    token = token or new_token()  # made here: the log must know what to leave out
    try:
        configure_logging(level=args.log_level, log_file=args.log_file, secrets=(token,))
    except OSError as exc:
        raise CommandError(f"--log-file: cannot open {args.log_file!r}: {exc.strerror or exc}") from None
    _check_database(db, study)  # a database of another study ends here, before the port opens (and after
    # every option is checked: a refused option leaves no database behind)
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
            allow_origins=args.allow_origin,
            max_connections=args.max_connections,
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
    # SIGTERM (a service manager's or a test's stop) ends the server as Ctrl-C does: tabs and database closed
    signal.signal(signal.SIGTERM, _interrupt)
    try:
        threading.Event().wait()
    except KeyboardInterrupt:
        print("prefteach: stopping", file=sys.stderr)
    finally:
        server.stop()
    return 0


def _interrupt(signum: int, frame: object) -> None:
    raise KeyboardInterrupt


def _experimenter_token(args: argparse.Namespace) -> tuple[str | None, str]:
    """The experimenter secret and where it came from: --experimenter-token-file, the environment,
    or --experimenter-token (still accepted, with a one-line warning: others can read it in the
    process list); None for a new one at every start."""
    if args.experimenter_token is not None and args.experimenter_token_file is not None:
        raise CommandError("give --experimenter-token-file or --experimenter-token, not both")
    if args.experimenter_token_file is not None:
        try:
            with open(args.experimenter_token_file, encoding="utf-8") as f:
                return f.read().strip(), "--experimenter-token-file"
        except OSError as exc:
            raise CommandError(
                f"--experimenter-token-file: cannot read {args.experimenter_token_file}: {exc.strerror or exc}"
            ) from None
    if args.experimenter_token is not None:
        print(
            "prefteach: warning: --experimenter-token shows the secret in the process list; "
            f"use --experimenter-token-file FILE or {TOKEN_ENV}",
            file=sys.stderr,
            flush=True,
        )
        return args.experimenter_token, "--experimenter-token"
    env = os.environ.get(TOKEN_ENV)
    return (env.strip(), TOKEN_ENV) if env else (None, "")


def _check_study(path: str | None) -> tuple[str, str]:
    """Check the study file; its (path, text). A study the server cannot run yet is refused, naming
    the part or key at fault."""
    from pathlib import Path

    from app.domain.study_file import load_study, paper_study_path

    file = Path(path) if path else paper_study_path()
    problem = _unservable(load_study(file))
    if problem is not None:
        raise CommandError(f"--study: {path} is a valid study, but {problem}; prefteach check-study shows its steps")
    return str(file), file.read_text(encoding="utf-8")


def _unservable(study: StudyFile) -> str | None:
    """Why the server cannot run ``study`` yet (naming the part or key at fault), or None.

    The paper's own steps run as they are; any other study may use the step kinds the web app shows
    outside experiment 2 (:data:`SERVED_KINDS`), the built-in scenarios by their names, and Likert
    items on the app's scale.
    """
    from app.domain import protocol
    from app.domain.study_file import design_conditions, participant_conditions
    from app.domain.study_file.steps import expand

    for name, condition in study.conditions.items():
        if condition.features is not None:
            return f"conditions.{name}.features: a feature set per condition is not available yet (leave it out)"
    for number in range(2 * len(design_conditions(study))):  # every order (a Latin square has at most 2k rows)
        steps = expand(study, participant_conditions(study, number))
        if tuple(step for _, step in steps) == protocol.STUDY_STEPS:
            continue
        for index, step in steps:
            if step.kind not in SERVED_KINDS:
                return f"the web app cannot show parts[{index}] (kind {step.kind!r}) yet outside the paper's study"
            if step.scenario is not None and study.scenes[step.scenario].builtin != step.scenario:
                return (
                    f"scenes.{step.scenario}: the web app shows only the built-in scenarios under their own names "
                    f"({', '.join(protocol.SCENARIOS)}) yet"
                )
    for name, item in study.items.items():
        if item.scale != protocol.LIKERT_MAX:
            return f"items.{name}.scale: the web app asks on its {protocol.LIKERT_MAX}-point scale only yet"
    return None


def _check_database(db: str, study: tuple[str, str]) -> None:
    """Create the database with the served study, or refuse one made with another study."""
    from pathlib import Path

    from app.domain.exceptions import StudyMismatchError
    from app.domain.private_files import make_private_folders
    from app.domain.store import Store

    make_private_folders(Path(db).parent)  # the default folder on a fresh machine; a folder made here is 0700
    try:
        Store.open(db, study=study).close()
    except StudyMismatchError as exc:
        raise CommandError(str(exc)) from None
