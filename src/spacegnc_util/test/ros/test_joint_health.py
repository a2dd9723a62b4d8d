"""The joints' health message: a round trip, and a message naming an unknown joint rejected."""

import pytest
from diagnostic_msgs.msg import DiagnosticStatus
from rclpy.serialization import deserialize_message, serialize_message
from spacegnc_util.ros.conversions import MessageRejected
from spacegnc_util.ros.joint_health import failed_joints, joint_health_msg, stamped
from spacegnc_util.ros.stamp_filter import stamp_ns_from_cdr

NAMES = [f'joint_{i}' for i in range(1, 8)]


def test_the_health_round_trips_and_carries_its_tick_stamp():
    msg = stamped(joint_health_msg(NAMES, (5, 2)), 120 * 10 ** 9)
    data = serialize_message(msg)
    assert stamp_ns_from_cdr(data) == 120 * 10 ** 9        # joinable by stamp like a state
    back = deserialize_message(data, type(msg))
    assert failed_joints(back, NAMES) == (2, 5)
    assert [s.message for s in back.status] == ['ok', 'locked', 'ok', 'ok', 'locked', 'ok', 'ok']
    assert failed_joints(joint_health_msg(NAMES, ()), NAMES) == ()


def test_a_health_message_naming_an_unknown_joint_or_level_is_rejected():
    msg = joint_health_msg(NAMES, (3,))
    msg.status[2].name = 'joint_8'
    with pytest.raises(MessageRejected, match="unknown joints \\['joint_8'\\]") as caught:
        failed_joints(msg, NAMES)
    assert caught.value.kind == 'names'
    short = joint_health_msg(NAMES[:6], ())
    with pytest.raises(MessageRejected, match='missing'):
        failed_joints(short, NAMES)
    stale = joint_health_msg(NAMES, ())
    stale.status[0].level = DiagnosticStatus.STALE
    with pytest.raises(MessageRejected, match='neither OK nor ERROR') as caught:
        failed_joints(stale, NAMES)
    assert caught.value.kind == 'level'
