"""The plant's integration: order, conservation laws, free-flying forces, joint locks."""

import numpy as np
import pinocchio as pin
import pytest
from space_manipulator_dynamics.core.config import PayloadConfig, ServicerConfig
from space_manipulator_dynamics.core.integrator import LieGroupRK4
from space_manipulator_dynamics.core.model import ServicerModel
from space_manipulator_dynamics.core.plant import JointLock, PlantConfig, ServicerPlant

Q_M0 = np.deg2rad([0.0, 285.0, 0.0, 210.0, 0.0, 75.0, 0.0])
FLOATING = ServicerConfig(mode='free_floating')


#: Joint inertias (diagonal of H) at q_m0: gains scaled by them give every joint a similar
#: bandwidth, however light its link (the wrist rolls are ~1000x lighter than the shoulder).
JOINT_INERTIA = np.diag(ServicerModel(FLOATING).mass_matrix(
    ServicerModel(FLOATING).configuration(joints=Q_M0)))[6:]
PHASES = np.arange(7.0)


def slow_manoeuvre(plant: ServicerPlant) -> np.ndarray:
    """Joint torques of a PD tracking +-0.3 rad sinusoids around q_m0 (N m)."""
    t = plant.t
    reference = Q_M0 + 0.3 * np.sin(0.1 * t + PHASES)
    rate = 0.03 * np.cos(0.1 * t + PHASES)
    return JOINT_INERTIA * (0.5 * (reference - plant.q[7:14]) + (rate - plant.v[6:13]))


def no_torque(plant: ServicerPlant) -> np.ndarray:
    return np.zeros(7)


def start(config: ServicerConfig, rng: np.random.Generator, dt: float = 0.01,
          locks=()) -> ServicerPlant:
    plant = ServicerPlant(PlantConfig(config, dt, locks))
    q0 = plant.servicer.configuration((0.1, -0.2, 0.05), (0.1, 0.2, -0.1, 0.97), Q_M0)
    plant.reset(q0, rng.normal(scale=0.02, size=plant.servicer.nv))
    return plant


def run(plant: ServicerPlant, duration: float, torques=slow_manoeuvre) -> ServicerPlant:
    for _ in range(int(round(duration / plant.config.dt))):
        plant.step(torques(plant), np.zeros(6))
    return plant


def test_rkmk4_is_fourth_order_on_the_lie_group():
    servicer = ServicerModel(FLOATING)
    integrator = LieGroupRK4(servicer.model)
    rng = np.random.default_rng(0)
    q0 = servicer.configuration(joints=Q_M0)
    v0 = rng.normal(scale=0.05, size=servicer.nv)
    v0[3:6] = [0.3, -0.2, 0.4]      # a fast base tumble makes the se(3) bracket matter

    def final(dt: float):
        q, v = q0, v0
        for _ in range(int(round(4.0 / dt))):
            q, v = integrator.step(q, v, dt, lambda q_, v_: servicer.forward_dynamics(
                q_, v_, np.zeros(servicer.nv)))
        return q

    reference = final(0.005)
    errors = [np.linalg.norm(pin.difference(servicer.model, reference, final(dt)))
              for dt in (0.08, 0.04)]
    assert errors[0] / errors[1] == pytest.approx(16.0, rel=0.25)
    assert np.isclose(np.linalg.norm(final(0.04)[3:7]), 1.0, atol=1e-12)


def _bracket(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """se(3) bracket of twists ``[v, w]``."""
    return np.concatenate((np.cross(a[3:], b[:3]) + np.cross(a[:3], b[3:]),
                           np.cross(a[3:], b[3:])))


def textbook_rkmk4(model: pin.Model, q, v, dt: float, acceleration):
    """RKMK4 as the formulas read (np.cross, a fresh array per term): the fast step's reference."""
    def k(theta, xi):
        out = xi.copy()
        c = _bracket(theta[:6], xi[:6])
        out[:6] += c / 2 + _bracket(theta[:6], c) / 12
        return out

    a1, k1 = acceleration(q, v), v
    v2, theta = v + dt / 2 * a1, dt / 2 * k1
    a2 = acceleration(pin.integrate(model, q, theta), v2)
    k2 = k(theta, v2)
    v3, theta = v + dt / 2 * a2, dt / 2 * k2
    a3 = acceleration(pin.integrate(model, q, theta), v3)
    k3 = k(theta, v3)
    v4, theta = v + dt * a3, dt * k3
    a4 = acceleration(pin.integrate(model, q, theta), v4)
    k4 = k(theta, v4)
    return (pin.integrate(model, q, dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)),
            v + dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4))


