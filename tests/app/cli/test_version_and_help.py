"""`prefteach --version`, a light `import app.cli.main`, and the provenance every result records."""

import json
import os
import re
import subprocess
import sys

from app.provenance import describe, git_commit, prefteach_version, provenance

HEAVY = ("scipy", "planner", "mujoco", "viser", "robot", "matplotlib", "casadi")


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "app.cli.main", *args], capture_output=True, text=True, timeout=120)


def test_version_prints_the_package_version():
    proc = _cli("--version")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == f"prefteach {prefteach_version()}"
    assert re.fullmatch(r"\d+\.\d+\.\d+\S*", prefteach_version())


def test_the_commit_is_this_checkout_s_head():
    head = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True, cwd=os.path.dirname(__file__))
    assert git_commit() == head.stdout.strip() and len(head.stdout.strip()) == 40
    assert provenance() == {"prefteach_version": prefteach_version(), "git_commit": git_commit()}
    assert git_commit() in describe(provenance())


def test_no_checkout_gives_a_null_commit_and_never_fails(tmp_path, monkeypatch):
    import app.provenance as prov

    monkeypatch.setattr(prov, "_ROOT", tmp_path)
    prov.git_commit.cache_clear()
    try:
        assert prov.git_commit() is None
        (tmp_path / ".git").write_text("gitdir: /nowhere\n")  # a broken worktree: git fails, we do not
        prov.git_commit.cache_clear()
        assert prov.git_commit() is None
    finally:
        prov.git_commit.cache_clear()


def test_importing_the_cli_and_building_its_help_loads_nothing_heavy():
    code = (
        "import sys, json, app.cli.main as m; m.build_parser(options_for=()); "
        "print(json.dumps(sorted({n.split('.')[0] for n in sys.modules})))"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    loaded = set(json.loads(proc.stdout))
    assert "app" in loaded and not loaded & set(HEAVY), loaded & set(HEAVY)


def test_help_and_a_mistyped_command_answer_without_the_planner():
    planner_commands = ((("learn", "--bogus"), 2), (("plan", "--bogus"), 2), (("features", "--bogus"), 2))
    for args, code in (
        (("--help",), 0),
        (("nope",), 2),
        (("study", "--bogus"), 2),
        (("serve", "--bogus"), 2),
        *planner_commands,
    ):
        proc = subprocess.run(
            [sys.executable, "-X", "importtime", "-m", "app.cli.main", *args], capture_output=True, text=True
        )
        assert proc.returncode == code, (args, proc.stderr[-500:])
        imported = {line.split("|")[-1].strip().split(".")[0] for line in proc.stderr.splitlines() if "|" in line}
        assert not imported & set(HEAVY), (args, imported & set(HEAVY))
    assert "usage: prefteach" in _cli("--help").stdout


def test_a_command_s_own_options_are_still_built_and_checked():
    proc = _cli("learn", "--part", "elbow", "--context", "scenario-1", "--demo", "x.json")
    assert proc.returncode == 2 and "invalid choice: 'elbow'" in proc.stderr
