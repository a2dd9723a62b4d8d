"""TargetSim: invariants of the torque-free rigid body (paper 002 eq. (2)) over a 420 s episode.

Measured with ``LieGroupRK4`` as it stands (dt = 0.01 s, 420 s, paper 001's +-5 deg/s tumble,
worst over every step): world angular momentum drifts 6.8e-11 (relative), rotational energy
1.5e-14, the centre of mass leaves its straight line by 4.3e-10 m; a major-axis spin keeps an
exactly zero transverse rate and its attitude stays within 1.1e-13 rad of R0 Rx(omega t).
The momentum drift shrinks 8x per halving of dt: the integrator is third order on the attitude
(``test_attitude_error_is_fourth_order`` below).
"""

import numpy as np
import pinocchio as pin
import pytest
from target_sim.core.dynamics import (
    TargetConfig,
    TargetSim,
    build_target_model,
    spin_about_major_axis,
    tumble,
)
from target_sim.core.geometry import TargetGeometry

DT = 0.01
EPISODE = 420.0
STEPS = round(EPISODE / DT)
SPIN = np.deg2rad(3.0)  # paper 000: |omega| <= 3 deg/s about the major axis


def _run(sim: TargetSim, steps: int, every: int = 1):
    """Step ``steps`` times; yield the sim every ``every`` steps (and after the last)."""
    for k in range(1, steps + 1):
        sim.step(DT)
        if k % every == 0 or k == steps:
            yield sim


def _rotation_x(angle: float) -> np.ndarray:
    return pin.exp3(np.array((angle, 0.0, 0.0)))


def test_model_is_one_free_body_without_gravity():
    g = TargetGeometry()
    model = build_target_model(g)
    assert (model.nq, model.nv, model.njoints) == (7, 6, 2)
    assert model.inertias[1].mass == g.mass
    np.testing.assert_array_equal(model.inertias[1].inertia, g.inertia)
    np.testing.assert_array_equal(model.gravity.vector, 0.0)


def test_acceleration_is_euler_equation():
    """ABA's angular block is I^-1 ((I w) x w) for an arbitrary state."""
    g = TargetGeometry()
    w = np.array((0.3, -0.2, 0.5))
    quat = np.array((0.1, 0.7, -0.1, 0.7))  # unit norm
    sim = TargetSim(TargetConfig(geometry=g, angular_velocity=tuple(w), quaternion=tuple(quat)))
    a = sim._acceleration(sim.q, sim.v)
    inertia = g.inertia
    np.testing.assert_allclose(a[3:], np.linalg.solve(inertia, np.cross(inertia @ w, w)),
                               rtol=1e-12)


def test_initial_state_conventions():
    quat = np.array((0.0, 0.0, np.sin(0.4), np.cos(0.4)))  # 0.8 rad about world z
    sim = TargetSim(TargetConfig(position=(1.0, 2.0, 3.0), quaternion=tuple(quat),
                                 angular_velocity=(0.1, 0.0, 0.0),
                                 linear_velocity=(0.0, 0.5, 0.0)))
    assert sim.t == 0.0
    np.testing.assert_array_equal(sim.q, np.concatenate(((1.0, 2.0, 3.0), quat)))
    np.testing.assert_allclose(sim.pose.rotation, pin.exp3(np.array((0.0, 0.0, 0.8))))
    np.testing.assert_allclose(sim.linear_velocity_world, (0.0, 0.5, 0.0), atol=1e-15)
    np.testing.assert_allclose(sim.v[:3], (0.5 * np.sin(0.8), 0.5 * np.cos(0.8), 0.0))
    np.testing.assert_allclose(sim.angular_velocity_world, (0.1 * np.cos(0.8),
                                                           0.1 * np.sin(0.8), 0.0))


def test_default_target_position():
    sim = TargetSim()
    np.testing.assert_array_equal(sim.pose.translation, (3.25, 0.0, 0.0))
    np.testing.assert_array_equal(sim.v, 0.0)


