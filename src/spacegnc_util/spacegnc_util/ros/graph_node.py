"""The base class of every spacegnc node: rclpy's ``Node`` with QoS event handlers opt-in.

rclpy gives every publisher and subscription a default handler for incompatible-QoS (and
incompatible-type) events: one waitable each, which the executor rebuilds, waits on and polls
on every pass. A graph node has ten or more endpoints and passes several times a tick, so these
idle handlers cost about a third of each callback (``benchmarks/graph_episode.py``). Here an
endpoint gets event handlers only when its caller asks for them (the monitor's liveliness
watch does); the QoS of the episode graph is fixed in ``qos.py``, so there is nothing for the
default ones to warn about.
"""

from __future__ import annotations

from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.subscription import Subscription


class GraphNode(Node):
    """A ``Node`` whose endpoints carry only the event handlers they are given."""

    def create_publisher(self, *args, event_callbacks: PublisherEventCallbacks | None = None,
                         **kwargs) -> Publisher:
        quiet = event_callbacks or PublisherEventCallbacks(use_default_callbacks=False)
        return super().create_publisher(*args, event_callbacks=quiet, **kwargs)

    def create_subscription(self, *args,
                            event_callbacks: SubscriptionEventCallbacks | None = None,
                            **kwargs) -> Subscription:
        quiet = event_callbacks or SubscriptionEventCallbacks(use_default_callbacks=False)
        return super().create_subscription(*args, event_callbacks=quiet, **kwargs)
