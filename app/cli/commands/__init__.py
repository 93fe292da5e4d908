"""One module per ``prefteach`` sub-command.

Each module defines ``HELP: str``, ``add_arguments(parser)`` and ``run(args) -> int``. The CLI
lists them in :data:`app.cli.main.COMMANDS`; a module is imported only when its command runs or help
is shown, so a slow import (mujoco, viser) never delays another command.
"""
