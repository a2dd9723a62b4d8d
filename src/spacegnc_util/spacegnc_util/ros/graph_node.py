"""The base class of every spacegnc node: rclpy's ``Node`` with QoS event handlers opt-in.

rclpy gives every publisher and subscription a default handler for incompatible-QoS (and
incompatible-type) events: one waitable each, which the executor rebuilds, waits on and polls
on every pass. A graph node has ten or more endpoints and passes several times a tick, so these
idle handlers cost about a third of each callback (``benchmarks/graph_episode.py``). Here an
endpoint gets event handlers only when its caller asks for them (``announce_alive``'s
matched event does); the QoS of the episode graph is fixed in ``qos.py``, so there is nothing
for the default ones to warn about.
"""

from __future__ import annotations

from collections.abc import Callable

from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.subscription import Subscription
from rclpy.time_source import TimeSource
from rosgraph_msgs.msg import Clock

from .conversions import NS, MessageRejected
from .rejections import Rejections

#: The first instant rclpy's ``Time.to_msg`` cannot write: its ``sec`` is an int32.
TIME_LIMIT_NS = 2 ** 31 * NS


class GraphNode(Node):
    """A ``Node`` whose endpoints carry only the event handlers they are given."""

    @property
    def rejections(self) -> Rejections:
        """The node's counts of rejected (and saturated) inputs, on ``episode/status``."""
        rejections = getattr(self, '_graph_rejections', None)
        if rejections is None:
            rejections = self._graph_rejections = Rejections(self)
        return rejections

    def create_publisher(self, *args, event_callbacks: PublisherEventCallbacks | None = None,
                         **kwargs) -> Publisher:
        quiet = event_callbacks or PublisherEventCallbacks(use_default_callbacks=False)
        return super().create_publisher(*args, event_callbacks=quiet, **kwargs)

    def create_subscription(self, *args,
                            event_callbacks: SubscriptionEventCallbacks | None = None,
                            **kwargs) -> Subscription:
        quiet = event_callbacks or SubscriptionEventCallbacks(use_default_callbacks=False)
        if len(args) > 2 and isinstance(getattr(args[2], '__self__', None), TimeSource):
            args = (*args[:2], self._held_clock(args[2]), *args[3:])
        return super().create_subscription(*args, event_callbacks=quiet, **kwargs)

    def _held_clock(self, take: Callable[[Clock], None]) -> Callable[[Clock], None]:
        """The time source's ``take``, given only the clocks rclpy can hold."""
        def on_clock(msg: Clock) -> None:
            ns = msg.clock.sec * NS + msg.clock.nanosec      # wire time, since 1970
            if msg.clock.sec < 0 or ns >= TIME_LIMIT_NS:
                self.rejections.reject('/clock', MessageRejected(
                    'stamp', f'/clock: {ns} ns is not a time rclpy holds (0 to 2^31 s)'))
                return
            take(msg)
        return on_clock
