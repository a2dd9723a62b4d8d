"""replay: publishes a recorded bag back, with its timing, then exits.

The ``ros2 bag play`` of this workspace. Every recorded topic gets a publisher of its type
(reliable, transient local where the recorded publishers were, history 1000), and each message's
CDR bytes go out untouched, at the wall time ``start + (log_time - first_log_time) / rate``.
``/clock``: the bag's own if it has one, otherwise one synthesised from the log times (a
``rosgraph_msgs/Clock`` before each message whose time is new); none with ``publish_clock``
false. At the end it waits (up to 5 s) until reliable subscribers have acknowledged everything,
and exits 0.

Parameters: ``bag`` (required), ``rate``, ``publish_clock``, ``delay``, ``wait_for_subscribers``.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import rclpy
from builtin_interfaces.msg import Time
from rclpy.duration import Duration
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.publisher import Publisher
from rosgraph_msgs.msg import Clock
from spacegnc_util.ros.graph_node import GraphNode
from spacegnc_util.ros.params import Param, declare
from spacegnc_util.ros.topics import CLOCK

from . import info, read_messages
from .ros import message_class, replay_qos

PARAMS = (
    Param('bag', '', 'rosbag2 directory (or .mcap file) to play (required)'),
    Param('rate', 1.0, 'playback speed: recorded time / wall time, > 0', minimum=0.0),
    Param('publish_clock', True,
          "publish /clock: the bag's, or synthesised from the log times if it has none"),
    Param('delay', 0.5, 'wall seconds between creating the publishers and the first message, '
                        'for DDS discovery to match running subscribers', minimum=0.0),
    Param('wait_for_subscribers', 0,
          'before playing (and before the delay), wait until every topic played, /clock '
          'included, has this many subscribers', minimum=0),
)
ACK_TIMEOUT = 5.0   # s, at the end, for reliable subscribers to acknowledge the last messages


class ReplayNode(GraphNode):
    """Publishes one bag's messages with their recorded timing."""

    def __init__(self, **kwargs) -> None:
        super().__init__('replay', **kwargs)
        params = declare(self, PARAMS)
        if not params['bag']:
            raise ValueError('bag: the bag to play is required (-p bag:=DIR)')
        if not (math.isfinite(params['rate']) and params['rate'] > 0):
            raise ValueError(f'rate: must be > 0, got {params["rate"]}')
        self._bag = Path(params['bag'])
        self._rate = float(params['rate'])
        self._delay = float(params['delay'])
        self._min_subscribers = int(params['wait_for_subscribers'])
        self._info = info(self._bag)
        self._outputs: dict[str, Publisher] = {}
        for topic in self._info.topics:
            if topic.name == CLOCK.name and not params['publish_clock']:
                continue
            try:
                msg_type = message_class(topic.type)
            except ValueError as exc:
                self.get_logger().error(f'not replaying {topic.name}: {exc}')
                continue
            self._outputs[topic.name] = self.create_publisher(
                msg_type, topic.name, replay_qos(topic.offered_qos_profiles))
        self._clock_out = None
        if params['publish_clock'] and CLOCK.name not in self._outputs:
            self._clock_out = self.create_publisher(CLOCK.type, CLOCK.name, replay_qos(()))
        self.played = 0

    def play(self) -> None:
        """Publish every message on schedule; returns when all are out (and acknowledged).

        :raises ExternalShutdownException: if the context is shut down (SIGINT, SIGTERM).
        """
        executor = SingleThreadedExecutor(context=self.context)
        executor.add_node(self)
        try:
            self._play(executor)
        finally:
            executor.shutdown()

    def _play(self, executor: SingleThreadedExecutor) -> None:
        recorded = self._info.duration_ns / 1e9
        self.get_logger().info(
            f'playing {self._bag}: {self._info.message_count} messages on '
            f'{len(self._outputs)} topics, {recorded:.3f} s at rate {self._rate:g}')
        self._wait_for_subscribers(executor)
        self._sleep_until(executor, time.monotonic() + self._delay)
        start = time.monotonic()
        first_ns = last_clock_ns = None
        for message in read_messages(self._bag, topics=self._outputs):
            if first_ns is None:
                first_ns = message.log_time_ns
            self._sleep_until(executor, start + (message.log_time_ns - first_ns) / 1e9
                              / self._rate)
            if not self.context.ok():
                raise ExternalShutdownException()
            if self._clock_out is not None and message.log_time_ns != last_clock_ns:
                last_clock_ns = message.log_time_ns
                self._clock_out.publish(Clock(clock=_stamp(message.log_time_ns)))
            self._outputs[message.topic].publish(message.data)
            self.played += 1
        wall = time.monotonic() - start
        deadline = time.monotonic() + ACK_TIMEOUT
        for publisher in [*self._outputs.values(), self._clock_out]:
            if publisher is not None:
                left = max(0.0, deadline - time.monotonic())
                publisher.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9)))
        self.get_logger().info(f'played {self.played} messages in {wall:.3f} s wall '
                               f'({recorded:.3f} s recorded, rate {self._rate:g})')

    def _wait_for_subscribers(self, executor: SingleThreadedExecutor) -> None:
        if self._min_subscribers <= 0:
            return
        publishers = [*self._outputs.values(), *([self._clock_out] if self._clock_out else [])]
        self.get_logger().info(f'waiting for {self._min_subscribers} subscriber(s) on each of '
                               f'{sorted(p.topic_name for p in publishers)}')
        while not all(p.get_subscription_count() >= self._min_subscribers for p in publishers):
            self._sleep_until(executor, time.monotonic() + 0.05)

    def _sleep_until(self, executor: SingleThreadedExecutor, wall: float) -> None:
        """Serve the node's services until the monotonic time ``wall``."""
        while (left := wall - time.monotonic()) > 0:
            if not self.context.ok():
                raise ExternalShutdownException()
            executor.spin_once(timeout_sec=min(left, 0.1))


def _stamp(ns: int) -> Time:
    sec, nanosec = divmod(ns, 1_000_000_000)
    return Time(sec=sec, nanosec=nanosec)


def play(bag: str | Path, *, rate: float = 1.0, delay: float = 0.5, publish_clock: bool = True,
         wait_for_subscribers: int = 0) -> int:
    """Replay ``bag`` in this process (``spacegnc bag play``); the exit code, as :func:`main`."""
    return main(['replay'], parameter_overrides=[
        Parameter('bag', value=str(bag)), Parameter('rate', value=float(rate)),
        Parameter('delay', value=float(delay)), Parameter('publish_clock', value=publish_clock),
        Parameter('wait_for_subscribers', value=int(wait_for_subscribers))])


def main(args: list[str] | None = None,
         parameter_overrides: list[Parameter] | None = None) -> int:
    """Exit code: 0 once every message is out, 2 on bad parameters or bag, 130 if stopped.

    Not ``node_main.run`` (which spins until a signal): this node ends when the bag does.
    """
    rclpy.init(args=args)
    try:
        node = ReplayNode(parameter_overrides=parameter_overrides or [])
    except (ValueError, ParameterException) as exc:   # BagError is a ValueError
        rclpy.logging.get_logger('replay').fatal(str(exc))
        rclpy.try_shutdown()
        return 2
    code = 130
    try:
        node.play()
        code = 0
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return code