def test_tumble_conserves_momentum_energy_and_straight_line():
    w0 = tumble(np.deg2rad((3.0, -4.0, 5.0)))  # paper 001 section 4.2.3: +-5 deg/s residual
    v0 = np.array((0.01, -0.02, 0.03))
    sim = TargetSim(TargetConfig(angular_velocity=tuple(w0), linear_velocity=tuple(v0)))
    h0 = sim.angular_momentum_world()
    e0 = sim.rotational_energy()
    p0 = sim.pose.translation
    h_drift = e_drift = line = norm = 0.0
    for s in _run(sim, STEPS, every=10):
        h_drift = max(h_drift, np.linalg.norm(s.angular_momentum_world() - h0))
        e_drift = max(e_drift, abs(s.rotational_energy() - e0))
        line = max(line, np.linalg.norm(s.pose.translation - p0 - s.t * v0))
        norm = max(norm, abs(np.linalg.norm(s.q[3:]) - 1.0))
    assert sim.t == pytest.approx(EPISODE, abs=1e-12)
    # Measured: 6.8e-11, 1.5e-14, 4.3e-10 m, 2.2e-16 (see module docstring).
    assert h_drift / np.linalg.norm(h0) < 1e-10
    assert e_drift / e0 < 5e-14
    assert line < 1e-9
    assert norm < 1e-14
    # It is a real tumble: the body rate wanders far from its initial value.
    assert np.linalg.norm(sim.angular_velocity_body - w0) > 0.5 * np.linalg.norm(w0)


def test_attitude_error_is_fourth_order():
    """Halving dt must divide the 420 s momentum drift (an attitude error) by ~16."""
    w0 = np.deg2rad((3.0, -4.0, 5.0))
    errors = []
    for dt in (0.08, 0.04):
        sim = TargetSim(TargetConfig(angular_velocity=tuple(w0)))
        h0 = sim.angular_momentum_world()
        for _ in range(round(EPISODE / dt)):
            sim.step(dt)
        errors.append(np.linalg.norm(sim.angular_momentum_world() - h0) / np.linalg.norm(h0))
    assert errors[0] / errors[1] > 12.0


def test_major_axis_spin_stays_a_spin_with_analytic_attitude():
    rng = np.random.default_rng(7)
    quat0 = rng.standard_normal(4)
    quat0 /= np.linalg.norm(quat0)
    w0 = spin_about_major_axis(SPIN)
    np.testing.assert_array_equal(w0, (SPIN, 0.0, 0.0))
    sim = TargetSim(TargetConfig(quaternion=tuple(quat0), angular_velocity=tuple(w0)))
    r0 = sim.pose.rotation
    w_world0 = sim.angular_velocity_world
    transverse = attitude = 0.0
    for s in _run(sim, STEPS, every=50):
        w = s.angular_velocity_body
        transverse = max(transverse, np.linalg.norm(w[1:]) / np.linalg.norm(w))
        # Body-frame spin: R(t) = R0 Rx(omega t).
        error = pin.log3((r0 @ _rotation_x(SPIN * s.t)).T @ s.pose.rotation)
        attitude = max(attitude, np.linalg.norm(error))
    assert transverse < 1e-12  # measured: 0
    assert attitude < 1e-12  # measured: 1.1e-13 rad
    np.testing.assert_allclose(sim.angular_velocity_world, w_world0, atol=1e-15)


def _perturbed_spin(axis: int, epsilon: float, perturbed: int) -> tuple[np.ndarray, np.ndarray]:
    """Body rates every 0.1 s over 420 s: spin about ``axis``, ``epsilon`` on ``perturbed``."""
    w0 = np.zeros(3)
    w0[axis] = SPIN
    w0[perturbed] = epsilon * SPIN
    sim = TargetSim(TargetConfig(angular_velocity=tuple(w0)))
    times, rates = [], []
    for s in _run(sim, STEPS, every=10):
        times.append(s.t)
        rates.append(s.angular_velocity_body)
    return np.array(times), np.array(rates)


def test_default_axes_are_major_x_intermediate_z_minor_y():
    """The panels put mass far out along y, so y is the *minor* axis and z the intermediate."""
    assert list(np.argsort(np.diag(TargetGeometry().inertia))) == [1, 2, 0]


