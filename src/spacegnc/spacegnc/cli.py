"""The ``spacegnc`` command: episodes in process or as a ROS graph, campaigns, the node runner.

The command names no package: its subcommands are the entry points of the group
``spacegnc.commands`` (as ros2cli finds its verbs), each a ``register(subparsers)`` of the
package that owns the subcommand, adding the one subcommand of the entry's name. A register adds
arguments only and its handler imports the heavy modules when it runs, so ``spacegnc --help``
and ``spacegnc bag info`` start without torch, Pinocchio or matplotlib. Work that a subcommand
needs only when it is chosen (``spacegnc train`` loading its trainers) goes to
:meth:`CommandParser.defer`.

Exit codes: 0 success, 1 failed episode, 2 bad input (one line that names the field, or the
file: a path that cannot be used, a disk that is full), 3 a node of the graph died (``launch``:
the line names it).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from importlib.metadata import entry_points
from typing import Any

#: Entry-point group of the subcommands: ``name = module:register``.
COMMANDS = 'spacegnc.commands'


class CommandParser(argparse.ArgumentParser):
    """The parser of one subcommand, with set-up that waits until the subcommand is parsed."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._deferred: list[Callable[[argparse.ArgumentParser], None]] = []

    def defer(self, setup: Callable[[argparse.ArgumentParser], None]) -> None:
        """Call ``setup(self)`` before this parser first parses (its ``--help`` included)."""
        self._deferred.append(setup)

    def parse_known_args(self, args: Sequence[str] | None = None,
                         namespace: argparse.Namespace | None = None,
                         ) -> tuple[argparse.Namespace, list[str]]:
        while self._deferred:
            self._deferred.pop(0)(self)
        return super().parse_known_args(args, namespace)


def register_group(group: str, subparsers: argparse._SubParsersAction) -> None:
    """Let each entry point of ``group``, a ``register(subparsers)``, add its subcommand (in
    name order, so that ``--help`` lists them the same on every install)."""
    for entry in sorted(entry_points(group=group), key=lambda entry: entry.name):
        entry.load()(subparsers)


def build_parser() -> argparse.ArgumentParser:
    """The command with every installed subcommand."""
    parser = argparse.ArgumentParser(prog='spacegnc', description=__doc__.splitlines()[0])
    register_group(COMMANDS, parser.add_subparsers(dest='command', required=True,
                                                   parser_class=CommandParser))
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.handler(args)
    except (ValueError, OSError) as exc:   # configuration errors name their field, or the file
        from spacegnc_util.core.dataclass_io import error_line

        print(f'spacegnc: error: {error_line(exc)}', file=sys.stderr)
        return 2


if __name__ == '__main__':
    sys.exit(main())
