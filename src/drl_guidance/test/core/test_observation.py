"""The policy observation: layout, scaling, and the errors it reports."""

import numpy as np
import pinocchio as pin
import pytest
from drl_guidance.core.observation import (
    OBSERVATION_LAYOUT,
    OBSERVATION_SIZE,
    Q_M0,
    build_observation,
    observation_scales,
    raw_observation,
)
from episode_loop.core.nav_state import NavState
from space_manipulator_dynamics.core.model import ServicerModel


@pytest.fixture(scope='module')
def servicer() -> ServicerModel:
    return ServicerModel()


def block(obs, name):
    (field,) = [f for f in OBSERVATION_LAYOUT if f.name == name]
    return obs[field.index]


def known_state(servicer, goal_twist=(0.0,) * 6):
    """A rotated, displaced base; joints off q_m0 (one by more than half a turn); a goal off
    the ee."""
    offsets = np.array([0.1, -0.2, 0.05, 0.3, -0.1, 0.15, -0.25])
    joints = Q_M0 + offsets
    joints[6] += 4.0        # rad: the wrist roll past +-pi from q_m0 reads as it is
    offsets[6] += 4.0
    quat = pin.Quaternion(pin.exp3(np.array([0.3, -0.2, 0.5])))
    q = servicer.configuration((0.1, -0.2, 0.3), quat.coeffs(), joints)
    ee = servicer.ee_placement(q)
    goal = ee * pin.SE3(pin.exp3(np.array([0.05, 0.1, -0.02])), np.array([0.2, -0.1, 0.05]))
    v = np.zeros(servicer.nv)
    return NavState(0.0, q, v, goal, np.asarray(goal_twist, dtype=float)), offsets


def test_layout_covers_33_entries_in_order():
    assert OBSERVATION_SIZE == 33
    stop = 0
    for field in OBSERVATION_LAYOUT:
        assert field.index.start == stop
        stop = field.index.stop
    assert [f.index.stop - f.index.start for f in OBSERVATION_LAYOUT] == [7, 7, 3, 3, 3, 3, 7]
    np.testing.assert_array_equal(observation_scales(0.03)[7:14], 0.03)
    np.testing.assert_array_equal(observation_scales(0.03)[26:33], 0.03)


def test_errors_are_the_independently_computed_ones_in_the_base_frame(servicer):
    nav, offsets = known_state(servicer)
    obs = build_observation(nav, servicer, np.full(7, 0.03))
    assert obs.dtype == np.float32 and obs.shape == (33,)
    rotation = pin.Quaternion(nav.q[3:7]).toRotationMatrix()
    ee = servicer.ee_placement(nav.q)
    expected_position = rotation.T @ (nav.goal.translation - ee.translation)
    np.testing.assert_allclose(block(obs, 'position_error') * 0.5, expected_position, atol=1e-6)
    expected_attitude = rotation.T @ pin.log3(nav.goal.rotation @ ee.rotation.T)
    np.testing.assert_allclose(block(obs, 'attitude_error') * 0.5, expected_attitude, atol=1e-6)
    # joint offsets not wrapped, rates scaled by the rate bound
    np.testing.assert_allclose(block(obs, 'joint_offsets') * 0.5, offsets, atol=1e-6)
    np.testing.assert_allclose(block(obs, 'last_rates'), 0.5)
    np.testing.assert_allclose(block(obs, 'joint_rates'), 0.0)


def test_velocity_errors_are_goal_minus_ee_twist_in_base_axes(servicer):
    goal_twist = np.array([0.01, -0.02, 0.03, 0.02, 0.01, -0.03])
    nav, _ = known_state(servicer, goal_twist)
    v = np.zeros(servicer.nv)
    v[servicer.layout.arm_v] = [0.01, -0.02, 0.03, 0.0, 0.02, -0.01, 0.01]
    v[3] = 0.02
    nav = NavState(nav.t, nav.q, v, nav.goal, goal_twist)
    raw = raw_observation(nav, servicer, np.zeros(7))
    rotation = nav.base_rotation
    ee_twist = servicer.ee_jacobian(nav.q) @ v
    np.testing.assert_allclose(raw[20:23], rotation.T @ (goal_twist[:3] - ee_twist[:3]))
    np.testing.assert_allclose(raw[23:26], rotation.T @ (goal_twist[3:] - ee_twist[3:]))
    np.testing.assert_allclose(raw[7:14], v[servicer.layout.arm_v])


def test_last_rates_of_the_wrong_size_are_refused(servicer):
    nav, _ = known_state(servicer)
    with pytest.raises(ValueError, match='last_rates'):
        build_observation(nav, servicer, np.zeros(6))
