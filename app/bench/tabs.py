"""What a tab costs before and at sign-in, for ``prefteach bench`` (app part ``tabs``).

Against one ``prefteach serve`` (``--max-participants`` :data:`SEATS`):

- ``sign_in_to_first_pose_s``: "Sign in" pressed → the first arm pose pushed to the page (the
  gizmo moved to the arm's hand), one fresh participant at a time: the arm's process is started
  by the sign-in, so this is what a participant waits for (goal: median ≤ 2 s);
- ``unsigned_tabs``: 4 participants demonstrate and learn, first alone, then beside
  :data:`UNSIGNED_TABS` tabs left at the sign-in page and :data:`RECONNECTS` reloads of tabs that
  never sign in (:mod:`app.bench.unsigned_crowd`, a process of its own). Their gizmo → pose latency
  p90 beside the unsigned tabs must stay within 2× the p90 without them (the same run, the same
  server), and the server's processes (itself, the fork server, its resource tracker, the arms) at
  most seats + 4; their memory is reported too.

``targets`` states each goal with its value and whether it passed; ``targets_failed`` lists the failed.
"""

from __future__ import annotations

import functools
import multiprocessing
import os
import tempfile
import threading
import time
from typing import Any

import numpy as np
from viser import _messages

from app import ui_labels
from app.bench.cpu import process_tree_cpu
from app.bench.load import run_load, stated_targets
from app.bench.unsigned_crowd import at_sign_in_page, unsigned_crowd
from app.client.headless import HeadlessClient
from app.client.server_process import ServerProcess

SEATS = 8  # the server's --max-participants (prefteach serve's default)
PARTICIPANTS = 4
UNSIGNED_TABS = 60
RECONNECTS = 200
RECONNECT_RATE_HZ = 10.0  # 200 reloads in 20 s: the probe's burst
TIMEOUT_S = 120.0
TARGETS = {
    "sign_in_to_first_pose_median_at_most_2_s": "sign-in -> first arm pose median <= 2 s",
    "unsigned_tabs_latency_p90_within_2x": f"{PARTICIPANTS} participants' gizmo -> pose p90 beside "
    f"{UNSIGNED_TABS} unsigned tabs and {RECONNECTS} reloads / their p90 without them <= 2",
    "unsigned_tabs_processes_at_most_seats_plus_4": f"server processes <= {SEATS} seats + 4 meanwhile",
}


def run_benchmarks(quick: bool) -> dict[str, Any]:
    """Both figures on one fresh server (quick: 3 sign-ins and one 3 s demonstration each, not 10 and 4 of 4 s)."""
    # every tab is let in (the default --max-connections, 64, would refuse the 65th): the figure is their cost
    extra = ("--max-participants", str(SEATS), "--max-connections", str(UNSIGNED_TABS + PARTICIPANTS + SEATS))
    with tempfile.TemporaryDirectory(prefix="prefteach-tabs-bench-") as tmp:
        with ServerProcess(os.path.join(tmp, "study.sqlite"), extra=extra) as server:
            assert server.proc is not None
            first_pose = sign_in_to_first_pose(server.url, 3 if quick else 10)
            # 4 demonstrations of 4 s each: the participants work about as long as the 200 reloads last (20 s)
            unsigned = unsigned_tabs(server.url, server.proc.pid, demos=1 if quick else 4, drag_s=3.0 if quick else 4.0)
    lat, bare, procs = unsigned["beside_unsigned"]["latency_ms"], unsigned["alone"]["latency_ms"], unsigned["processes"]
    ratio = lat["p90"] / bare["p90"] if lat.get("p90") and bare.get("p90") else float("inf")
    values = {
        "sign_in_to_first_pose_median_at_most_2_s": (first_pose["median"], 2.0, first_pose["median"] <= 2.0),
        "unsigned_tabs_latency_p90_within_2x": (_r(ratio), 2.0, ratio <= 2.0),
        "unsigned_tabs_processes_at_most_seats_plus_4": (procs["max"], SEATS + 4, procs["max"] <= SEATS + 4),
    }
    return {
        "sign_in_to_first_pose_s": first_pose,
        "unsigned_tabs": unsigned,
        "load_average_1min": round(os.getloadavg()[0], 2),  # other work on the machine counts too
        **stated_targets(TARGETS, values),
    }


