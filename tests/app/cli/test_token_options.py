"""The experimenter secret stays out of the process list: a file or the environment replaces the
command-line token, which stays accepted with a one-line warning."""

from __future__ import annotations

import argparse

import pytest

from app.cli.commands import serve
from app.cli.exceptions import CommandError

SECRET = "s3cret-token-of-the-lab-0123"


def _args(parser_argv: list[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    serve.add_arguments(parser)
    return parser.parse_args(parser_argv)


def test_the_token_file_and_the_environment_give_the_secret_without_a_warning(tmp_path, monkeypatch, capsys):
    secret_file = tmp_path / "token"
    secret_file.write_text(SECRET + "\n")
    assert serve._experimenter_token(_args(["--experimenter-token-file", str(secret_file)]))[0] == SECRET
    monkeypatch.setenv(serve.TOKEN_ENV, SECRET)
    assert serve._experimenter_token(_args([])) == (SECRET, serve.TOKEN_ENV)
    assert capsys.readouterr().err == ""


def test_the_visible_token_is_accepted_with_one_warning_line(capsys):
    assert serve._experimenter_token(_args(["--experimenter-token", SECRET]))[0] == SECRET
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "process list" in err and "--experimenter-token-file" in err


def test_a_missing_token_file_or_both_options_are_refused_plainly(tmp_path):
    with pytest.raises(CommandError, match="--experimenter-token-file: cannot read"):
        serve._experimenter_token(_args(["--experimenter-token-file", str(tmp_path / "none")]))
    with pytest.raises(CommandError, match="not both"):
        serve._experimenter_token(
            _args(["--experimenter-token", SECRET, "--experimenter-token-file", str(tmp_path / "none")])
        )
