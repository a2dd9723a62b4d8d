"""The plant's start gate: the recorder must listen to every published topic first."""

import os
import time

import rclpy
from rclpy.qos import QoSProfile
from spacegnc_util.ros.recorder_gate import recorder_listens
from std_msgs.msg import Empty


def _eventually(condition, timeout=10.0) -> bool:
    deadline = time.monotonic() + timeout
    while not condition() and time.monotonic() < deadline:
        time.sleep(0.05)
    return condition()


def test_the_gate_opens_once_the_recorder_subscribes_to_every_published_topic():
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=160 + os.getpid() % 50)
    try:
        plant = rclpy.create_node('plant', context=context)
        recorder = rclpy.create_node('recorder', context=context)
        qos = QoSProfile(depth=1)
        plant.create_publisher(Empty, 'servicer/state', qos)
        plant.create_publisher(Empty, 'target/state', qos)
        plant.create_subscription(Empty, 'control/effort', lambda _: None, qos)  # no publisher
        assert recorder_listens(plant, '')                  # no recorder: nothing to wait for
        assert _eventually(lambda: plant.count_publishers('target/state') == 1)
        assert not recorder_listens(plant, 'recorder')
        recorder.create_subscription(Empty, 'servicer/state', lambda _: None, qos)
        time.sleep(0.5)
        assert not recorder_listens(plant, 'recorder')      # target/state still unheard
        recorder.create_subscription(Empty, 'target/state', lambda _: None, qos)
        assert _eventually(lambda: recorder_listens(plant, 'recorder'))
    finally:
        rclpy.shutdown(context=context)