def sign_in_to_first_pose(url: str, n: int) -> dict[str, Any]:
    """Seconds from "Sign in" to the first arm pose on the page, for ``n`` new participants one by one."""
    tag = f"first-pose-{int(time.time() * 1000) % 10**8}"
    seconds = [_first_pose_s(url, f"{tag}-{i + 1}") for i in range(n)]
    return {"median": _r(np.median(seconds)), "max": _r(max(seconds)), "n": len(seconds), "goal_median": 2.0}


def _first_pose_s(url: str, participant: str) -> float:
    client = HeadlessClient(url, participant, timeout=TIMEOUT_S)
    client.conn = at_sign_in_page(url, TIMEOUT_S)
    posed: list[float] = []

    def on_message(message: _messages.Message, at: float) -> None:
        # the arm loop's first tick puts the gizmo at the arm's hand
        if isinstance(message, _messages.SetPositionMessage) and message.name == ui_labels.HANDLE_NODE:
            posed.append(at)

    client.conn.add_listener(on_message)
    try:
        pressed = time.perf_counter()
        client.sign_in()
        client.conn.wait_for(lambda _m: bool(posed), "the first arm pose")
        return posed[0] - pressed
    finally:
        client.close()


def unsigned_tabs(url: str, server_pid: int, *, demos: int, drag_s: float) -> dict[str, Any]:
    """The participants' figures alone, then beside the unsigned crowd; the server's processes meanwhile."""
    work = functools.partial(
        run_load, url, PARTICIPANTS, demos=demos, drag_s=drag_s, timeout=TIMEOUT_S, server_pid=server_pid
    )
    alone = work(prefix="alone")
    spawn = multiprocessing.get_context("spawn")  # the crowd's sockets and threads are not the bench's
    sampler = _TreeSampler(server_pid)
    with spawn.Manager() as manager, spawn.Pool(1) as pool:
        ready, start, leave = manager.Queue(), manager.Event(), manager.Event()
        crowd = pool.apply_async(
            unsigned_crowd, (url, UNSIGNED_TABS, RECONNECTS, RECONNECT_RATE_HZ, TIMEOUT_S, (ready, start, leave))
        )
        try:
            opened = ready.get(timeout=TIMEOUT_S * 2)
            at_rest = sampler.sample()
            sampler.start()
            beside = work(prefix="beside", on_go=start.set)
        finally:
            start.set()
            leave.set()
        crowd_out = crowd.get(timeout=TIMEOUT_S * 4)
        sampler.stop()
    return {
        "alone": _figures(alone),
        "beside_unsigned": _figures(beside),
        "unsigned_open": opened,
        "reconnects": crowd_out["reconnects"],
        "reconnect_s": crowd_out["reconnect_s"],
        "crowd_errors": crowd_out["errors"][:5],
        "processes": {"with_tabs_open_at_rest": at_rest[0], "max": max(sampler.counts, default=at_rest[0])},
        "memory_mb": {"with_tabs_open_at_rest": at_rest[1], "max": max(sampler.rss_mb, default=at_rest[1])},
        "seats": SEATS,
    }


def _figures(load: dict[str, Any]) -> dict[str, Any]:
    keys = ("participants", "wall_s", "latency_ms", "recorded", "rejected", "distorted", "cpu", "errors")
    return {key: load[key] for key in keys}


class _TreeSampler:
    """How many processes the server has (itself included) and their resident memory, every 0.25 s."""

    def __init__(self, root: int) -> None:
        self.root = root
        self.counts: list[int] = []
        self.rss_mb: list[float] = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="tabs-bench-sampler", daemon=True)

    def sample(self) -> tuple[int, float]:
        pids = list(process_tree_cpu(self.root))
        return len(pids), _r(sum(_rss_mb(pid) for pid in pids))

    def start(self) -> None:
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        self._thread.join(2.0)

    def _run(self) -> None:
        while not self._stop.wait(0.25):
            count, rss = self.sample()
            self.counts.append(count)
            self.rss_mb.append(rss)


def _rss_mb(pid: int) -> float:
    """Resident memory of ``pid`` in MB (0 once it is gone)."""
    try:
        with open(f"/proc/{pid}/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 1e6
    except (OSError, IndexError, ValueError):
        return 0.0


def _r(value: float, digits: int = 2) -> float:
    return round(float(value), digits)
