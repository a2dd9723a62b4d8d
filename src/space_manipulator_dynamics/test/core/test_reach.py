"""Reach with locked joints: the free joints find a pose the arm can take; the locked ones stay."""

import numpy as np
import pinocchio as pin
from space_manipulator_dynamics.core.model import ServicerModel
from space_manipulator_dynamics.core.reach import reach

Q_M0 = np.deg2rad([0.0, 285.0, 0.0, 210.0, 0.0, 75.0, 0.0])


def test_a_pose_the_arm_took_is_reached_again_and_the_locked_joint_never_moves():
    servicer = ServicerModel()
    target = Q_M0 + np.deg2rad([20, -10, 15, 10, -20, 15, 30])
    goal = servicer.ee_placement(servicer.configuration(joints=target))
    start = servicer.configuration(joints=Q_M0 + np.deg2rad([0, 0, 15, 0, 0, 0, 0]))
    found = reach(servicer, start, [3], goal, np.random.default_rng(0))   # joint 3 as target's
    assert found.position_error < 1e-6 and found.attitude_error < 1e-6
    assert found.q[7 + 2] == start[7 + 2]
    np.testing.assert_array_equal(found.q[:7], start[:7])              # the base stays


def test_a_pose_beyond_the_arm_is_not_reached():
    servicer = ServicerModel()
    q = servicer.configuration(joints=Q_M0)
    far = pin.SE3(np.eye(3), servicer.ee_placement(q).translation + [5.0, 0.0, 0.0])
    assert reach(servicer, q, [], far, np.random.default_rng(0), restarts=2).position_error > 1.0
