"""Computed-torque control: exact linearisation, robustness to an unknown payload, saturation."""

import numpy as np
import pytest
from ctc_controller.core.ctc import ComputedTorqueController, CtcConfig
from ctc_controller.core.setpoint import BaseReference, JointSegment
from space_manipulator_dynamics.core.config import PayloadConfig, ServicerConfig
from space_manipulator_dynamics.core.plant import PlantConfig, ServicerPlant

Q_M0 = np.deg2rad([0.0, 285.0, 0.0, 210.0, 0.0, 75.0, 0.0])
DT = 0.01
IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])


def closed_loop(plant_config: ServicerConfig, ctc: CtcConfig, joint_error: np.ndarray,
                base_offset: np.ndarray, duration: float):
    """Regulate to q_m0 and the origin from an offset start; joint and base errors per tick."""
    controller = ComputedTorqueController(ctc)
    plant = ServicerPlant(PlantConfig(plant_config, DT))
    plant.reset(plant.servicer.configuration(-base_offset, joints=Q_M0 - joint_error))
    arm = JointSegment.hold(0.0, Q_M0)
    base = BaseReference(np.zeros(3), IDENTITY, np.zeros(3))
    joints, bases = [], []
    for _ in range(int(round(duration / DT))):
        q, v = plant.q[:14], plant.v[:13]
        joints.append(Q_M0 - q[7:14])
        bases.append(-q[:3])
        efforts = controller.compute(q, v, base.at(plant.t), arm.at(plant.t))
        plant.step(efforts.joint_torque, efforts.base_wrench)
    return np.array(joints), np.array(bases)


def second_order(e0: np.ndarray, kp: float, kd: float, t: np.ndarray) -> np.ndarray:
    """Analytic solution of e'' + kd e' + kp e = 0, e(0) = e0, e'(0) = 0 (underdamped)."""
    sigma = kd / 2.0
    omega = np.sqrt(kp - sigma ** 2)
    shape = np.exp(-sigma * t) * (np.cos(omega * t) + sigma / omega * np.sin(omega * t))
    return shape[:, None] * e0[None, :]


def test_with_a_perfect_model_the_error_follows_the_linear_dynamics():
    joint_error = np.deg2rad([3.0, -2.0, 4.0, 2.5, -5.0, 3.0, -4.0])
    base_offset = np.array([0.10, -0.05, 0.08])
    cfg = CtcConfig()
    joints, bases = closed_loop(ServicerConfig(), cfg, joint_error, base_offset, 20.0)
    t = np.arange(joints.shape[0]) * DT
    # Continuous-time analytic solution; the controller's zero-order hold at 100 Hz shifts it
    # by O(kd dt) ~ 1 %.
    np.testing.assert_allclose(joints, second_order(joint_error, cfg.arm_kp, cfg.arm_kd, t),
                               atol=0.01 * np.abs(joint_error).max())
    np.testing.assert_allclose(bases, second_order(base_offset, cfg.base_kp, cfg.base_kd, t),
                               atol=0.01 * np.abs(base_offset).max())
    # The exact zero-order-hold discretisation of the same linear loop matches far tighter:
    # what is left is only H(q) changing within a tick.
    kp, kd = cfg.arm_kp, cfg.arm_kd
    e, rate = joint_error.copy(), np.zeros(7)
    discrete = []
    for _ in range(joints.shape[0]):
        discrete.append(e.copy())
        accel = -kp * e - kd * rate
        e, rate = e + DT * rate + 0.5 * DT ** 2 * accel, rate + DT * accel
    np.testing.assert_allclose(joints, np.array(discrete), atol=2e-3 * np.abs(joint_error).max())


