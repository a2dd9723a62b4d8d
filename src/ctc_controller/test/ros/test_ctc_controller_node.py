"""ctc_controller in process, realtime: a set-point that arrives after its start still serves
(guidance's first one always does), and only an older or repeated one is rejected."""

import os
from functools import partial

import numpy as np
import pytest
import rclpy
import yaml
from ctc_controller.core.ctc import ComputedTorqueController, ControllerSetup
from ctc_controller.core.setpoint import JointSegment
from ctc_controller.ctc_controller_node import CtcControllerNode
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from spacegnc_util.core.dataclass_io import to_dict
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import (
    joint_effort_arrays,
    joint_state_msg,
    ns_from_stamp,
    odometry_msg,
    segment_msg,
)
from spacegnc_util.ros.spinning import spin_until

DT_NS = 10_000_000
SETUP = ControllerSetup(arm_q0=(0.0,) * 7)
POSE = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])


@pytest.fixture
def graph(tmp_path):
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    rclpy.init(domain_id=40 + os.getpid() % 20)
    episode = tmp_path / 'episode.yaml'
    episode.write_text(yaml.safe_dump({'controller': to_dict(SETUP)}))
    node = rclpy.create_node('fake_navigation')
    received = {'efforts': [], 'status': []}
    T.subscription(node, T.JOINT_EFFORT, received['efforts'].append)
    T.subscription(node, T.STATUS, received['status'].append)
    pubs = {'joints': T.publisher(node, T.NAV_JOINT_STATES),
            'odom': T.publisher(node, T.NAV_BASE_ODOM),
            'setpoint': T.publisher(node, T.SETPOINT)}
    ctc = CtcControllerNode(parameter_overrides=[
        Parameter('episode_file', value=str(episode)), Parameter('mode', value='realtime')])
    executor = SingleThreadedExecutor()
    executor.add_node(ctc)
    executor.add_node(node)

    spin = partial(spin_until, executor)
    assert spin(lambda: ctc.count_publishers(T.NAV_BASE_ODOM.name) > 0
                      and node.count_subscribers(T.SETPOINT.name) > 0)
    yield ctc, pubs, received, spin
    executor.shutdown()
    ctc.destroy_node()
    node.destroy_node()
    rclpy.try_shutdown()


def test_a_late_setpoint_serves_from_the_next_tick_and_a_repeat_is_rejected(graph):
    ctc, pubs, received, spin_until = graph
    names = ctc._names
    q = np.zeros(7)

    def tick(k):
        pubs['joints'].publish(joint_state_msg(k * DT_NS, names, q, q))
        pubs['odom'].publish(odometry_msg(k * DT_NS, 'world', 'base', POSE, np.zeros(6)))
        assert spin_until(lambda: any(ns_from_stamp(m.header.stamp) == k * DT_NS
                                      for m in received['efforts']))
        return joint_effort_arrays(received['efforts'][-1], names)

    hold = tick(0)                                            # guidance has not spoken yet
    target = np.full(7, 0.1)
    pubs['setpoint'].publish(segment_msg(0, names, target, q, q))   # stamped 0: late
    spin_until(lambda: False, timeout=0.5)
    served = tick(1)
    controller = ComputedTorqueController(SETUP.config)
    state = np.concatenate((POSE, q)), np.zeros(13)
    reference = SETUP.base_reference().at(0.01)
    expected = controller.compute(*state, reference, JointSegment(0.0, target, q, q).at(0.01))
    np.testing.assert_allclose(served, expected.joint_torque, rtol=1e-12)
    assert not np.allclose(served, hold)

    pubs['setpoint'].publish(segment_msg(0, names, q, q, q))       # the same start again
    assert spin_until(lambda: any(v.key == 'rejected.stamp' and v.value == '1'
                                  for m in received['status'] for s in m.status
                                  for v in s.values))
    np.testing.assert_allclose(tick(2), controller.compute(
        *state, SETUP.base_reference().at(0.02),
        JointSegment(0.0, target, q, q).at(0.02)).joint_torque, rtol=1e-12)