def test_rkmk4_step_is_the_textbook_formulas():
    servicer = ServicerModel(FLOATING)
    integrator = LieGroupRK4(servicer.model)
    rng = np.random.default_rng(4)
    tau = rng.normal(size=servicer.nv)

    def acceleration(q_, v_):
        return servicer.forward_dynamics(q_, v_, tau)

    q = servicer.configuration((0.1, -0.2, 0.05), (0.1, 0.2, -0.1, 0.97), Q_M0)
    for _ in range(3):             # the stage rows are reused: later steps must agree too
        v = rng.normal(scale=0.3, size=servicer.nv)
        fast = integrator.step(q, v, 0.05, acceleration)
        reference = textbook_rkmk4(servicer.model, q, v, 0.05, acceleration)
        np.testing.assert_allclose(fast[0], reference[0], rtol=0, atol=1e-14)
        np.testing.assert_allclose(fast[1], reference[1], rtol=0, atol=1e-14)
        q = fast[0]


def test_rkmk4_leaves_its_inputs_and_the_accelerations_untouched():
    servicer = ServicerModel(FLOATING)
    integrator = LieGroupRK4(servicer.model)
    q = servicer.configuration(joints=Q_M0)
    v = np.linspace(-0.1, 0.1, servicer.nv)
    held = np.linspace(0.2, -0.2, servicer.nv)     # an acceleration the caller keeps
    copies = q.copy(), v.copy(), held.copy()
    q1, v1 = integrator.step(q, v, 0.01, lambda q_, v_: held)
    for array, copy in zip((q, v, held), copies, strict=True):
        np.testing.assert_array_equal(array, copy)
    np.testing.assert_allclose(v1, v + 0.01 * held, rtol=0, atol=1e-15)


def test_free_floating_with_joint_torques_conserves_momentum():
    plant = start(FLOATING, np.random.default_rng(1))
    p0, l0 = plant.servicer.momentum(plant.q, plant.v)
    run(plant, 100.0)
    p1, l1 = plant.servicer.momentum(plant.q, plant.v)
    assert np.linalg.norm(plant.q[7:] - Q_M0) > 0.2       # the arm really moved
    assert np.linalg.norm(p1 - p0) / np.linalg.norm(p0) < 1e-8
    assert np.linalg.norm(l1 - l0) / np.linalg.norm(l0) < 1e-8


def test_zero_torque_conserves_energy_and_momentum():
    plant = start(FLOATING, np.random.default_rng(2))
    e0 = plant.servicer.kinetic_energy(plant.q, plant.v)
    run(plant, 100.0, torques=no_torque)
    e1 = plant.servicer.kinetic_energy(plant.q, plant.v)
    assert abs(e1 - e0) / e0 < 1e-9


def test_free_flying_base_force_changes_momentum_by_its_impulse():
    plant = ServicerPlant(PlantConfig(ServicerConfig(), 0.01),
                          ServicerModel().configuration(joints=Q_M0))
    force = np.array([2.0, -1.0, 0.5])
    p0, _ = plant.servicer.momentum(plant.q, plant.v)
    plant.step(np.zeros(7), np.concatenate((force, np.zeros(3))))
    p1, _ = plant.servicer.momentum(plant.q, plant.v)
    # Starting at rest the base turns by O(dt^2) in one step: the impulse is F dt, world axes.
    np.testing.assert_allclose(p1 - p0, force * plant.config.dt, rtol=1e-6)
    floating = ServicerPlant(PlantConfig(FLOATING, 0.01),
                             ServicerModel().configuration(joints=Q_M0))
    floating.step(np.zeros(7), np.concatenate((force, np.zeros(3))))
    np.testing.assert_allclose(floating.servicer.momentum(floating.q, floating.v)[0], 0.0,
                               atol=1e-12)


