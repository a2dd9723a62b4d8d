"""The stamp read from CDR bytes is the header's, for every Header-led message type used."""

import pinocchio as pin
import pytest
from rclpy.serialization import serialize_message
from spacegnc_util.ros.conversions import (
    joint_state_msg,
    odometry_msg,
    pose_stamped_msg,
)
from spacegnc_util.ros.stamp_filter import stamp_ns_from_cdr


@pytest.mark.parametrize('ns', [0, 10_000_000, 419_990_000_000, 3_000 * 1_000_000_000 + 7])
def test_stamp_is_read_from_the_bytes(ns):
    for msg in (joint_state_msg(ns, ['a', 'b'], [1.0, 2.0], [0.0, 0.0]),
                odometry_msg(ns, 'world', 'base', [0, 0, 0, 0, 0, 0, 1], [0.0] * 6),
                pose_stamped_msg(ns, 'world', pin.SE3.Random())):
        assert stamp_ns_from_cdr(serialize_message(msg)) == ns
