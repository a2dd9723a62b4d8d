"""nav_noise in process: one output per input with its stamp, rejections counted per kind.

Each test runs the node and a probe node in their own rclpy context on a private
ROS_DOMAIN_ID (set before rclpy.init), with discovery kept on this host.
"""

import itertools
import math
import os
import time
from collections.abc import Callable, Iterator

import numpy as np
import pytest
import rclpy
import yaml
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from navigation.core.measurement import (
    AttitudeNoise,
    ChannelNoise,
    NavNoise,
    NavNoiseConfig,
)
from navigation.nav_noise_node import NavNoiseNode
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState
from spacegnc_util.core.dataclass_io import to_dict
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import NS, ns_from_stamp, stamp_from_ns

NAMES = ['joint_1', 'joint_2', 'joint_3']
Q = [0.1, -0.2, 0.3]
QD = [0.01, 0.0, -0.03]
POSE = [1.0, -2.0, 3.5, 0.18257418583505536, 0.3651483716701107, 0.5477225575051661,
        0.7302967433402214]
TWIST = [0.1, 0.2, -0.3, 0.01, -0.02, 0.03]
_DOMAINS = itertools.count()
INPUTS = {topic.name: topic for topic in (T.JOINT_STATES, T.BASE_ODOM, T.TARGET_ODOM,
                                         T.GRASP_POSE)}


def joint_state(ns: int, names=NAMES, q=Q, qd=QD) -> JointState:
    msg = JointState(name=list(names), position=list(q), velocity=list(qd))
    msg.header.stamp = stamp_from_ns(ns)
    return msg


def odometry(ns: int, child: str = 'base', pose=POSE, twist=TWIST) -> Odometry:
    msg = Odometry(child_frame_id=child)
    msg.header.stamp = stamp_from_ns(ns)
    msg.header.frame_id = 'world'
    p, o = msg.pose.pose.position, msg.pose.pose.orientation
    p.x, p.y, p.z, o.x, o.y, o.z, o.w = pose
    lin, ang = msg.twist.twist.linear, msg.twist.twist.angular
    lin.x, lin.y, lin.z, ang.x, ang.y, ang.z = twist
    return msg


def goal(ns: int, pose=POSE) -> PoseStamped:
    msg = PoseStamped()
    msg.header.stamp = stamp_from_ns(ns)
    msg.header.frame_id = 'world'
    p, o = msg.pose.position, msg.pose.orientation
    p.x, p.y, p.z, o.x, o.y, o.z, o.w = pose
    return msg


def pose_of(pose) -> list[float]:
    p, o = pose.position, pose.orientation
    return [p.x, p.y, p.z, o.x, o.y, o.z, o.w]


def twist_of(twist) -> list[float]:
    return [twist.linear.x, twist.linear.y, twist.linear.z,
            twist.angular.x, twist.angular.y, twist.angular.z]


class Graph:
    """nav_noise plus a probe publishing its inputs and recording its outputs."""

    def __init__(self, context: rclpy.Context, parameters: list[Parameter]) -> None:
        self.nav = NavNoiseNode(context=context, parameter_overrides=parameters)
        self.probe = Node('probe', context=context)
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.nav)
        self.executor.add_node(self.probe)
        self.pub = {name: T.publisher(self.probe, topic) for name, topic in INPUTS.items()}
        self.out: dict[str, list] = {name: [] for name in INPUTS}
        for name, topic in INPUTS.items():
            T.subscription(self.probe, T.measured(topic), self.out[name].append)
        self.status: list[DiagnosticArray] = []
        T.subscription(self.probe, T.STATUS, self.status.append)
        self.spin_until(lambda: all(p.get_subscription_count() for p in self.pub.values())
                        and self.nav.count_subscribers(T.STATUS.name) > 0
                        and all(self.nav.count_subscribers(T.measured(t).name)
                                for t in INPUTS.values()))

    def spin_until(self, done: Callable[[], bool], timeout: float = 10.0) -> None:
        end = time.monotonic() + timeout
        while not done():
            assert time.monotonic() < end, 'timed out'
            self.executor.spin_once(timeout_sec=0.01)

    def send(self, topic: str, msg) -> None:
        self.pub[topic].publish(msg)

    def exchange(self, topic: str, msg):
        """Publish ``msg`` and return the one output it causes."""
        n = len(self.out[topic])
        self.send(topic, msg)
        self.spin_until(lambda: len(self.out[topic]) > n)
        return self.out[topic][-1]

    def rejected(self) -> dict[str, int]:
        return {kv.key: int(kv.value) for kv in self.status[-1].status[0].values}

    def reject(self, topic: str, msg, key: str) -> None:
        """Publish a bad ``msg``; wait for ``key``'s count to go up on episode/status."""
        before = self.rejected().get(key, 0) if self.status else 0
        self.send(topic, msg)
        self.spin_until(lambda: bool(self.status) and self.rejected().get(key, 0) > before)


