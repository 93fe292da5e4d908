"""scripts/setup: it checks the interpreter first, installs only what is asked, and remembers what it installed.

Each test runs a copy of the script in a folder of its own, with a stand-in ``.venv/bin/python`` that logs
the pip commands it is given instead of installing anything.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _checkout(tmp_path: Path) -> Path:
    (tmp_path / "scripts").mkdir()
    shutil.copy(ROOT / "scripts" / "setup", tmp_path / "scripts" / "setup")
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    return tmp_path


def _executable(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    path.chmod(0o755)
    return path


def _setup(checkout: Path, *args: str, python: str = sys.executable) -> subprocess.CompletedProcess[str]:
    # a chromium on PATH: --test must not reach apt here
    bin_dir = _executable(checkout / "fakebin" / "chromium", "#!/bin/sh\n").parent
    env = {**os.environ, "PYTHON": python, "PATH": f"{bin_dir}:{os.environ['PATH']}"}
    return subprocess.run(
        ["bash", str(checkout / "scripts" / "setup"), *args], capture_output=True, text=True, env=env, timeout=60
    )


def _fake_venv(checkout: Path) -> Path:
    log = checkout / "pip.log"
    _executable(checkout / ".venv" / "bin" / "python", f'#!/bin/sh\necho "$*" >> {log}\n')
    return log


def test_a_missing_interpreter_is_one_line_that_says_what_to_install(tmp_path):
    result = _setup(_checkout(tmp_path), python=str(tmp_path / "no-such-python"))
    assert result.returncode == 1
    assert result.stderr.splitlines()[-1].startswith("setup: no '") and "Python 3.11 or newer" in result.stderr


# stand-in interpreters: one that says it is 3.9, one whose ensurepip is missing (Debian without python3-venv)
_REFUSED = {
    "old": (
        f"exec {sys.executable} -c 'import sys; sys.version_info = (3, 9, 18); exec(sys.argv[1])' \"$2\"",
        "is Python 3.9; prefteach needs 3.11 or newer",
    ),
    "no-ensurepip": (
        f'case "$*" in *ensurepip*) exit 1;; esac; exec {sys.executable} "$@"',
        "no working venv module (ensurepip is missing): on Debian/Ubuntu install python3-venv",
    ),
}


@pytest.mark.parametrize("kind", _REFUSED)
def test_an_unfit_python_is_refused_in_one_line_before_anything_is_created(tmp_path, kind):
    body, says = _REFUSED[kind]
    checkout = _checkout(tmp_path)
    result = _setup(checkout, python=str(_executable(tmp_path / "python3", f"#!/bin/sh\n{body}\n")))
    assert result.returncode == 1 and says in result.stderr.splitlines()[-1], result.stderr
    assert not (checkout / ".venv").exists()


def test_an_unknown_option_is_refused(tmp_path):
    result = _setup(_checkout(tmp_path), "--everything")
    assert result.returncode == 1 and "unknown option '--everything'" in result.stderr


def test_serve_installs_the_app_only_and_test_adds_the_test_extra_once(tmp_path):
    checkout = _checkout(tmp_path)
    log = _fake_venv(checkout)

    first = _setup(checkout)
    assert first.returncode == 0 and "No such file" not in first.stderr, first.stderr
    assert log.read_text().splitlines() == ["-m pip install -q -e ."]
    assert "setup: installing the app's packages into .venv" in first.stderr

    log.write_text("")
    tested = _setup(checkout, "--test")
    assert tested.returncode == 0, tested.stderr
    assert log.read_text().splitlines() == ["-m pip install -q -e .", "-m pip install -q -e .[test]"]

    log.write_text("")
    again = _setup(checkout)  # serve after test: nothing to do, the test tools stay
    assert again.returncode == 0 and log.read_text() == ""
    assert "setup: .venv is up to date (extras: test)" in again.stderr

    with (checkout / "pyproject.toml").open("a") as f:
        f.write("\n# changed\n")
    changed = _setup(checkout)  # a changed pyproject reinstalls what was there, test extra included
    assert changed.returncode == 0
    assert log.read_text().splitlines() == ["-m pip install -q -e .", "-m pip install -q -e .[test]"]


def test_an_older_setup_s_empty_stamp_means_install_again(tmp_path):
    checkout = _checkout(tmp_path)
    log = _fake_venv(checkout)
    (checkout / ".venv" / ".prefteach-installed").touch()
    result = _setup(checkout)
    assert result.returncode == 0, result.stderr
    assert log.read_text().splitlines() == ["-m pip install -q -e ."] and "No such file" not in result.stderr
