"""recorder: every topic (or the listed ones) to a rosbag2 directory with MCAP storage.

The ``ros2 bag record`` of this workspace. It subscribes to each topic as soon as a publisher
of it (other than this node) is discovered (checked every 0.5 s), with the message type the
graph reports and ``raw=True``, and writes each message's CDR bytes untouched, stamped with the
time it was received on the node's clock (simulated time under ``use_sim_time``). ``/clock`` is
always recorded. The subscription QoS is adapted to the publishers (reliable if they all are,
transient local if they all are) with a history of 1000, so that nothing is dropped.

On SIGINT or SIGTERM (rclpy's signal handling turns both into a shutdown of the context, and
spinning ends) ``destroy_node`` writes the last chunk, the summary, the footer and
``metadata.yaml``, and logs what was written. A SIGKILL loses only the chunk in progress (see
:mod:`episode_bags.writer`). A write that fails (the disk full) ends the recorder with exit code
1 and one fatal line naming the bag and how many messages its complete chunks hold, all of
them readable.

Parameters: ``output`` (required), ``topics``, ``exclude``, ``chunk_size``, ``compression``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NoReturn

import rclpy
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.clock import Clock, ClockType
from rclpy.exceptions import ParameterException
from rclpy.topic_endpoint_info import TopicEndpointInfo
from spacegnc_util.ros.conversions import EPOCH_NS
from spacegnc_util.ros.graph_node import GraphNode
from spacegnc_util.ros.node_main import run
from spacegnc_util.ros.params import Param, declare
from spacegnc_util.ros.topics import CLOCK

from . import BagWriter
from .ros import message_class, qos_to_dict, recording_qos
from .summary import BagError
from .writer import COMPRESSIONS, DEFAULT_CHUNK_SIZE

DISCOVERY_PERIOD = 0.5  # s, wall clock: discovery goes on while simulated time is paused

PARAMS = (
    Param('output', '', 'bag directory to create (required; must not exist or be empty)'),
    Param('chunk_size', DEFAULT_CHUNK_SIZE,
          'uncompressed bytes per MCAP chunk: the most a crash can lose', minimum=1024),
    Param('compression', 'zstd', 'chunk compression', choices=tuple(COMPRESSIONS)),
)
# String arrays are declared by hand: an empty default ([]) would make rclpy type them as byte
# arrays, and '[]' from the command line or a YAML file arrives untyped.
ARRAY_PARAMS = (
    ('topics', (), 'topics to record, relative names resolved in the node namespace; '
                   '[] = every topic discovered (hidden ones excepted); /clock is always added'),
    ('exclude', ('/rosout', '/parameter_events'), 'topics never recorded'),
)


class RecorderNode(GraphNode):
    """Records discovered topics, raw, to one bag (a subclass may give another sink:
    :attr:`NAME`, :attr:`PARAMS` and :meth:`_open`)."""

    NAME = 'recorder'
    PARAMS = PARAMS

    def __init__(self, **kwargs) -> None:
        super().__init__(self.NAME, **kwargs)
        try:
            params = declare(self, self.PARAMS)
        except ParameterException as exc:   # out of range: bad configuration, like the rest
            raise ValueError(str(exc)) from None
        params.update({name: self._declare_strings(name, default, text)
                       for name, default, text in ARRAY_PARAMS})
        topics = {self.resolve_topic_name(t) for t in params['topics']}
        self._wanted = topics | {CLOCK.name} if topics else None
        self._exclude = {self.resolve_topic_name(t) for t in params['exclude']} - {CLOCK.name}
        self._writer = self._open(params)
        self._recording: dict[str, object] = {}
        self._skipped: set[str] = set()
        self.get_logger().info(
            f'recording {"every topic" if self._wanted is None else sorted(self._wanted)} '
            f'to {self._writer.path}')
        self._on_discovery()
        self.create_timer(DISCOVERY_PERIOD, self._on_discovery,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _open(self, params: dict) -> BagWriter:
        """The sink the messages go to: a bag."""
        if not params['output']:
            raise ValueError('output: the bag directory is required (-p output:=DIR)')
        return BagWriter(params['output'], chunk_size=params['chunk_size'],
                         compression=params['compression'])

    def _declare_strings(self, name: str, default: tuple[str, ...], text: str) -> list[str]:
        descriptor = ParameterDescriptor(description=text, dynamic_typing=True)
        value = self.declare_parameter(name, list(default), descriptor).value
        value = [] if value is None else value
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise ValueError(f'{name}: must be a list of topic names, got {value!r}')
        return value

    def _on_discovery(self) -> None:
        for topic, types in self.get_topic_names_and_types():
            if topic in self._recording or topic in self._skipped or not self._wants(topic):
                continue
            me = (self.get_name(), self.get_namespace())
            publishers = [p for p in self.get_publishers_info_by_topic(topic)
                          if (p.node_name, p.node_namespace) != me]
            if publishers:     # nothing to record yet from subscribers alone, or from ourselves
                self._subscribe(topic, types, publishers)

    def _wants(self, topic: str) -> bool:
        if topic in self._exclude:
            return False
        if self._wanted is not None:
            return topic in self._wanted
        return not any(part.startswith('_') for part in topic.split('/'))  # hidden topics

    def _subscribe(self, topic: str, types: list[str],
                   publishers: list[TopicEndpointInfo]) -> None:
        type_name = types[0]
        if len(types) > 1:
            self.get_logger().warning(f'{topic} has several types {types}: recording {type_name}')
        try:
            msg_type = message_class(type_name)
        except ValueError as exc:
            self.get_logger().error(f'not recording {topic}: {exc}')
            self._skipped.add(topic)
            return
        try:
            self._writer.add_topic(topic, type_name,
                                   offered_qos_profiles=[qos_to_dict(p.qos_profile)
                                                         for p in publishers])
        except BagError as exc:
            self._stopped(exc)
        self._recording[topic] = self.create_subscription(
            msg_type, topic, self._on_message(topic), recording_qos(publishers), raw=True)
        self.get_logger().info(f'recording {topic} ({type_name})')

    def _on_message(self, topic: str) -> Callable[[bytes, dict], None]:
        """The callback of one topic: rclpy passes the CDR bytes and the message info."""
        write, clock = self._writer.write, self.get_clock()

        def _on_message(data: bytes, info: dict) -> None:
            # Under sim time the clock reads 0 until the first /clock: what comes before it
            # (robot_description, tf_static) belongs to the episode's start.
            try:
                write(topic, data, clock.now().nanoseconds or EPOCH_NS, info['source_timestamp'])
            except BagError as exc:
                self._stopped(exc)

        return _on_message

    def _stopped(self, exc: BagError) -> NoReturn:
        """The bag cannot be written any more (the disk is full): say so on one line, end."""
        self.get_logger().fatal(str(exc))
        raise SystemExit(1) from None

    @property
    def counts(self) -> dict[str, int]:
        """Messages recorded per topic."""
        return self._writer.counts

    def close(self) -> str:
        """Finish the bag (last chunk, summary, footer, ``metadata.yaml``); a one-line report.

        Idempotent; :meth:`destroy_node` calls it, so however spinning ends the bag is closed.
        """
        if self._writer.failed:            # said once, when it failed
            return ''
        summary = self._writer.close()
        counts = ', '.join(f'{t.name} {t.count}' for t in summary.topics)
        return (f'wrote {summary.path}: {summary.message_count} messages on '
                f'{len(summary.topics)} topics over {summary.duration_ns / 1e9:.3f} s'
                + (f' ({counts})' if counts else ''))

    def destroy_node(self) -> None:
        report = self.close() if hasattr(self, '_writer') else ''
        logger = self.get_logger().name
        super().destroy_node()
        # Logged once the node is gone: after SIGINT/SIGTERM the context is already shut down,
        # and a node's logger would fail to publish the line to /rosout (the console gets it).
        if report:
            rclpy.logging.get_logger(logger).info(report)


def main(args: list[str] | None = None) -> None:
    run(RecorderNode, 'recorder', args)