@pytest.fixture
def make_graph(monkeypatch, tmp_path) -> Iterator[Callable[..., Graph]]:
    monkeypatch.setenv('ROS_DOMAIN_ID', str(150 + (os.getpid() + next(_DOMAINS)) % 80))
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    context = rclpy.Context()
    rclpy.init(context=context)
    graphs: list[Graph] = []

    def make(config: NavNoiseConfig | None = None, seed: int = 0) -> Graph:
        path = ''
        if config is not None:
            path = str(tmp_path / 'nav_noise_config.yaml')
            with open(path, 'w') as file:
                yaml.safe_dump(to_dict(config), file)
        graphs.append(Graph(context, [Parameter('config_file', value=path),
                                      Parameter('seed', value=seed)]))
        return graphs[-1]

    yield make
    for graph in graphs:
        graph.executor.shutdown()
        graph.probe.destroy_node()
        graph.nav.destroy_node()
    rclpy.try_shutdown(context=context)


def test_perfect_navigation_passes_every_message_through_exactly(make_graph):
    graph = make_graph()
    for k in (1, 2):
        ns = k * NS // 100
        out = graph.exchange(T.JOINT_STATES.name, joint_state(ns))
        assert ns_from_stamp(out.header.stamp) == ns
        assert (out.name, list(out.position), list(out.velocity)) == (NAMES, Q, QD)
        for topic, child in ((T.BASE_ODOM.name, 'base'), (T.TARGET_ODOM.name, 'target')):
            out = graph.exchange(topic, odometry(ns, child))
            assert ns_from_stamp(out.header.stamp) == ns
            assert (out.header.frame_id, out.child_frame_id) == ('world', child)
            assert pose_of(out.pose.pose) == POSE and twist_of(out.twist.twist) == TWIST
            assert not np.any(out.pose.covariance) and not np.any(out.twist.covariance)
        out = graph.exchange(T.GRASP_POSE.name, goal(ns))
        assert ns_from_stamp(out.header.stamp) == ns and out.header.frame_id == 'world'
        assert pose_of(out.pose) == POSE
    # joints reordered but the same set: accepted, reported in the first message's order
    out = graph.exchange(T.JOINT_STATES.name,
                         joint_state(3 * NS // 100, NAMES[::-1], Q[::-1], QD[::-1]))
    assert (out.name, list(out.position)) == (NAMES, Q)
    assert not graph.status


NOISY = NavNoiseConfig(
    servicer_period=0.01, target_period=0.1,
    joint_position=ChannelNoise(sigma=0.01, quantization=1e-3),
    joint_velocity=ChannelNoise(sigma=0.02, bias_sigma=0.01),
    base_position=ChannelNoise(sigma=0.05),
    base_attitude=AttitudeNoise(sigma=0.01),
    base_linear_velocity=ChannelNoise(sigma=0.003),
    base_angular_velocity=ChannelNoise(sigma=0.004),
    target_position=ChannelNoise(sigma=0.02, quantization=0.01),
    target_attitude=AttitudeNoise(sigma=0.02),
    target_linear_velocity=ChannelNoise(sigma=0.005),
    target_angular_velocity=ChannelNoise(sigma=0.006),
    goal_position=ChannelNoise(sigma=0.02),
    goal_attitude=AttitudeNoise(sigma=0.03),
)


def test_noisy_navigation_matches_the_core_with_the_same_seed(make_graph):
    graph = make_graph(NOISY, seed=11)
    core = NavNoise(NOISY, 11)
    for k in (1, 2, 3):
        ns = k * NS // 100
        out = graph.exchange(T.JOINT_STATES.name, joint_state(ns))
        q, qd = core.measure_joints(Q, QD)
        assert ns_from_stamp(out.header.stamp) == ns
        assert list(out.position) == q.tolist() and list(out.velocity) == qd.tolist()
        assert list(out.position) != Q
        out = graph.exchange(T.BASE_ODOM.name, odometry(ns))
        pose, twist = core.measure_base(POSE, TWIST)
        assert ns_from_stamp(out.header.stamp) == ns and out.child_frame_id == 'base'
        assert pose_of(out.pose.pose) == pose.tolist() and twist_of(out.twist.twist) == \
            twist.tolist()
        assert pose_of(out.pose.pose) != POSE
        assert math.isclose(np.linalg.norm(pose[3:]), 1.0, abs_tol=1e-15)
    tgt = graph.exchange(T.TARGET_ODOM.name, odometry(NS // 10, 'target'))
    assert pose_of(tgt.pose.pose) != POSE and twist_of(tgt.twist.twist) != TWIST
    out = graph.exchange(T.GRASP_POSE.name, goal(NS // 10))
    assert pose_of(out.pose) == core.measure_goal(POSE).tolist()
    # covariance: diagonal of sigma^2 (+ quantization^2 / 12), row-major 6x6
    base_pose_cov = np.reshape(graph.out[T.BASE_ODOM.name][-1].pose.covariance, (6, 6))
    np.testing.assert_allclose(np.diag(base_pose_cov), [0.05 ** 2] * 3 + [0.01 ** 2] * 3)
    assert not np.any(base_pose_cov - np.diag(np.diag(base_pose_cov)))
    target_pose_cov = np.reshape(tgt.pose.covariance, (6, 6))
    np.testing.assert_allclose(np.diag(target_pose_cov),
                               [0.02 ** 2 + 0.01 ** 2 / 12] * 3 + [0.02 ** 2] * 3)
    np.testing.assert_allclose(np.diag(np.reshape(tgt.twist.covariance, (6, 6))),
                               [0.005 ** 2] * 3 + [0.006 ** 2] * 3)


def test_bad_messages_are_rejected_counted_and_the_next_good_one_passes(make_graph):
    graph = make_graph()
    ms = NS // 1000
    joints = T.JOINT_STATES.name
    graph.exchange(joints, joint_state(10 * ms))
    graph.reject(joints, joint_state(11 * ms, q=[0.1, math.nan, 0.3]), 'rejected.nan')
    graph.reject(joints, joint_state(12 * ms, q=[0.1, 0.2]), 'rejected.size')
    graph.reject(joints, joint_state(13 * ms, names=['joint_1', 'joint_2', 'elbow']),
                 'rejected.names')
    graph.reject(joints, joint_state(10 * ms), 'rejected.stamp')      # not newer
    graph.reject(joints, joint_state(9 * ms), 'rejected.stamp')       # older
    out = graph.exchange(joints, joint_state(14 * ms))
    assert [ns_from_stamp(m.header.stamp) for m in graph.out[joints]] == [10 * ms, 14 * ms]
    assert list(out.position) == Q
    counts = graph.rejected()
    assert {k: counts[k] for k in ('rejected.nan', 'rejected.size', 'rejected.names',
                                   'rejected.stamp')} == {
        'rejected.nan': 1, 'rejected.size': 1, 'rejected.names': 1, 'rejected.stamp': 2}
    assert counts[f'rejected.{joints}.stamp'] == 2

    base = T.BASE_ODOM.name
    graph.exchange(base, odometry(10 * ms))
    graph.reject(base, odometry(11 * ms, twist=[0.0, math.inf, 0.0, 0.0, 0.0, 0.0]),
                 f'rejected.{base}.nan')
    graph.reject(base, odometry(11 * ms, pose=[0.0] * 7), f'rejected.{base}.nan')  # |q| = 0
    graph.reject(base, odometry(10 * ms), f'rejected.{base}.stamp')
    graph.exchange(base, odometry(12 * ms))
    assert [ns_from_stamp(m.header.stamp) for m in graph.out[base]] == [10 * ms, 12 * ms]

    pose = T.GRASP_POSE.name
    graph.exchange(pose, goal(100 * ms))
    graph.reject(pose, goal(50 * ms), f'rejected.{pose}.stamp')
    graph.reject(pose, goal(200 * ms, pose=[math.nan] * 7), f'rejected.{pose}.nan')
    graph.exchange(pose, goal(200 * ms))
    assert [ns_from_stamp(m.header.stamp) for m in graph.out[pose]] == [100 * ms, 200 * ms]
    counts = graph.rejected()
    assert counts['rejected.nan'] == 4 and counts['rejected.stamp'] == 4
    assert graph.status[-1].status[0].name == 'nav_noise'