def test_an_unknown_payload_leaves_the_error_bounded_but_larger():
    joint_error = np.deg2rad([3.0, -2.0, 4.0, 2.5, -5.0, 3.0, -4.0])
    # Paper 001's nominal captured target: 20 kg, half a metre beyond the ee.
    payload = PayloadConfig(kind='rigid', mass=20.0, inertia=(2.0, 1.2, 1.2), com=(0.5, 0, 0))
    heavy = ServicerConfig(payload=payload)
    known = CtcConfig(model=heavy)
    unknown = CtcConfig()                   # the controller's model has no payload
    offset = np.array([0.05, 0.0, 0.0])
    exact, _ = closed_loop(heavy, known, joint_error, offset, 150.0)
    wrong, _ = closed_loop(heavy, unknown, joint_error, offset, 150.0)
    initial = np.abs(joint_error).max()
    peak = np.abs(wrong).max()
    # The wrist joints see ~30x the inertia the model assumes: gains that much softer and a
    # lightly damped ring-down, excited by the other joints' mis-computed coupling torques.
    assert peak < 6.0 * initial                                  # bounded
    assert np.abs(wrong[-1500:]).max() < 0.25 * peak             # and decaying
    assert np.abs(exact).max() <= initial * (1 + 1e-9)           # the exact model never is
    assert np.abs(wrong - exact).max() > 0.5 * initial           # the model error is felt


def test_saturation_holds_every_effort_at_its_limit():
    cfg = CtcConfig(max_base_force=5.0, max_base_torque=2.0, max_joint_torque=3.0)
    controller = ComputedTorqueController(cfg)
    q = controller.servicer.configuration((1.0, -2.0, 0.5), (0.3, 0.1, 0.0, 0.95), Q_M0)
    v = np.full(13, 0.5)
    base = BaseReference(np.zeros(3), IDENTITY, np.zeros(3))
    efforts = controller.compute(q, v, base.at(0.0), JointSegment.hold(0.0, Q_M0 + 2.0).at(0.0))
    assert np.abs(efforts.base_wrench[:3]).max() == pytest.approx(5.0)
    assert np.abs(efforts.base_wrench[3:]).max() == pytest.approx(2.0)
    np.testing.assert_allclose(np.abs(efforts.joint_torque[:5]), 3.0)   # the wrist needs less
    assert np.all(np.abs(efforts.joint_torque) <= 3.0)
    assert np.all(np.abs(efforts.base_wrench[:3]) <= 5.0)
    assert np.all(np.abs(efforts.base_wrench[3:]) <= 2.0)


def test_rotating_base_reference_is_consistent():
    omega = np.array([np.deg2rad(3.0), 0.0, 0.0])
    reference = BaseReference(np.zeros(3), IDENTITY, omega)
    _, rotation, twist, accel = reference.at(10.0)
    np.testing.assert_allclose(rotation[:, 0], [1.0, 0.0, 0.0], atol=1e-15)
    assert np.arccos(rotation[1, 1]) == pytest.approx(np.deg2rad(30.0))
    np.testing.assert_allclose(twist, [0, 0, 0, omega[0], 0, 0], atol=1e-15)
    np.testing.assert_array_equal(accel, 0.0)


def test_joint_segment_is_a_constant_acceleration_polynomial():
    segment = JointSegment(1.0, np.array([0.1]), np.array([0.2]), np.array([-0.4]))
    q, qd, qdd = segment.at(1.5)
    assert q[0] == pytest.approx(0.1 + 0.2 * 0.5 - 0.2 * 0.25)
    assert qd[0] == pytest.approx(0.2 - 0.4 * 0.5)
    assert qdd[0] == -0.4


@pytest.mark.parametrize('kwargs, field', [
    ({'arm_kp': -1.0}, 'ctc.arm_kp'),
    ({'max_joint_torque': float('nan')}, 'ctc.max_joint_torque'),
    ({'model': ServicerConfig(payload=PayloadConfig(kind='spherical'))}, 'ctc.model.payload'),
])
def test_config_errors_name_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        CtcConfig(**kwargs)


def test_setpoints_reject_nan():
    with pytest.raises(ValueError, match='setpoint.velocities'):
        JointSegment(0.0, np.zeros(7), np.full(7, np.nan), np.zeros(7))
    with pytest.raises(ValueError, match='base_ref.omega_world'):
        BaseReference(np.zeros(3), IDENTITY, np.array([np.inf, 0.0, 0.0]))
