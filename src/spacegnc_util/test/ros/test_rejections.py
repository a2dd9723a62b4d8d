"""Rejection and saturation counts: on episode/status at once, then at most every period, so a
flood of bad messages is not a flood of status messages; the last status has every count."""

import os

import rclpy
from rclpy.executors import SingleThreadedExecutor
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import MessageRejected
from spacegnc_util.ros.graph_node import GraphNode
from spacegnc_util.ros.rejections import Rejections
from spacegnc_util.ros.spinning import spin_until


def test_a_flood_of_rejections_is_a_few_status_messages_with_every_count():
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=120 + os.getpid() % 11)
    try:
        node = GraphNode('plant_sim', context=context)
        listener = GraphNode('listener', context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        executor.add_node(listener)
        statuses = []
        T.subscription(listener, T.STATUS, statuses.append)
        rejections = Rejections(node, period=0.2)
        assert spin_until(executor, lambda: listener.count_publishers(T.STATUS.name) == 1)
        for _ in range(1000):
            rejections.reject('control/joint_effort', MessageRejected('untrusted', 'not yours'))
        rejections.saturate('control/base_wrench', 'base_force', '1e30 beyond +-100')

        def last(key):
            values = [v.value for m in statuses[-1:] for s in m.status for v in s.values
                      if v.key == key]
            return int(values[0]) if values else 0

        assert spin_until(executor, lambda: last('rejected.untrusted') == 1000
                          and last('saturated.base_force') == 1, timeout=5.0)
        spin_until(executor, lambda: False, timeout=0.5)
        assert len(statuses) == 2                   # the first at once, the rest 0.2 s later
        executor.shutdown()
        node.destroy_node()
        listener.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
