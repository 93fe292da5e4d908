"""The Franka backend: a real FR3 or Panda through franky (``pip install 'prefteach[franka]'``).

- :class:`FrankaArm` (``robot.franka.arm``): the :class:`robot.arm.Arm` interface on a connected arm;
- ``connection``: connecting, the arm's model, franky's exceptions as prefteach's;
- ``control``: the control thread feeding franky's Cartesian impedance tracker;
- ``impedance``: each mode's stiffness and damping; ``approach``: the slow move to a plan's start;
- ``plan_check``: what a connected arm refuses before moving; ``limits``: FR3 / Panda differences.

franky itself is imported only when an arm is connected.

Example:
    >>> from robot.franka import FrankaArm, parse_host
    >>> parse_host("franka:127.0.0.7"), FrankaArm.__name__
    ('127.0.0.7', 'FrankaArm')
"""

from robot.franka.arm import FrankaArm, parse_host

__all__ = ["FrankaArm", "parse_host"]
