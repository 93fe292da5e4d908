"""Progress bars of `study`, `bench` and `pilot`: drawn on stderr when it is a terminal, never otherwise.

Each case runs in a subprocess whose stderr is either a pipe or a pseudo-terminal (``pty``);
stdout is always a pipe, and must hold exactly what it holds without bars.
"""

from __future__ import annotations

import fcntl
import json
import os
import pty
import struct
import subprocess
import sys
import termios
import textwrap

# bench with its cheapest part only (the --help timer), as the CLI runs it
BENCH = """
import app.bench
app.bench.PARTS = {"cli": "app.bench.cli"}
from app.cli.main import main
raise SystemExit(main(["bench", "--only", "app", "--quick", "--json"]))
"""
# pilot with stand-in participants that walk through three states each, as a server's would be
PILOT = """
import time
from app.client import pilot
def fake(url, participant, preset, seed, *, on_state, **kw):
    steps = ["familiarisation", "e1-scenario-1-path", "done"]
    for i, step in enumerate(steps):
        on_state({"step": step, "step_index": i, "steps": steps})
        time.sleep(0.3)  # longer than tqdm's 0.1 s between redraws: each step is drawn
    return pilot.ParticipantRun(participant, preset)
pilot.simulate_participant = fake
from app.cli.main import main
raise SystemExit(main(["pilot", "--url", "http://127.0.0.1:1", "--participants", "2", "--json"]))
"""


def _run(code: str, terminal: bool) -> tuple[int, str, str]:
    """(exit code, stdout, stderr) of ``python -c code`` with stderr a pty or a pipe."""
    cmd = [sys.executable, "-c", textwrap.dedent(code)]
    if not terminal:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        return proc.returncode, proc.stdout, proc.stderr
    leader, follower = pty.openpty()
    fcntl.ioctl(follower, termios.TIOCSWINSZ, struct.pack("HHHH", 40, 160, 0, 0))  # a terminal 160 columns wide
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=follower, text=True)
    os.close(follower)
    err = b""
    while True:
        try:
            chunk = os.read(leader, 4096)
        except OSError:  # EIO: every writer closed the terminal
            break
        if not chunk:
            break
        err += chunk
    out, _ = proc.communicate(timeout=120)
    os.close(leader)
    return proc.returncode, out, err.decode("utf-8", "replace")


def test_task_progress_draws_a_bar_with_the_time_left_on_a_terminal_only():
    code = """
    import sys
    from app.progress import TaskProgress
    progress = TaskProgress("study", fallback=lambda d, t, label: print(f"line {d}/{t}", flush=True, file=sys.stderr))
    for i in range(1, 5):
        progress(i, 4, f"task {i}")
    """
    code_piped, _, err_piped = _run(code, terminal=False)
    assert code_piped == 0 and err_piped.splitlines() == ["line 1/4", "line 2/4", "line 3/4", "line 4/4"]
    code_tty, _, err_tty = _run(code, terminal=True)
    assert code_tty == 0 and "study: 100%" in err_tty and "4/4" in err_tty and "task 4" in err_tty
    assert "<00:00" in err_tty  # tqdm's time-left field
    assert "line" not in err_tty


def test_bench_shows_a_bar_on_a_terminal_and_its_json_stays_alone_on_stdout():
    for terminal in (False, True):
        code, out, err = _run(BENCH, terminal)
        assert code == 0, err
        doc = json.loads(out)  # stdout is the JSON document alone either way
        assert doc["app"]["cli"]["help_wall_s"] > 0 and doc["app"]["cli"]["target_s"] == 0.3
        assert "bench: app ..." in err
        assert ("100%" in err) == terminal, err
        if not terminal:
            assert [line.split(" done in")[0] for line in err.splitlines()] == ["bench: app ...", "bench: app"]


def test_pilot_moves_each_participant_s_bar_as_its_session_advances():
    code, out, err = _run(PILOT, terminal=False)
    assert code == 0 and err == ""
    assert json.loads(out)["completed"] == 2
    code, out, err = _run(PILOT, terminal=True)
    assert code == 0 and json.loads(out)["completed"] == 2
    for pid in ("pilot-0-1", "pilot-0-2"):
        assert f"{pid}: 100%" in err and "2/2" in err, err
    assert "e1-scenario-1-path" in err  # the step shown as it happens
