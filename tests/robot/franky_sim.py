"""Starting franky-sim (the FR3 simulation server that speaks libfranka's protocol) for the franka tests.

Either as a subprocess (``with FrankySimProcess() as server``: ``franky-sim --simulator mujoco
[--hostname 127.x.y.z]``, what a separate process such as ``prefteach execute`` connects to, and
what a test can kill), or
embedded (``embedded_sim``: the MuJoCo model and data in this process, so a test can push the hand).
Without a host franky-sim binds the first loopback address whose port 1337 is free, so test runs
of other engineers on the same machine never collide; the server is torn down afterwards.
"""

from __future__ import annotations

import contextlib
import re
import shutil
import signal
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from app.client.child_process import ChildProcess

READY = re.compile(r"Connect to the server using '([0-9.]+)'")


def _executable() -> str:
    here = Path(sys.executable).with_name("franky-sim")
    return str(here) if here.exists() else (shutil.which("franky-sim") or "franky-sim")


class FrankySimProcess(ChildProcess):
    """``franky-sim`` in its own process on ``host``; :meth:`start` waits until it serves.

    :meth:`kill` makes the server vanish as a crashed controller or a pulled cable would; :meth:`stop`
    interrupts it (SIGINT), the way franky-sim expects to be ended.
    """

    def __init__(self, host: str | None = None) -> None:
        super().__init__(stop_signal=signal.SIGINT)
        self.host = host or ""  # "": franky-sim picks one and prints it

    def start(self, timeout: float = 60.0) -> FrankySimProcess:
        def ready(line: str) -> bool:
            match = READY.search(line)
            if match:
                self.host = match.group(1)
            return match is not None

        cmd = [_executable(), "--simulator", "mujoco", *(["--hostname", self.host] if self.host else [])]
        self.spawn(cmd, ready, what=f"franky-sim on {self.host or 'a loopback address'}", timeout=timeout)
        return self


@contextlib.contextmanager
def embedded_sim(host: str | None = None) -> Iterator[tuple[str, Any]]:
    """(host, MujocoSimulator) with the server loop in a thread of this process."""
    from franky_sim import SimulationServer
    from franky_sim.mujoco_simulator import MujocoSimulator

    with MujocoSimulator(enable_visualization=False) as sim:
        robot_model = sim.add_robot()
        with SimulationServer(sim, **({"hostname_candidates": [host]} if host else {})) as server:
            server.run_async()
            time.sleep(0.2)
            yield robot_model.hostname, sim
