"""recorder in process: topic selection, QoS adapted to the publishers, raw bytes untouched."""

from __future__ import annotations

import os
import time

import pytest
import rclpy
from episode_bags import info, read_messages
from episode_bags.recorder_node import RecorderNode
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rclpy.serialization import deserialize_message
from rosbags.highlevel import AnyReader
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from spacegnc_util.ros.spinning import spin_until
from std_msgs.msg import String

LATCHED = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


@pytest.fixture
def graph(monkeypatch):
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    # 215..232: clear of tools/test's 1..100 and other suites' domains, and of Linux's
    # ephemeral ports (DDS ports of domain d start at 7400 + 250 d).
    rclpy.init(domain_id=215 + os.getpid() % 18)
    executor = SingleThreadedExecutor()
    nodes = []

    def add(node):
        nodes.append(node)
        executor.add_node(node)
        return node

    def spin(condition, timeout=15.0):
        return spin_until(executor, condition, timeout, step=0.02)

    yield add, spin
    executor.shutdown()
    for node in nodes:
        node.destroy_node()
    rclpy.try_shutdown()


def joints(i: int) -> JointState:
    return JointState(name=['j1'], position=[float(i)], velocity=[2.0 * i])


def test_listed_topics_and_clock_are_recorded_latched_ones_from_the_start(graph, tmp_path):
    add, spin_until = graph
    source = add(rclpy.create_node('source', namespace='/ep1'))
    states = source.create_publisher(JointState, 'servicer/joint_states', LATCHED)
    other = source.create_publisher(String, 'other', 10)
    clock = source.create_publisher(Clock, '/clock', 10)
    for i in range(20):              # before the recorder exists: kept by transient local
        states.publish(joints(i))
    bag = tmp_path / 'bag'
    recorder = add(RecorderNode(namespace='/ep1', parameter_overrides=[
        Parameter('output', value=str(bag)), Parameter('topics', value=['servicer/joint_states']),
        Parameter('chunk_size', value=2048)]))
    assert spin_until(lambda: clock.get_subscription_count() > 0
                      and states.get_subscription_count() > 0)
    for i in range(20, 50):
        states.publish(joints(i))
        other.publish(String(data='not recorded'))
        clock.publish(Clock())
    assert spin_until(lambda: recorder.counts == {'/ep1/servicer/joint_states': 50,
                                                  '/clock': 30})
    recorder.close()
    summary = info(bag)
    assert summary.complete and {t.name for t in summary.topics} == {
        '/ep1/servicer/joint_states', '/clock'}
    (offer,) = summary.topic('/ep1/servicer/joint_states').offered_qos_profiles
    assert offer['reliability'] == 'reliable' and offer['durability'] == 'transient_local'
    # The type hashes (rosbags') are those the graph reports (rosidl's).
    for topic in summary.topics:
        (endpoint,) = source.get_publishers_info_by_topic(topic.name)
        assert topic.type_hash == str(endpoint.topic_type_hash)
    received = [deserialize_message(m.data, JointState) for m in read_messages(bag)
                if m.topic == '/ep1/servicer/joint_states']
    assert [list(m.position) for m in received] == [[float(i)] for i in range(50)]
    assert [list(m.velocity) for m in received] == [[2.0 * i] for i in range(50)]
    # The raw bytes from DDS are valid CDR to an independent reader.
    with AnyReader([bag]) as reader:
        positions = [reader.deserialize(raw, c.msgtype).position[0]
                     for c, _, raw in reader.messages() if c.topic.endswith('joint_states')]
    assert positions == [float(i) for i in range(50)]


def test_every_topic_by_default_best_effort_ones_included_hidden_and_rosout_not(graph,
                                                                               tmp_path):
    add, spin_until = graph
    source = add(rclpy.create_node('source'))
    sensor = source.create_publisher(JointState, 'sensor', qos_profile_sensor_data)
    hidden = source.create_publisher(String, '_hidden/topic', 10)
    bag = tmp_path / 'all'
    recorder = add(RecorderNode(parameter_overrides=[Parameter('output', value=str(bag))]))
    assert spin_until(lambda: sensor.get_subscription_count() > 0)
    time.sleep(0.2)          # best effort: give the match a moment to settle on both sides
    for i in range(10):
        sensor.publish(joints(i))
        hidden.publish(String(data='hidden'))
        source.get_logger().info('to /rosout, excluded')
        spin_until(lambda n=i: recorder.counts.get('/sensor', 0) > n, timeout=2.0)
    assert recorder.counts.get('/sensor', 0) >= 8
    recorder.close()
    summary = info(bag)
    assert [t.name for t in summary.topics] == ['/sensor']
    (offer,) = summary.topics[0].offered_qos_profiles
    assert offer['reliability'] == 'best_effort'


def test_log_time_is_the_receive_time_on_the_node_clock_sim_time_included(graph, tmp_path):
    add, spin_until = graph
    source = add(rclpy.create_node('sim'))
    clock = source.create_publisher(Clock, '/clock', 10)
    states = source.create_publisher(JointState, 'states', 10)
    bag = tmp_path / 'sim'
    recorder = add(RecorderNode(parameter_overrides=[
        Parameter('output', value=str(bag)), Parameter('use_sim_time', value=True)]))
    assert spin_until(lambda: states.get_subscription_count() > 0
                      and clock.get_subscription_count() > 1)   # the recorder and its clock
    sim = Clock()
    sim.clock.sec = 4242
    for _ in range(50):      # until the recorder's clock has taken simulated time
        clock.publish(sim)
        if spin_until(lambda: recorder.get_clock().now().nanoseconds == 4242 * 10**9, 0.1):
            break
    states.publish(joints(1))
    assert spin_until(lambda: recorder.counts.get('/states') == 1)
    recorder.close()
    (message,) = read_messages(bag, ['/states'])
    assert message.log_time_ns == 4242 * 10**9


def test_a_missing_output_is_a_parameter_error(graph):
    with pytest.raises(ValueError, match='output'):
        RecorderNode()
    with pytest.raises(ValueError, match='topics'):
        RecorderNode(parameter_overrides=[Parameter('output', value='/tmp/x'),
                                          Parameter('topics', value=[1, 2])])
