import subprocess
import sys

import pytest

from app.cli.main import COMMANDS, build_parser


@pytest.mark.slow  # starts the CLI in a subprocess
def test_cli_output_into_a_closed_pipe_is_quiet():
    # like `prefteach plan ... | head`: the reader is gone before the JSON is written
    proc = subprocess.Popen(
        [sys.executable, "-m", "app.cli.main", "plan", "--context", "scenario-1", "--json"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    proc.stdout.close()
    _, err = proc.communicate(timeout=120)
    assert "Traceback" not in err
    assert proc.returncode == 141


def test_every_listed_command_is_built():
    # a command module that fails to import would silently vanish from the CLI
    parser = build_parser()
    choices = next(a for a in parser._actions if a.dest == "command").choices
    assert sorted(choices) == sorted(COMMANDS)


@pytest.mark.slow  # starts the CLI in a subprocess
def test_missing_input_file_is_one_line_and_exit_2(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "app.cli.main", "plan", "--context", str(tmp_path / "nope.json")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        f"prefteach: error: context file {str(tmp_path / 'nope.json')!r} does not exist"
    ]


def test_serve_with_an_unknown_robot_is_refused_before_anything_starts(tmp_path):
    import pytest

    from app.cli.commands import serve
    from robot.exceptions import RobotSpecError

    args = build_parser().parse_args(["serve", "--robot", "ur5", "--port", "0", "--db", str(tmp_path / "s.sqlite")])
    with pytest.raises(RobotSpecError, match="use 'sim' or 'franka:HOST'"):
        serve.run(args)
    assert not (tmp_path / "s.sqlite").exists()  # refused before the database or a port was opened
