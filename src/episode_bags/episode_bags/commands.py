"""``spacegnc bag info|play``: the handlers behind the command's ``bag`` subparsers."""

from __future__ import annotations

import argparse
import math

from .reader import info


def bag_info(args: argparse.Namespace) -> int:
    """Print the bag's topics, types, counts and duration; exit 0 (2 on a bad bag)."""
    print(info(args.bag).describe())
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
