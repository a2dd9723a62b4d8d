"""A message rclpy cannot take (bytes that are no message of the type, as the fault matrix found
them after a node was SIGKILLed) is rejected and counted; the reading node keeps spinning."""

import os

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.graph_node import GraphNode
from spacegnc_util.ros.node_main import GuardedExecutor
from spacegnc_util.ros.spinning import spin_until
from spacegnc_util.ros.trusted import TrustedInputs


def test_an_undecodable_message_is_counted_and_the_node_lives():
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    rclpy.init(domain_id=60 + os.getpid() % 20)
    try:
        plant = GraphNode('plant_sim')           # takes the status from the monitor only
        got: list[DiagnosticArray] = []
        TrustedInputs(plant, plant.rejections).subscription(T.STATUS, got.append,
                                                            publisher='episode_monitor')
        monitor = rclpy.create_node('episode_monitor')
        status = T.publisher(monitor, T.STATUS)
        executor = GuardedExecutor()
        executor.add_node(plant)
        executor.add_node(monitor)
        assert spin_until(executor, lambda: status.get_subscription_count() >= 1)
        status.publish(DiagnosticArray())
        assert spin_until(executor, lambda: len(got) == 1)      # the publisher is trusted
        # CDR: the encapsulation, a stamp, then a frame_id longer than the bytes that follow.
        status.publish(b'\x00\x01\x00\x00' + bytes(8) + b'\xff\xff\xff\x7f')
        assert spin_until(executor, lambda: plant.rejections.counts['undecodable'] == 1)
        status.publish(DiagnosticArray())
        assert spin_until(executor, lambda: len(got) == 2)      # still taking the rest
        executor.shutdown()
    finally:
        rclpy.try_shutdown()
