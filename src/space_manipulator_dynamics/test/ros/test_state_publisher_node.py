"""state_publisher in process: the URDF and the static frames once, a /tf message per complete
servicer tick and per target pose, bad states rejected, counted and never drawn."""


import numpy as np
import pinocchio as pin
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from space_manipulator_dynamics.state_publisher_node import StatePublisherNode
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import (
    joint_state_msg,
    ns_from_stamp,
    odometry_msg,
    pose_stamped_msg,
)
from spacegnc_util.ros.spinning import spin_until

NAMES = tuple(f'joint{i}' for i in range(1, 8))
DT_NS = 10_000_000
BASE = [0.1, -0.2, 0.3, 0.0, 0.0, 0.0, 1.0]
Q_M = np.deg2rad([0, 285, 0, 210, 0, 75, 0])


DOMAIN = 160


@pytest.fixture
def graph(ros, episode_file, params):
    episode = episode_file()
    probe = rclpy.create_node('plant_sim')
    got = {'tf': [], 'static': [], 'description': [], 'status': []}
    T.subscription(probe, T.TF, got['tf'].append)
    T.subscription(probe, T.TF_STATIC, got['static'].append)
    T.subscription(probe, T.ROBOT_DESCRIPTION, got['description'].append)
    T.subscription(probe, T.STATUS, got['status'].append)
    pubs = {topic.name: T.publisher(probe, topic)
            for topic in (T.JOINT_STATES, T.BASE_ODOM, T.TARGET_ODOM, T.GRASP_POSE)}
    node = StatePublisherNode(parameter_overrides=[
        Parameter(k, value=v) for k, v in {'episode_file': episode, **params}.items()])
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    executor.add_node(probe)

    def spin(condition) -> bool:
        return spin_until(executor, condition)

    yield pubs, got, spin
    executor.shutdown()
    node.destroy_node()
    probe.destroy_node()


def rejected(got, key):
    return max((int(v.value) for m in got['status'] for s in m.status for v in s.values
                if s.name == 'state_publisher' and v.key == key), default=0)


def send_tick(pubs, ns, q_m=Q_M, names=NAMES, base=BASE):
    pubs[T.JOINT_STATES.name].publish(joint_state_msg(ns, names, q_m, np.zeros(len(q_m))))
    pubs[T.BASE_ODOM.name].publish(odometry_msg(ns, 'world', 'base', base, np.zeros(6)))


def test_description_static_frames_and_one_tf_per_tick(graph):
    pubs, got, spin = graph
    assert spin(lambda: got['description'] and got['static'])
    assert '<robot name="servicer_7dof">' in got['description'][0].data
    (static,) = got['static'][0].transforms
    assert (static.header.frame_id, static.child_frame_id) == ('link7', 'ee')
    send_tick(pubs, 0)
    send_tick(pubs, DT_NS)
    assert spin(lambda: len(got['tf']) == 2)
    for k, msg in enumerate(got['tf']):
        pairs = [(t.header.frame_id, t.child_frame_id) for t in msg.transforms]
        assert pairs == [('world', 'base_link'), ('base_link', 'link1')] + [
            (f'link{i}', f'link{i + 1}') for i in range(1, 7)]
        assert {ns_from_stamp(t.header.stamp) for t in msg.transforms} == {k * DT_NS}
    base = got['tf'][0].transforms[0].transform.translation
    assert [base.x, base.y, base.z] == BASE[:3]


def test_target_and_goal_frames(graph):
    pubs, got, spin = graph
    pubs[T.TARGET_ODOM.name].publish(odometry_msg(0, 'world', 'target', BASE, np.zeros(6)))
    pubs[T.GRASP_POSE.name].publish(pose_stamped_msg(0, 'world', pin.SE3.Identity()))
    assert spin(lambda: len(got['tf']) == 2)
    assert sorted(m.transforms[0].child_frame_id for m in got['tf']) == ['goal', 'target']


def test_bad_states_are_rejected_counted_and_never_drawn(graph):
    pubs, got, spin = graph
    joints, base = pubs[T.JOINT_STATES.name], pubs[T.BASE_ODOM.name]
    joints.publish(joint_state_msg(0, NAMES, [np.nan] * 7, np.zeros(7)))         # nan
    joints.publish(joint_state_msg(0, NAMES, Q_M[:5], np.zeros(5)))              # size
    joints.publish(joint_state_msg(0, [f'j{i}' for i in range(7)], Q_M, np.zeros(7)))  # names
    joints.publish(joint_state_msg(5, NAMES, Q_M, np.zeros(7)))                  # off the grid
    base.publish(odometry_msg(0, 'world', 'base', [np.inf] + BASE[1:], np.zeros(6)))  # nan
    base.publish(odometry_msg(5, 'world', 'base', BASE, np.zeros(6)))            # off the grid
    assert spin(lambda: rejected(got, 'rejected.stamp') == 2 and rejected(got, 'rejected.nan')
                == 2 and rejected(got, 'rejected.size') == 1
                and rejected(got, 'rejected.names') == 1)
    assert got['tf'] == []
    send_tick(pubs, DT_NS)                                   # the next good tick is drawn
    assert spin(lambda: len(got['tf']) == 1)
    assert ns_from_stamp(got['tf'][0].transforms[0].header.stamp) == DT_NS
    send_tick(pubs, DT_NS)                                   # not newer: stamp
    assert spin(lambda: rejected(got, 'rejected.stamp') == 4)


@pytest.mark.parametrize('params', [{'period': 0.02}])
def test_a_period_publishes_every_nth_tick(graph):
    pubs, got, spin = graph
    for k in range(5):
        send_tick(pubs, k * DT_NS)
    assert spin(lambda: len(got['tf']) == 3)
    assert [ns_from_stamp(m.transforms[0].header.stamp) for m in got['tf']] == [
        0, 2 * DT_NS, 4 * DT_NS]


def test_a_period_off_the_control_grid_is_refused(ros, episode_file):
    with pytest.raises(ValueError, match='period: 0.015 s is not a multiple'):
        StatePublisherNode(parameter_overrides=[
            Parameter('episode_file', value=episode_file()), Parameter('period', value=0.015)])
