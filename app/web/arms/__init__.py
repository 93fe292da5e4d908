"""The arms a browser tab drives, and the processes and connections that hold them.

Naming rule: a name says what the arm is, then who holds it and where it runs.

- ``Sim…`` is the simulated Panda (MuJoCo at 1 kHz), ``Real…`` the connected Franka.
- The arm itself has no prefix of owner: :class:`SimArm` runs in the process that made it (its
  :class:`SimArmProcess`, or the web server with ``PREFTEACH_ARM_PROCESSES=0``);
  ``robot.franka.FrankaArm`` is the robot's connection.
- ``…Process`` and ``Shared…`` hold one arm: :class:`SimArmProcess` is the child process that runs one
  :class:`SimArm`; :class:`SharedRealArm` is the web server's one ``FrankaArm`` and which tab holds it.
- ``Tab…`` is what one browser tab owns, in the web server (the :class:`TabArm` protocol, whose
  ``advance`` gives an :class:`ArmSnapshot`): :class:`TabSimArm` forwards each call to the tab's own
  :class:`SimArmProcess`; :class:`TabRealArm` is the tab's view of the :class:`SharedRealArm`.
  Neither runs in the browser.
- :class:`ArmFactory` makes each tab's arm: :func:`sim_arms` or :func:`real_arms`.

Names load on first use, so the arm processes' fork server, which imports :mod:`app.web.arms.sim_arm`,
pays for no viser and no real-arm code.

Example:
    >>> from app.web import arms
    >>> arms.sim_arms().make.__name__, arms.TabSimArm.__name__
    ('make', 'TabSimArm')
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from app.web.arms.factory import ArmFactory, sim_arms
    from app.web.arms.shared_real_arm import SharedRealArm
    from app.web.arms.sim_arm import WORKSPACE_HIGH, WORKSPACE_LOW, SimArm, clamp_to_workspace
    from app.web.arms.sim_process import SimArmProcess, start_fork_server
    from app.web.arms.tab_arm import ArmSnapshot, TabArm, TabArmBase
    from app.web.arms.tab_real_arm import TabRealArm, real_arms
    from app.web.arms.tab_sim_arm import IN_PROCESS_DEFAULT, TabSimArm

__all__ = [
    "IN_PROCESS_DEFAULT",
    "WORKSPACE_HIGH",
    "WORKSPACE_LOW",
    "ArmFactory",
    "ArmSnapshot",
    "SharedRealArm",
    "SimArm",
    "SimArmProcess",
    "TabArm",
    "TabArmBase",
    "TabRealArm",
    "TabSimArm",
    "clamp_to_workspace",
    "real_arms",
    "sim_arms",
    "start_fork_server",
]
# searched in this order: the ones a simulated arm needs first, the real arm's (which imports viser) last
_MODULES = ("tab_arm", "sim_arm", "sim_process", "tab_sim_arm", "factory", "shared_real_arm", "tab_real_arm")


def __getattr__(name: str) -> Any:
    if name in __all__:
        for module in _MODULES:
            found = importlib.import_module(f"{__name__}.{module}")
            if name in vars(found):
                return vars(found)[name]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
