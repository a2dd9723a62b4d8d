"""The one ``main()`` of every spacegnc node: init, build, spin, shut down (Jazzy idiom).

A node whose configuration is bad (episode file, parameters, a path in them that cannot be
used) logs one fatal line naming the field or the file and exits with code 2, never a traceback;
what native libraries print about it meanwhile (urdfdom's ``Error:`` lines) is folded into that
line (:mod:`spacegnc_util.core.native_stderr`). Once built, the node's start-up objects (the
imported libraries: torch, Pinocchio, numpy) are frozen out of the garbage collector, so that a
full collection in the middle of an episode scans only what the episode made, not the imports'
objects (measured here: 10 ms for a node's 40 000, 50 ms for 180 000 once torch is loaded, i.e.
up to five realtime ticks).

A message rclpy cannot turn into Python (bytes that are no message of the type: the fault matrix
found them after a node was SIGKILLed, and rclpy's take raised out of ``spin``, killing the
reader) is dropped and counted as ``undecodable`` (:class:`GuardedExecutor`); the node lives.

rclpy 7.1's experimental ``EventsExecutor`` would cut the per-callback overhead, but here its
``spin()`` fires no timers, stalls with sim time, and a ping-pong of two of them spins both
processes at 100 % of a core and ignores SIGTERM: the default executor it is.
"""

from __future__ import annotations

import gc
from collections.abc import Callable
from typing import Any

import rclpy
from rclpy._rclpy_pybind11 import RCLError, RMWError
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import PublisherEventCallbacks
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.subscription import Subscription
from std_msgs.msg import Empty

from ..core.dataclass_io import error_line
from ..core.native_stderr import native_stderr_held
from .conversions import MessageRejected
from .qos import ALIVE_PERIOD
from .topics import alive, publisher


def announce_alive(node: Node, name: str) -> Publisher:
    """``episode/alive/<name>``: an empty message every :data:`ALIVE_PERIOD` wall seconds from
    the node's own executor, and one to each watcher as it is matched (a first sign at once).

    The application owns this liveliness, not DDS: the monitor times the messages, so a node
    that dies, or hangs in a callback, is lost when they stop. DDS's automatic liveliness
    (a 5 s lease, the monitor listening for its lapse) was used first; in 5 of 160 lockstep kills
    of the fault matrix no lapse ever came, and the episode had no verdict.
    """
    box: list[Publisher] = []

    def beat() -> None:
        box[0].publish(Empty())

    def on_matched(info: object) -> None:
        if getattr(info, 'current_count_change', 0) > 0 and box:
            beat()

    box.append(publisher(node, alive(name),
                         event_callbacks=PublisherEventCallbacks(matched=on_matched)))
    node.create_timer(ALIVE_PERIOD, beat, clock=Clock(clock_type=ClockType.STEADY_TIME))
    return box[0]


class GuardedExecutor(SingleThreadedExecutor):
    """rclpy's single-threaded executor, but a message that rclpy cannot take is rejected and
    counted by the node (its :class:`~spacegnc_util.ros.rejections.Rejections`), not raised."""

    def _take_subscription(self, sub: Subscription) -> Callable[[], Any] | None:
        try:
            return super()._take_subscription(sub)
        except (RMWError, RuntimeError, TypeError) as exc:
            for node in self.get_nodes():
                if sub in node.subscriptions and hasattr(node, 'rejections'):
                    node.rejections.reject(sub.topic_name, MessageRejected(
                        'undecodable', f'{sub.topic_name}: a message rclpy cannot take '
                        f'({type(exc).__name__}: {exc})'))
            return None


def run(factory: Callable[[], Node], name: str, args: list[str] | None = None) -> None:
    rclpy.init(args=args)
    try:
        with native_stderr_held():          # urdfdom's lines for a bad URDF: into the one
            node = factory()
    except (ValueError, OSError) as exc:
        rclpy.logging.get_logger(name).fatal(error_line(exc))
        rclpy.try_shutdown()
        raise SystemExit(2) from None
    announce_alive(node, name)
    gc.collect()
    gc.freeze()
    executor = GuardedExecutor()
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except TypeError as exc:
        # A SIGINT that lands inside rclpy's C++ deserialiser (building the message's Python
        # object) comes out as pybind11's "Unable to convert function return value", caused by
        # the KeyboardInterrupt (the fault matrix: guidance stopped by the launcher).
        if not isinstance(exc.__cause__, KeyboardInterrupt):
            raise
    except RCLError:
        # SIGINT shuts the context down while a callback may still publish on it ("context is
        # invalid"): that is the end asked for, not a failure; any other RCLError is one.
        if rclpy.ok():
            raise
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
