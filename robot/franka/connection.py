"""Connecting to a Franka arm through franky, and turning franky's exceptions into prefteach's.

franky (``pip install 'prefteach[franka]'``, package ``franky-control``) is imported only here and
only when a real arm is used, so the simulator never needs it. libfranka wants a real-time
(PREEMPT_RT) kernel; without one it refuses to connect unless told ``RealtimeConfig.Ignore``,
which :func:`connect` does by default on a kernel that is not real-time (a lab machine should run
one: without it, control packets miss their 1 ms slot and the arm stops with a
``communication_constraints_violation`` reflex).

Example (offline parts; ``tests/robot/test_franka_*.py`` connect to franky-sim):
    >>> realtime_kernel() in (True, False)
    True
    >>> model_from_urdf('<robot name="fr3"> ...'), model_from_urdf('<robot name="panda">'), model_from_urdf("")
    ('fr3', 'panda', 'unknown')
    >>> type(fault_from(RuntimeError("Net Exception"), (0.5, 0.0, 0.3))).__name__
    'ConnectionLostError'
    >>> type(fault_from(ValueError("a bug of ours"), None)).__name__   # not the arm's reflex
    'ArmFaultError'
"""

from __future__ import annotations

import importlib
import os
import re
from pathlib import Path
from types import ModuleType
from typing import Any

from robot.exceptions import (
    ArmConnectionError,
    ArmFaultError,
    BackendUnavailableError,
    ConnectionLostError,
    ReflexError,
)

RECOVER_HINT = (
    "the arm stopped itself; check that nothing blocks it, then run again "
    "(prefteach recovers the error; if it persists, clear it in Franka Desk)"
)


def import_franky() -> ModuleType:
    """The ``franky`` module, or :class:`BackendUnavailableError` saying how to install it."""
    try:
        franky: ModuleType = importlib.import_module("franky")
    except ImportError as exc:  # pragma: no cover - CI installs it through the test extra
        raise BackendUnavailableError(
            f"the Franka backend needs franky ({exc}); install it with pip install 'prefteach[franka]' "
            "(a Panda needs a franky built for its libfranka: see docs/real-arms.md)"
        ) from exc
    return franky


def realtime_kernel() -> bool:
    """Whether this machine runs a PREEMPT_RT kernel (what libfranka wants for its 1 kHz loop)."""
    flag = Path("/sys/kernel/realtime")
    if flag.exists() and flag.read_text().strip() == "1":
        return True
    return "PREEMPT_RT" in os.uname().version


def model_from_urdf(urdf: str) -> str:
    """``"fr3"`` / ``"panda"`` from the robot's own URDF (franky's ``model_urdf``), else ``"unknown"``."""
    match = re.search(r'<robot\s+name="([^"]+)"', urdf)
    name = match.group(1).lower() if match else ""
    if "fr3" in name or "research" in name:
        return "fr3"
    if "panda" in name:
        return "panda"
    return "unknown"


def connect(host: str, realtime: bool | None = None) -> tuple[Any, str, bool]:
    """A ``franky.Robot`` at ``host``, the arm's model and whether the kernel is real-time.

    ``realtime``: enforce libfranka's real-time check (default: only on a real-time kernel).
    Raises :class:`ArmConnectionError` with what to check.
    """
    franky = import_franky()
    rt = realtime_kernel()
    enforce = rt if realtime is None else realtime
    config = franky.RealtimeConfig.Enforce if enforce else franky.RealtimeConfig.Ignore
    try:
        robot = franky.Robot(host, realtime_config=config)
    except franky.IncompatibleVersionException as exc:
        raise ArmConnectionError(
            f"the arm at {host} refuses franky's libfranka ({exc}); install a franky built for the arm's "
            "robot server version (docs/real-arms.md: Panda labs need an older libfranka)"
        ) from exc
    except Exception as exc:  # franky raises NetworkException, RealtimeException, RuntimeError
        raise ArmConnectionError(
            f"could not connect to a Franka arm at {host} ({type(exc).__name__}: {exc}); check the address, "
            "that the brakes are open and FCI is active in Franka Desk, and the network cable"
            + ("" if rt else " (this kernel is not real-time: connect with realtime=False)")
        ) from exc
    try:
        model = model_from_urdf(str(robot.model_urdf))
    except Exception:  # libfranka < 0.15 has no URDF to read
        model = "unknown"
    return robot, model, rt


def fault_from(exc: BaseException, tcp: tuple[float, float, float] | None) -> ArmFaultError:
    """The :class:`ArmFaultError` for an exception franky raised during a motion."""
    name, text = type(exc).__name__, str(exc)
    if name == "NetworkException" or "Net Exception" in text or "UDP" in text or "connection" in text.lower():
        return ConnectionLostError(
            f"lost the connection to the arm ({name}: {text}); the arm stops itself when its commands stop "
            "arriving. Check the network and the robot's controller, then connect again",
            tcp,
        )
    if type(exc).__module__.startswith("franky"):
        return ReflexError(f"the arm's controller stopped the motion ({name}: {text}); {RECOVER_HINT}", tcp)
    return ArmFaultError(
        f"prefteach's control thread failed ({name}: {text}); the arm was stopped and is held again. "
        "This is a bug: please report it with this message",
        tcp,
    )
