"""The one ``main()`` of every spacegnc node: init, build, spin, shut down (Jazzy idiom).

A node whose configuration is bad (episode file, parameters) logs one fatal line naming the
field and exits with code 2, never a traceback. Once built, the node's start-up objects (the
imported libraries: torch, Pinocchio, numpy) are frozen out of the garbage collector, so that a
full collection in the middle of an episode scans only what the episode made, not the imports'
objects (measured here: 10 ms for a node's 40 000, 50 ms for 180 000 once torch is loaded, i.e.
up to five realtime ticks).

rclpy 7.1's experimental ``EventsExecutor`` would cut the per-callback overhead, but here its
``spin()`` fires no timers, stalls with sim time, and a ping-pong of two of them spins both
processes at 100 % of a core and ignores SIGTERM: the default executor it is.
"""

from __future__ import annotations

import gc
from collections.abc import Callable

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

from .topics import alive, publisher


def run(factory: Callable[[], Node], name: str, args: list[str] | None = None) -> None:
    rclpy.init(args=args)
    try:
        node = factory()
    except ValueError as exc:
        rclpy.logging.get_logger(name).fatal(str(exc))
        rclpy.try_shutdown()
        raise SystemExit(2) from None
    # Liveliness only (nothing is published): lets the monitor tell which node was lost.
    publisher(node, alive(name))
    gc.collect()
    gc.freeze()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
