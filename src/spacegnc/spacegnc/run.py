"""``spacegnc run PACKAGE EXECUTABLE``: one node of the workspace, as ``ros2 run`` starts it.

The pip environment has no ``ros2`` command; this finds the executable the way ``ros2 run``
does (``episode_loop.graph.executable``, on ``AMENT_PREFIX_PATH``) and becomes it.
"""

from __future__ import annotations

import argparse
import os
from typing import NoReturn


def _run(args: argparse.Namespace) -> NoReturn:
    from episode_loop.graph import executable  # its module loads the dynamics: only to run

    path = executable(args.package, args.executable)
    os.execv(path, [str(path), *args.arguments])


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``run`` to the ``spacegnc`` subcommands."""
    run = commands.add_parser('run', help='run one node of the workspace, like ros2 run')
    run.add_argument('package')
    run.add_argument('executable')
    run.add_argument('arguments', nargs=argparse.REMAINDER, help='e.g. --ros-args -p x:=1')
    run.set_defaults(handler=_run)