def test_perturbed_major_axis_spin_stays_bounded_at_the_linear_frequency():
    ix, iy, iz = np.diag(TargetGeometry().inertia)
    epsilon = 1e-3
    times, rates = _perturbed_spin(axis=0, epsilon=epsilon, perturbed=2)
    # Linearised about w = (W, 0, 0): Iy (Ix - Iy) wy^2 + Iz (Ix - Iz) wz^2 is constant, so wy
    # peaks at epsilon W sqrt(Iz (Ix - Iz) / (Iy (Ix - Iy))) and the rates turn at Omega.
    peak_y = epsilon * SPIN * np.sqrt(iz * (ix - iz) / (iy * (ix - iy)))
    # Nonlinear corrections are O(epsilon^2); measured 1e-8, 2e-7 and 3e-7.
    assert np.abs(rates[:, 1]).max() == pytest.approx(peak_y, rel=1e-5)
    assert np.abs(rates[:, 2]).max() == pytest.approx(epsilon * SPIN, rel=1e-5)
    assert np.abs(rates[:, 0] - SPIN).max() < 1e-6 * SPIN
    omega = SPIN * np.sqrt((ix - iy) * (ix - iz) / (iy * iz))
    crossings = times[1:][np.diff(np.sign(rates[:, 2])) != 0]
    measured = np.pi / np.mean(np.diff(crossings))  # zero crossings are half a period apart
    assert len(crossings) >= 5
    assert measured == pytest.approx(omega, rel=1e-3)  # 0.1 s sampling; measured 6e-5


def test_intermediate_axis_spin_flips_at_the_linear_growth_rate():
    """Tennis-racket effect: a spin about z with a 1e-5 nudge on x leaves z and reverses."""
    ix, iy, iz = np.diag(TargetGeometry().inertia)
    epsilon = 1e-5
    times, rates = _perturbed_spin(axis=2, epsilon=epsilon, perturbed=0)
    speed = np.linalg.norm(rates, axis=1)
    transverse = np.linalg.norm(rates[:, :2], axis=1) / speed
    assert transverse.max() > 0.9
    assert rates[:, 2].min() < -0.9 * SPIN  # the spin axis turned over
    # Linear phase (transverse 1e-4 .. 1e-2): exponential growth at
    # lambda = W sqrt((Ix - Iz)(Iz - Iy) / (Ix Iy)).
    rate = SPIN * np.sqrt((ix - iz) * (iz - iy) / (ix * iy))
    linear = (transverse > 1e-4) & (transverse < 1e-2) & (times < times[np.argmax(transverse)])
    growth = np.polyfit(times[linear], np.log(np.abs(rates[linear, 0])), 1)[0]
    assert growth == pytest.approx(rate, rel=5e-3)  # measured 7e-4


def test_same_config_same_trajectory():
    config = TargetConfig(angular_velocity=(0.05, -0.02, 0.07))
    a, b = TargetSim(config), TargetSim(config)
    for _ in range(100):
        a.step(DT)
        b.step(DT)
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.v, b.v)


def test_state_accessors_return_copies():
    sim = TargetSim(TargetConfig(angular_velocity=(0.1, 0.0, 0.0)))
    sim.q[:] = 0.0
    sim.v[:] = 0.0
    sim.angular_velocity_body[:] = 0.0
    assert sim.q[6] == 1.0
    assert sim.v[3] == 0.1


def test_config_stores_tuples():
    config = TargetConfig(position=np.array((1, 2, 3)), angular_velocity=[0.0, 0.1, 0.0])
    assert config.position == (1.0, 2.0, 3.0)
    assert config.angular_velocity == (0.0, 0.1, 0.0)
    hash(config)


@pytest.mark.parametrize(('kwargs', 'field'), [
    ({'angular_velocity': (0.0, float('nan'), 0.0)}, 'target.angular_velocity'),
    ({'angular_velocity': (0.0, 0.1)}, 'target.angular_velocity'),
    ({'linear_velocity': (float('inf'), 0.0, 0.0)}, 'target.linear_velocity'),
    ({'position': (0.0, 0.0)}, 'target.position'),
    ({'quaternion': (0.0, 0.0, 0.0, 2.0)}, 'target.quaternion'),
    ({'quaternion': (0.0, 0.0, float('nan'), 1.0)}, 'target.quaternion'),
    ({'geometry': 'cylinder'}, 'target.geometry'),
])
def test_config_validation_names_the_field(kwargs, field):
    with pytest.raises(ValueError, match=f'^{field}: '):
        TargetConfig(**kwargs)


def test_step_and_helpers_validate_inputs():
    sim = TargetSim()
    for dt in (0.0, -0.01, float('nan')):
        with pytest.raises(ValueError, match=r'^dt: '):
            sim.step(dt)
    with pytest.raises(ValueError, match=r'^omega: '):
        spin_about_major_axis(float('nan'))
    with pytest.raises(ValueError, match=r'^omega_vec: '):
        tumble((0.0, float('nan'), 0.0))
    with pytest.raises(ValueError, match=r'^omega_vec: '):
        tumble((0.0, 0.1))
    np.testing.assert_array_equal(tumble([0.1, 0.2, 0.3]), (0.1, 0.2, 0.3))
