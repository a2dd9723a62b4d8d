"""Counting rejected messages: one warning per kind, counts published on ``episode/status``
(``rejected.<kind>``, and by topic, ``rejected.<topic>.<kind>``).

Also the inputs a node took but clipped to a limit (``saturated.<kind>``: the plant's efforts at
the actuator limits). The counts go out at once on the first rejection, then at most every
``PUBLISH_PERIOD`` wall seconds (the newest counts, by a one-shot timer), so that a flood of
bad messages does not become a flood of status messages.
"""

from __future__ import annotations

import time
from collections import Counter

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from .conversions import MessageRejected
from .topics import STATUS, publisher

#: Wall seconds between two status messages of rejection counts, at the most.
PUBLISH_PERIOD = 0.1


class Rejections:
    """Per-kind reject (and saturation) counter of one node."""

    def __init__(self, node: Node, period: float = PUBLISH_PERIOD) -> None:
        self._node = node
        self.counts: Counter[str] = Counter()
        self.by_topic: Counter[tuple[str, str]] = Counter()     # (topic, kind) -> count
        self.saturations: Counter[str] = Counter()
        self._status = publisher(node, STATUS)
        self._period = period
        self._published = -float('inf')       # time.monotonic() of the last status
        self._flush = None                    # the one-shot timer of the counts still due

    def reject(self, topic: str, error: MessageRejected) -> None:
        """Count, log the first of each kind, publish the counts (now or within the period)."""
        if self.counts[error.kind] == 0:
            self._node.get_logger().warning(
                f'rejecting {topic} messages ({error.kind}): {error} '
                '(logged once per kind; counts on episode/status)')
        self.counts[error.kind] += 1
        self.by_topic[topic, error.kind] += 1
        self._publish_soon()

    def saturate(self, topic: str, kind: str, detail: str) -> None:
        """Count an input clipped to its limit, log the first of each kind, publish."""
        if self.saturations[kind] == 0:
            self._node.get_logger().warning(
                f'saturating {topic} ({kind}): {detail} (logged once per kind; counts on '
                'episode/status)')
        self.saturations[kind] += 1
        self._publish_soon()

    def _publish_soon(self) -> None:
        if time.monotonic() - self._published >= self._period:
            self.publish()
        elif self._flush is None:
            # Wall time: a sim-time node's clock stands still once the episode is over.
            self._flush = self._node.create_timer(self._period, self._on_flush,
                                                  clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _on_flush(self) -> None:
        self._node.destroy_timer(self._flush)
        self._flush = None
        self.publish()

    def publish(self, level: bytes = DiagnosticStatus.OK, message: str = '') -> None:
        self._published = time.monotonic()
        status = DiagnosticStatus(level=level, name=self._node.get_name(),
                                  message=message or 'rejected messages by kind',
                                  hardware_id='spacegnc')
        status.values = [KeyValue(key=f'rejected.{kind}', value=str(count))
                         for kind, count in sorted(self.counts.items())]
        status.values += [KeyValue(key=f'rejected.{topic}.{kind}', value=str(count))
                          for (topic, kind), count in sorted(self.by_topic.items())]
        status.values += [KeyValue(key=f'saturated.{kind}', value=str(count))
                          for kind, count in sorted(self.saturations.items())]
        array = DiagnosticArray(status=[status])
        array.header.stamp = self._node.get_clock().now().to_msg()
        self._status.publish(array)
