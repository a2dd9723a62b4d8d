"""foxglove_bridge: every topic of the graph, live, to the Foxglove app over its WebSocket
protocol (``foxglove-sdk``), without ROS installed.

What ``foxglove_bridge`` does on a ROS install, on this workspace's pip ROS: the recorder's
discovery and raw subscriptions (:class:`~episode_bags.recorder_node.RecorderNode`), with a
WebSocket server in place of the bag. Each topic is a channel with its ``ros2msg`` schema (the
one the bags carry, :func:`~episode_bags.msgdefs.message_definition`) and ``cdr`` encoding, and
each message goes out as its CDR bytes, untouched, at its receive time on the node's clock, so
the app decodes it as it decodes a bag (the shipped layout, ``episode_loop/viz``, opens on
both). Connect the app to ``ws://HOST:PORT`` (*Open connection → Foxglove WebSocket*).

Parameters: ``host`` (``127.0.0.1``), ``port`` (8765; 0: any free one, logged), ``topics``,
``exclude`` (as the recorder's).
"""

from __future__ import annotations

import foxglove
from spacegnc_util.ros.node_main import run
from spacegnc_util.ros.params import Param

from .msgdefs import message_definition
from .recorder_node import RecorderNode

PARAMS = (
    Param('host', '127.0.0.1', 'address the WebSocket server binds to (0.0.0.0: every one)'),
    Param('port', 8765, 'TCP port of the WebSocket server (0: any free one)', 0, 65535),
)


class FoxgloveSink:
    """The recorder's sink interface (``add_topic``, ``write``, ``counts``), on a Foxglove
    WebSocket server."""

    def __init__(self, host: str, port: int) -> None:
        self._context = foxglove.Context()
        try:
            self._server = foxglove.start_server(name='spacegnc', host=host, port=port,
                                                 context=self._context)
        except Exception as exc:          # the SDK raises its own error types (port in use)
            raise ValueError(f'port: cannot serve on {host}:{port}: {exc}') from None
        self.path = f'ws://{host}:{self._server.port}'
        self._channels: dict[str, foxglove.Channel] = {}
        self.counts: dict[str, int] = {}
        self.failed = False

    @property
    def port(self) -> int:
        return self._server.port

    def add_topic(self, topic: str, type_name: str, **_metadata: object) -> None:
        schema = foxglove.Schema(name=type_name, encoding='ros2msg',
                                 data=message_definition(type_name).encode())
        self._channels[topic] = foxglove.Channel(topic, message_encoding='cdr', schema=schema,
                                                 context=self._context)
        self.counts[topic] = 0

    def write(self, topic: str, data: bytes, log_ns: int, _publish_ns: int) -> None:
        self._channels[topic].log(bytes(data), log_time=log_ns)
        self.counts[topic] += 1

    def close(self) -> str:
        self._server.stop()
        return f'served {sum(self.counts.values())} messages on {len(self.counts)} topics'


class FoxgloveBridgeNode(RecorderNode):
    """The graph's topics, live, to Foxglove."""

    NAME = 'foxglove_bridge'
    PARAMS = PARAMS

    def _open(self, params: dict) -> FoxgloveSink:
        return FoxgloveSink(params['host'], params['port'])

    def close(self) -> str:
        if getattr(self, '_closed', False):
            return ''
        self._closed = True
        return self._writer.close()


def main(args: list[str] | None = None) -> None:
    run(FoxgloveBridgeNode, 'foxglove_bridge', args)
