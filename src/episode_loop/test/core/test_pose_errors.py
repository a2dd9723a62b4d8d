"""The papers' errors, thresholds and the rate-to-set-point integration."""

import numpy as np
import pinocchio as pin
import pytest
from episode_loop.core.pose_errors import PoseErrors, Thresholds, pose_errors
from episode_loop.core.rates import RateIntegrator


def test_errors_split_along_and_across_the_base_x_axis():
    goal = pin.SE3(np.eye(3), np.array([1.0, 0.0, 0.0]))
    ee = pin.SE3(pin.exp3(np.array([0.0, 0.0, np.deg2rad(7.0)])), np.array([0.97, 0.04, 0.0]))
    errors = pose_errors(np.eye(3), ee, goal)
    assert errors.along == pytest.approx(0.03)
    assert errors.across == pytest.approx(0.04)
    assert errors.position == pytest.approx(0.05)
    assert errors.attitude == pytest.approx(np.deg2rad(7.0))
    # Turn the base by 90 deg about z: its x axis is now the world y axis.
    turned = pose_errors(pin.exp3(np.array([0.0, 0.0, np.pi / 2])), ee, goal)
    assert turned.along == pytest.approx(0.04)
    assert turned.across == pytest.approx(0.03)


def test_thresholds_are_strict_and_all_three_must_hold():
    limits = Thresholds()
    assert limits.inside(PoseErrors(0.049, 0.049, np.deg2rad(4.9), 0.07))
    assert not limits.inside(PoseErrors(0.05, 0.0, 0.0, 0.05))
    assert not limits.inside(PoseErrors(0.0, 0.051, 0.0, 0.051))
    assert not limits.inside(PoseErrors(0.0, 0.0, np.deg2rad(5.01), 0.0))
    with pytest.raises(ValueError, match='thresholds.hold_time'):
        Thresholds(hold_time=0.0)


def test_rate_segments_chain_continuously_and_integrate_the_rates():
    integrator = RateIntegrator(np.zeros(2), period=0.3)
    rates = [np.array([0.1, -0.2]), np.array([0.1, -0.2]), np.array([-0.05, 0.0])]
    segments = [integrator.segment(0.3 * k, rate) for k, rate in enumerate(rates)]
    for before, after in zip(segments, segments[1:], strict=False):
        q, qd, _ = before.at(after.t0)
        np.testing.assert_allclose(q, after.positions, atol=1e-15)
        np.testing.assert_allclose(qd, after.velocities, atol=1e-15)
    # A ramp to 0.1 over the first period, then 0.1 held: 0.015 + 0.03 rad.
    assert segments[2].positions[0] == pytest.approx(0.5 * 0.1 * 0.3 + 0.1 * 0.3)
    np.testing.assert_allclose(integrator.rate, rates[-1])
    with pytest.raises(ValueError, match='guidance.rate: contains NaN'):
        integrator.segment(0.9, np.array([np.nan, 0.0]))
