"""Trusted inputs: a node takes a topic's messages from the publisher the contract names only;
the rest is counted (``rejected.untrusted``), logged once per publisher, never deserialised."""

import os
from collections import Counter

import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.executors import SingleThreadedExecutor
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from spacegnc_util.ros import topics as T
from spacegnc_util.ros import trusted as trusted_module
from spacegnc_util.ros.graph_node import GraphNode
from spacegnc_util.ros.spinning import spin_until
from spacegnc_util.ros.topics import Topic
from spacegnc_util.ros.trusted import TrustedInputs


class FakeRejections:
    def __init__(self):
        self.counts = Counter()
        self.reasons = []

    def reject(self, topic, error):
        self.counts[error.kind] += 1
        self.reasons.append(str(error))


@pytest.fixture
def ros():
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=120 + os.getpid() % 11)
    executor = SingleThreadedExecutor(context=context)
    nodes = []

    def node(name, cls=GraphNode):
        made = cls(name, context=context)
        executor.add_node(made)
        nodes.append(made)
        return made

    yield node, lambda condition, timeout=10.0: spin_until(executor, condition, timeout)
    executor.shutdown()
    for made in nodes:
        made.destroy_node()
    rclpy.try_shutdown(context=context)


def effort(value):
    return JointState(name=['a'], effort=[value])


def test_only_the_contracts_publisher_gets_through(ros):
    node, spin = ros
    plant = node('plant_sim')
    rejections, got = FakeRejections(), []
    sub = TrustedInputs(plant, rejections).subscription(T.JOINT_EFFORT, got.append)
    controller, intruder = node('ctc_controller'), node('intruder')
    good, bad = T.publisher(controller, T.JOINT_EFFORT), T.publisher(intruder, T.JOINT_EFFORT)
    assert spin(lambda: sub.get_publisher_count() == 2)
    for i in range(300):
        bad.publish(effort(1e30))
        if i % 100 == 0:
            good.publish(effort(float(i)))
    assert spin(lambda: len(got) == 3 and rejections.counts['untrusted'] == 300)
    assert [msg.effort[0] for msg in got] == [0.0, 100.0, 200.0]
    assert all('publisher of node /intruder, not of ctc_controller' in reason
               for reason in rejections.reasons)


def test_untrusted_messages_are_never_deserialised(ros, monkeypatch):
    node, spin = ros
    plant = node('plant_sim')
    rejections, got = FakeRejections(), []
    deserialised = []

    def counting(data, msg_type):
        deserialised.append(msg_type)
        return deserialize_message(data, msg_type)

    monkeypatch.setattr(trusted_module, 'deserialize_message', counting)
    sub = TrustedInputs(plant, rejections).subscription(T.JOINT_EFFORT, got.append)
    intruder = node('intruder')
    bad = T.publisher(intruder, T.JOINT_EFFORT)
    assert spin(lambda: sub.get_publisher_count() == 1)
    for _ in range(50):
        bad.publish(effort(1.0))
    assert spin(lambda: rejections.counts['untrusted'] == 50)
    assert not got and not deserialised


def test_a_reader_of_one_node_drops_the_others_uncounted_and_unread(ros, monkeypatch):
    """``count=False``: a reader of one node's status (a test's) among everyone's."""
    node, spin = ros
    reader = node('reader')
    rejections, got, deserialised = FakeRejections(), [], []

    def counting(data, msg_type):
        deserialised.append(msg_type)
        return deserialize_message(data, msg_type)

    monkeypatch.setattr(trusted_module, 'deserialize_message', counting)
    sub = TrustedInputs(reader, rejections).subscription(
        T.STATUS, got.append, publisher='nav_noise', count=False)
    nav, other = T.publisher(node('nav_noise'), T.STATUS), T.publisher(node('x'), T.STATUS)
    assert spin(lambda: sub.get_publisher_count() == 2)
    for _ in range(20):
        other.publish(DiagnosticArray(status=[DiagnosticStatus(name='nav_noise')]))
    nav.publish(DiagnosticArray(status=[DiagnosticStatus(name='nav_noise', message='real')]))
    assert spin(lambda: len(got) == 1)
    spin(lambda: False, timeout=0.3)
    assert [m.status[0].message for m in got] == ['real']
    assert not rejections.counts and len(deserialised) == 1         # only the one taken


def test_a_second_node_of_the_trusted_name_is_not_trusted(ros):
    """Node names are not authenticated: a publisher trusted first stays trusted; a node that
    takes the same name later is refused (the name is no longer unique)."""
    node, spin = ros
    controller = node('ctc_controller')
    rejections, got = FakeRejections(), []
    topic = Topic('test/commands', JointState, T.SETPOINT.qos, 'guidance')
    sub = TrustedInputs(controller, rejections).subscription(topic, got.append)
    guidance = T.publisher(node('guidance'), topic)
    assert spin(lambda: sub.get_publisher_count() == 1)
    guidance.publish(effort(1.0))
    assert spin(lambda: len(got) == 1)                 # trusted from now on
    impostor = T.publisher(node('guidance'), topic)
    assert spin(lambda: sub.get_publisher_count() == 2)
    impostor.publish(effort(2.0))
    guidance.publish(effort(3.0))
    assert spin(lambda: len(got) == 2 and rejections.counts['untrusted'] == 1)
    assert got[-1].effort[0] == 3.0
    assert 'a second node named guidance' in rejections.reasons[0]


def test_on_a_topic_every_node_publishes_only_claims_of_the_expected_node_count(ros):
    node, spin = ros
    plant = node('plant_sim')
    rejections, got = FakeRejections(), []

    def claims(msg):
        return any(status.name == 'episode_monitor' for status in msg.status)

    sub = TrustedInputs(plant, rejections).subscription(
        T.STATUS, got.append, publisher='episode_monitor', claims=claims)
    monitor, other = node('episode_monitor'), node('nav_noise')
    real, noise = T.publisher(monitor, T.STATUS), T.publisher(other, T.STATUS)
    assert spin(lambda: sub.get_publisher_count() == 2)

    def status(name, message):
        return DiagnosticArray(status=[DiagnosticStatus(name=name, message=message)])

    noise.publish(status('nav_noise', 'rejected input messages'))    # not for the plant
    noise.publish(status('episode_monitor', 'verdict: success'))      # a forged verdict
    real.publish(status('episode_monitor', 'running'))
    assert spin(lambda: len(got) == 1 and rejections.counts['untrusted'] == 1)
    spin(lambda: False, timeout=0.3)
    assert len(got) == 1 and rejections.counts['untrusted'] == 1
    assert got[0].status[0].message == 'running'


def test_every_node_topics_need_a_named_publisher(ros):
    node, _ = ros
    with pytest.raises(ValueError, match='name the one to trust'):
        TrustedInputs(node('plant_sim'), FakeRejections()).subscription(T.STATUS, print)
