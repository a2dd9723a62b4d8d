"""Counting rejected messages: one warning per kind, counts published on ``episode/status``."""

from __future__ import annotations

from collections import Counter

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node

from .conversions import MessageRejected
from .topics import STATUS, publisher


class Rejections:
    """Per-kind reject counter of one node."""

    def __init__(self, node: Node) -> None:
        self._node = node
        self.counts: Counter[str] = Counter()
        self._status = publisher(node, STATUS)

    def reject(self, topic: str, error: MessageRejected) -> None:
        """Count, log the first of each kind, publish the counts."""
        if self.counts[error.kind] == 0:
            self._node.get_logger().warning(
                f'rejecting {topic} messages ({error.kind}): {error} '
                '(logged once per kind; counts on episode/status)')
        self.counts[error.kind] += 1
        self.publish()

    def publish(self, level: bytes = DiagnosticStatus.OK, message: str = '') -> None:
        status = DiagnosticStatus(level=level, name=self._node.get_name(),
                                  message=message or 'rejected messages by kind',
                                  hardware_id='spacegnc')
        status.values = [KeyValue(key=f'rejected.{kind}', value=str(count))
                         for kind, count in sorted(self.counts.items())]
        array = DiagnosticArray(status=[status])
        array.header.stamp = self._node.get_clock().now().to_msg()
        self._status.publish(array)
