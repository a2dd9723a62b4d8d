"""ctc_controller in process. Realtime: a set-point that arrives after its start still serves
(guidance's first one always does), and only an older or repeated one is rejected. Either mode:
a flood of future set-points is bounded, rejected and counted, and never pushes the real one
out; set-points from any node but guidance are rejected (untrusted)."""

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
def mode():
    return 'realtime'


@pytest.fixture
def graph(tmp_path, mode):
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    rclpy.init(domain_id=40 + os.getpid() % 20)
    episode = tmp_path / 'episode.yaml'
    episode.write_text(yaml.safe_dump({'controller': to_dict(SETUP)}))
    node = rclpy.create_node('guidance')          # navigation too: only set-points are checked
    received = {'efforts': [], 'status': []}
    T.subscription(node, T.JOINT_EFFORT, received['efforts'].append)
    T.subscription(node, T.STATUS, received['status'].append)
    pubs = {'joints': T.publisher(node, T.NAV_JOINT_STATES),
            'odom': T.publisher(node, T.NAV_BASE_ODOM),
            'setpoint': T.publisher(node, T.SETPOINT)}
    ctc = CtcControllerNode(parameter_overrides=[
        Parameter('episode_file', value=str(episode)), Parameter('mode', value=mode)])
    executor = SingleThreadedExecutor()
    executor.add_node(ctc)
    executor.add_node(node)

    spin = partial(spin_until, executor)
    assert spin(lambda: ctc.count_publishers(T.NAV_BASE_ODOM.name) > 0
                      and node.count_subscribers(T.SETPOINT.name) > 0)
    ctc.test_node, ctc.test_executor = node, executor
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


def rejected(received, kind):
    return max((int(v.value) for m in received['status'] for s in m.status for v in s.values
                if s.name == 'ctc_controller' and v.key == f'rejected.{kind}'), default=0)


def flood(publisher, names, count, drained, batch=250):
    """``count`` valid set-points stamped in the future: half on set-point ticks from 0.3 s
    on, half between ticks; sent ``batch`` at a time, each batch once ``drained(sent)`` (the
    topic keeps 1000 messages: one process cannot outrun its own reader)."""
    for i in range(count):
        t0 = (i // 2 + 1) * 300_000_000 + (i % 2) * 1_000_000
        publisher.publish(segment_msg(t0, names, np.full(7, 1.0), np.zeros(7), np.zeros(7)))
        if (i + 1) % batch == 0:
            drained(i + 1)


@pytest.mark.parametrize('mode', ['lockstep', 'realtime'])
def test_a_flood_of_future_setpoints_is_bounded_and_never_pushes_the_real_one_out(graph, mode):
    """Issue defect 2: 5 000 future set-points lost the controller (lockstep: the join's oldest
    stamps, the tick it waited for, were pushed out; realtime: each was 'newer', the real one
    then refused). Now: rejected past the lead or off a set-point tick, counted, bounded."""
    ctc, pubs, received, spin_until = graph
    names, q = ctc._names, np.zeros(7)
    pubs['joints'].publish(joint_state_msg(0, names, q, q))          # tick 0, half in
    spin_until(lambda: len(ctc._join) == 1, timeout=2.0)
    def drained(sent):         # every set-point sent is counted, or (as it was) kept
        spin_until(lambda: rejected(received, 'stamp') + len(ctc._join) + len(ctc._segments)
                   >= sent - 3, timeout=5.0)

    flood(pubs['setpoint'], names, 5000, drained)
    target = np.full(7, 0.1)
    pubs['setpoint'].publish(segment_msg(0, names, target, q, q))
    spin_until(lambda: False, timeout=0.2)
    pubs['odom'].publish(odometry_msg(0, 'world', 'base', POSE, np.zeros(6)))
    assert spin_until(lambda: any(ns_from_stamp(m.header.stamp) == 0
                                  for m in received['efforts']), timeout=5.0)
    controller = ComputedTorqueController(SETUP.config)
    state = np.concatenate((POSE, q)), np.zeros(13)
    expected = controller.compute(*state, SETUP.base_reference().at(0.0),
                                  JointSegment(0.0, target, q, q).at(0.0))
    np.testing.assert_allclose(joint_effort_arrays(received['efforts'][-1], names),
                               expected.joint_torque, rtol=1e-12)
    assert rejected(received, 'stamp') >= 4990, rejected(received, 'stamp')
    assert len(ctc._join) <= 10 and len(ctc._segments) <= 10
    if mode == 'realtime':       # and at the next tick: the flood's never started
        pubs['joints'].publish(joint_state_msg(DT_NS, names, q, q))
        pubs['odom'].publish(odometry_msg(DT_NS, 'world', 'base', POSE, np.zeros(6)))
        assert spin_until(lambda: ns_from_stamp(received['efforts'][-1].header.stamp) == DT_NS)
        expected = controller.compute(*state, SETUP.base_reference().at(0.01),
                                      JointSegment(0.0, target, q, q).at(0.01))
        np.testing.assert_allclose(joint_effort_arrays(received['efforts'][-1], names),
                                   expected.joint_torque, rtol=1e-12)


def test_setpoints_from_another_node_than_guidance_are_rejected(graph):
    """Issue defect 4: anyone on the domain could command the arm."""
    ctc, pubs, received, spin_until = graph
    names, q = ctc._names, np.zeros(7)
    intruder = rclpy.create_node('intruder')
    ctc.test_executor.add_node(intruder)
    try:
        hostile = T.publisher(intruder, T.SETPOINT)
        assert spin_until(lambda: hostile.get_subscription_count() > 0)
        for _ in range(900):
            hostile.publish(segment_msg(0, names, np.full(7, 1.0), q, q))
        assert spin_until(lambda: rejected(received, 'untrusted') == 900, timeout=20.0)
        pubs['joints'].publish(joint_state_msg(0, names, q, q))
        pubs['odom'].publish(odometry_msg(0, 'world', 'base', POSE, np.zeros(6)))
        assert spin_until(lambda: len(received['efforts']) == 1)
        expected = ComputedTorqueController(SETUP.config).compute(
            np.concatenate((POSE, q)), np.zeros(13), SETUP.base_reference().at(0.0),
            SETUP.initial_segment().at(0.0))                    # still the initial hold
        np.testing.assert_allclose(joint_effort_arrays(received['efforts'][-1], names),
                                   expected.joint_torque, rtol=1e-12)
        assert ctc._segment_ns == -1 and not ctc._segments
    finally:
        ctc.test_executor.remove_node(intruder)
        intruder.destroy_node()