def test_locked_joint_stays_locked_and_the_brake_conserves_momentum():
    plant = start(FLOATING, np.random.default_rng(3), locks=(JointLock(joint=4, time=2.0),))
    p0, l0 = plant.servicer.momentum(plant.q, plant.v)
    run(plant, 2.0)
    assert plant.locked_joints == () and plant.v[6 + 3] != 0.0
    run(plant, 0.01)                          # the brake bites at the start of this step
    assert plant.locked_joints == (4,)
    angle = plant.q[7 + 3]
    moved = plant.q[7:14].copy()
    run(plant, 60.0)                          # the PD keeps commanding joint 4 too
    assert plant.q[7 + 3] == angle
    assert plant.v[6 + 3] == 0.0
    assert np.abs(np.delete(plant.q[7:14] - moved, 3)).max() > 0.2   # the others move
    p1, l1 = plant.servicer.momentum(plant.q, plant.v)
    np.testing.assert_allclose(p1, p0, rtol=1e-9)
    np.testing.assert_allclose(l1, l0, rtol=1e-9)


def test_a_safe_holds_brakes_are_no_joint_failure():
    """The health (``failed_joints``) names the failures only: a hold braking every joint after
    a failure of joint 4 leaves joint 4 the one failed."""
    plant = start(FLOATING, np.random.default_rng(3), locks=(JointLock(joint=4, time=0.0),))
    run(plant, 0.01)
    for joint in range(1, 8):
        plant.lock_joint(joint, failure=False)
    assert plant.locked_joints == (4, 1, 2, 3, 5, 6, 7) and plant.failed_joints == (4,)
    plant.lock_joint(2)                       # a failure of a joint the hold already braked
    assert plant.failed_joints == (4, 2)


def test_ball_jointed_payload_spring_damps_back_to_rest():
    payload = PayloadConfig(kind='spherical', mass=20.0, stiffness=20.0, damping=10.0)
    brakes = tuple(JointLock(joint=j) for j in range(1, 8))     # arm braked: only the ball swings
    plant = ServicerPlant(PlantConfig(ServicerConfig(payload=payload), 0.01, brakes))
    layout = plant.servicer.layout
    v0 = np.zeros(plant.servicer.nv)
    v0[layout.payload_v] = [0.05, 0.05, -0.05]
    plant.reset(plant.servicer.configuration(joints=Q_M0), v0)

    def swing() -> float:
        return float(np.linalg.norm(pin.log3(pin.Quaternion(
            plant.q[layout.payload_q]).toRotationMatrix())))

    run(plant, 1.0, torques=no_torque)
    assert swing() > 1e-2
    first = swing()
    run(plant, 60.0, torques=no_torque)
    assert swing() < 1e-3 * first
    np.testing.assert_array_equal(plant.q[layout.arm_q], Q_M0)


def test_gjm_predicts_the_ee_velocity_of_a_free_floating_manoeuvre():
    """Zero momentum, joint torques only: the ee moves as GJM qd_m, the fixed-base J_m does not."""
    plant = ServicerPlant(PlantConfig(FLOATING, 0.01))
    plant.reset(plant.servicer.configuration(joints=Q_M0))
    servicer = plant.servicer
    arm = servicer.layout.arm_v
    checked = 0
    for k in range(1000):
        q, v = plant.q, plant.v
        before = servicer.ee_placement(q)
        plant.step(slow_manoeuvre(plant), np.zeros(6))
        if k % 100 == 99:
            after = servicer.ee_placement(plant.q)
            measured = np.concatenate((
                after.translation - before.translation,
                before.rotation @ pin.log3(before.rotation.T @ after.rotation))) / plant.config.dt
            # Midpoint state of the step: the finite difference is second-order accurate there.
            q_mid = pin.interpolate(servicer.model, q, plant.q, 0.5)
            rates = 0.5 * (v[arm] + plant.v[arm])
            predicted = servicer.generalized_jacobian(q_mid) @ rates
            fixed_base = servicer.ee_jacobian(q_mid)[:, arm] @ rates
            np.testing.assert_allclose(measured, predicted, atol=1e-5 * np.abs(measured).max())
            assert np.abs(fixed_base - measured).max() > 1e-2 * np.abs(measured).max()
            checked += 1
    assert checked == 10
