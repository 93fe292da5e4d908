"""Opening an arm from a ``--robot`` value: ``"sim"`` (the default) or ``"franka:HOST"``.

Example:
    >>> parse_robot("sim"), parse_robot("franka:127.0.0.7")
    (('sim', None), ('franka', '127.0.0.7'))
    >>> parse_robot("ur5")
    Traceback (most recent call last):
    ...
    robot.exceptions.RobotSpecError: robot: 'ur5' is not a robot; use 'sim' or 'franka:HOST' (e.g. franka:172.16.0.2)
"""

from __future__ import annotations

from planner import Context
from robot.arm import Arm, RobotKind
from robot.exceptions import RobotSpecError


def parse_robot(spec: str) -> tuple[RobotKind, str | None]:
    """``("sim", None)`` or ``("franka", host)``, else :class:`RobotSpecError` naming the known forms."""
    if spec == "sim":
        return "sim", None
    if spec.startswith("franka:"):
        from robot.franka.arm import parse_host

        return "franka", parse_host(spec)
    raise RobotSpecError("robot", f"{spec!r} is not a robot; use 'sim' or 'franka:HOST' (e.g. franka:172.16.0.2)")


def open_arm(
    spec: str,
    context: Context,
    *,
    tcp_offset_m: float = 0.0,
    realtime: bool | None = None,
    model: str | None = None,
) -> Arm:
    """The arm ``spec`` names: a :class:`robot.SimArm` in ``context``, or a connected :class:`robot.franka.FrankaArm`.

    A real arm is not moved by connecting; ``context`` is only used by the simulator's scene. The
    keywords are the real arm's (:class:`robot.franka.FrankaArm`): TCP offset (m), real-time check, model.
    """
    kind, host = parse_robot(spec)
    if kind == "sim":
        from robot.sim_arm import SimArm

        return SimArm(context)
    from robot.franka.arm import FrankaArm

    assert host is not None
    return FrankaArm(host, tcp_offset_m=tcp_offset_m, realtime=realtime, model=model)
