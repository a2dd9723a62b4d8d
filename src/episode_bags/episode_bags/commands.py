"""``spacegnc bag info|play|repair``: the ``bag`` subcommand (entry point
``spacegnc.commands``).

``info`` and ``repair`` use the MCAP reader alone; ``play`` imports rclpy only when it plays.
"""

from __future__ import annotations

import argparse
import math

from .reader import info, repair


def bag_info(args: argparse.Namespace) -> int:
    """Print the bag's topics, types, counts and duration; exit 0 (2 on a bad bag)."""
    print(info(args.bag).describe())
    return 0


def bag_repair(args: argparse.Namespace) -> int:
    """Rewrite an incomplete bag (killed recorder, damaged chunk) into a complete one of its
    intact chunks, the damaged file kept as ``<name>.orig``; exit 0 (2 on a bad bag)."""
    before = info(args.bag)
    if before.complete:
        print(f'{args.bag}: complete, nothing to repair')
        return 0
    after = repair(args.bag)
    print(f'repaired {args.bag}: {after.message_count} messages on {len(after.topics)} topics '
          f'kept ({before.problem}); the damaged file is kept as '
          f'{", ".join(f.name + ".orig" for f in before.files)}')
    print(after.describe())
    return 0


def bag_play(args: argparse.Namespace) -> int:
    """Replay the bag in this process (the replay node); exit 0 once every message is out."""
    if not (math.isfinite(args.rate) and args.rate > 0):
        raise ValueError(f'rate: must be a number > 0, got {args.rate}')
    if not (math.isfinite(args.delay) and args.delay >= 0):
        raise ValueError(f'delay: must be >= 0 s, got {args.delay}')
    if args.wait_for_subscribers < 0:
        raise ValueError(f'wait-for-subscribers: must be >= 0, got {args.wait_for_subscribers}')
    summary = info(args.bag)       # a bad bag is bad input (exit 2) before ROS starts
    print(f'playing {summary.message_count} messages on {len(summary.topics)} topics '
          f'({summary.duration_ns / 1e9:.3f} s recorded) at rate {args.rate:g}')
    from .replay_node import play  # rclpy only when playing

    return play(args.bag, rate=args.rate, delay=args.delay, publish_clock=not args.no_clock,
                wait_for_subscribers=args.wait_for_subscribers)


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``bag info``, ``bag play`` and ``bag repair`` to the ``spacegnc`` subcommands."""
    bag = commands.add_parser('bag', help='read or replay a recorded bag (rosbag2 + MCAP)')
    bag_commands = bag.add_subparsers(dest='bag_command', required=True)
    info = bag_commands.add_parser('info', help="a bag's topics, types, counts and duration")
    info.add_argument('bag', help='rosbag2 directory (or .mcap file)')
    info.set_defaults(handler=bag_info)
    play = bag_commands.add_parser('play', help='publish a bag back with its timing')
    play.add_argument('bag', help='rosbag2 directory (or .mcap file)')
    play.add_argument('--rate', type=float, default=1.0, help='speed factor, > 0 (default 1)')
    play.add_argument('--delay', type=float, default=0.5,
                      help='seconds for discovery before the first message (default 0.5)')
    play.add_argument('--wait-for-subscribers', type=int, default=0, metavar='N',
                      help='first wait until every topic has N subscribers (default 0)')
    play.add_argument('--no-clock', action='store_true',
                      help="publish no /clock (neither the bag's nor a synthesised one)")
    play.set_defaults(handler=bag_play)
    fix = bag_commands.add_parser(
        'repair', help='rewrite a bag whose recorder was killed (or with a damaged chunk) into '
        'a complete one of its intact chunks; the damaged file is kept as <name>.orig')
    fix.add_argument('bag', help='rosbag2 directory of one MCAP file')
    fix.set_defaults(handler=bag_repair)
