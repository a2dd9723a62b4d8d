"""What the hostile-input tests and the fuzzer share: a quiet domain, an episode graph run in a
thread, and a client node on its domain that reads what the graph says.

The client believes only the topic contract's publishers (``spacegnc_util.ros.trusted``): each
node's counts from that node's ``episode/status`` publishers, the clock from the plant's. What
the client (or any other process) sends on those topics itself is never read back as the
graph's.
"""

from __future__ import annotations

import threading
import time
from collections import Counter, defaultdict
from collections.abc import Callable, Iterable
from dataclasses import replace

import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from episode_loop.graph import EpisodeGraph, GraphResult, fresh_domain_id
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import ns_from_stamp
from spacegnc_util.ros.rejections import Rejections
from spacegnc_util.ros.topics import Topic
from spacegnc_util.ros.trusted import TrustedInputs

#: The nodes of a motion-synchronisation episode graph, whose status the client reads.
EPISODE_NODES = ('plant_sim', 'target_sim', 'nav_noise', 'guidance', 'ctc_controller',
                 'episode_monitor', 'state_publisher')
#: The newest tick only: a client that sends at the plant's tick must not work through a
#: backlog of old ones.
NEWEST = QoSProfile(reliability=ReliabilityPolicy.BEST_EFFORT, history=HistoryPolicy.KEEP_LAST,
                    depth=1)


def quiet_domain_id(listen: float = 1.5, tries: int = 10) -> int:
    """A fresh ROS_DOMAIN_ID on which no participant answers now.

    Other graphs run beside this one on the same host (``fresh_domain_id`` draws at random): one
    on the same domain mixes two episodes' messages (seen: another episode's stamps rejected by
    guidance, a ``lost_node`` verdict at start).
    """
    for _ in range(tries):
        domain_id = fresh_domain_id()
        context = rclpy.Context()
        rclpy.init(context=context, domain_id=domain_id)
        node = rclpy.create_node('domain_probe', context=context)
        try:
            deadline = time.monotonic() + listen
            while len(node.get_node_names()) <= 1 and time.monotonic() < deadline:
                time.sleep(0.05)
            if len(node.get_node_names()) <= 1:
                return domain_id
        finally:
            node.destroy_node()
            rclpy.try_shutdown(context=context)
    pytest.fail(f'no quiet ROS_DOMAIN_ID in {tries} tries')


class EpisodeRun:
    """``graph.run(timeout)`` in a thread, so that a client can act on the graph meanwhile."""

    def __init__(self, graph: EpisodeGraph, timeout: float) -> None:
        self.graph = graph
        self._outcome: dict[str, GraphResult] = {}
        self._thread = threading.Thread(
            target=lambda: self._outcome.setdefault('r', graph.run(timeout=timeout)))
        self._thread.start()

    def ended(self) -> str:
        """Why the episode is over ('' while it runs)."""
        if self._thread.is_alive():
            return ''
        run = self._outcome.get('r')
        if run is None:
            return 'graph.run raised'
        if run.result is None:
            return run.cause or 'no verdict'
        return run.cause or f'verdict: {run.result.get("cause") or "success"}'

    def join(self, timeout: float) -> GraphResult | None:
        """The outcome once the run is over; None if it is not by ``timeout``."""
        self._thread.join(timeout=timeout)
        return self._outcome.get('r')


class GraphClient:
    """A node on a graph's domain that is none of the graph's: it reads each of ``nodes``'
    counts (``rejected.*``, ``saturated.*``) and the newest tick of ``clock``, and calls
    :attr:`on_clock` with it."""

    def __init__(self, domain_id: int, name: str, nodes: Iterable[str] = EPISODE_NODES,
                 clock: Topic = T.CLOCK) -> None:
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.counts: dict[str, Counter[str]] = defaultdict(Counter)   # node -> key -> count
        self.clock_ns = -1
        self.on_clock: Callable[[int], None] | None = None
        # What the others send is dropped, uncounted and unread.
        trusted = TrustedInputs(self.node, Rejections(self.node))
        for publisher in nodes:
            trusted.subscription(T.STATUS, self._on_status, publisher=publisher, count=False)
        trusted.subscription(replace(clock, qos=NEWEST), self._on_clock, count=False)

    def _on_status(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            for item in status.values:
                if item.key.startswith(('rejected.', 'saturated.')):
                    counts = self.counts[status.name]
                    counts[item.key] = max(counts[item.key], int(item.value))

    def _on_clock(self, msg: Clock) -> None:
        self.clock_ns = ns_from_stamp(msg.clock)
        if self.on_clock is not None:
            self.on_clock(self.clock_ns)

    def count(self, node: str, kind: str) -> int:
        """``rejected.<kind>`` of ``node``, as far as it has said."""
        return self.counts[node][f'rejected.{kind}']

    def spin_until(self, condition: Callable[[], bool], deadline: float, what: str,
                   ended: Callable[[], str], step: float = 0.01) -> None:
        """Spin until ``condition()``; fail if the episode ends or ``deadline`` passes first."""
        while not condition():
            assert not ended(), f'the episode ended ({ended()}) before {what}'
            assert time.monotonic() < deadline, f'timed out waiting for {what}'
            self.executor.spin_once(timeout_sec=step)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
