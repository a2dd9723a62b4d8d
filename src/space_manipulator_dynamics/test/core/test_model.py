"""Invariants of the servicer model, Pinocchio-style: each compares two independent routes."""

import numpy as np
import pinocchio as pin
import pytest
from space_manipulator_dynamics.core.config import PayloadConfig, ServicerConfig
from space_manipulator_dynamics.core.model import ServicerModel

Q_M0 = np.deg2rad([0.0, 285.0, 0.0, 210.0, 0.0, 75.0, 0.0])


def random_state(servicer: ServicerModel, rng: np.random.Generator):
    q = pin.randomConfiguration(servicer.model, -np.pi * np.ones(servicer.nq),
                                np.pi * np.ones(servicer.nq))
    return q, rng.normal(scale=0.2, size=servicer.nv)


@pytest.fixture(params=['servicer_7dof', 'servicer_3dof'])
def servicer(request):
    return ServicerModel(ServicerConfig(urdf=request.param))


def test_ee_at_q_m0_is_on_the_base_x_axis():
    servicer = ServicerModel()
    ee = servicer.ee_placement(servicer.configuration(joints=Q_M0))
    np.testing.assert_allclose(ee.translation, [2.27646, 0.0, 0.0], atol=1e-5)
    np.testing.assert_allclose(ee.rotation, np.eye(3), atol=1e-12)
    assert servicer.total_mass == pytest.approx(805.0 - 2.0)


def test_paper_003_arm_stands_vertical_at_its_initial_joints():
    servicer = ServicerModel(ServicerConfig(urdf='servicer_3dof'))
    ee = servicer.ee_placement(servicer.configuration(joints=[0.0, np.pi / 2, 0.0]))
    np.testing.assert_allclose(ee.translation, [0.0, 0.0, 0.6 + 0.1273 + 0.612 + 0.5723],
                               atol=1e-12)
    assert servicer.total_mass == pytest.approx(1000.0 + 7.10 + 12.7 + 4.27)


def test_mass_matrix_is_symmetric_positive_definite(servicer):
    rng = np.random.default_rng(1)
    for _ in range(20):
        q, _ = random_state(servicer, rng)
        inertia = servicer.mass_matrix(q)
        np.testing.assert_array_equal(inertia, inertia.T)
        assert np.linalg.eigvalsh(inertia).min() > 0.0


def test_h_qdd_plus_c_qd_equals_rnea(servicer):
    rng = np.random.default_rng(2)
    for _ in range(20):
        q, v = random_state(servicer, rng)
        a = rng.normal(size=servicer.nv)
        lhs = servicer.mass_matrix(q) @ a + servicer.coriolis_matrix(q, v) @ v
        np.testing.assert_allclose(lhs, servicer.inverse_dynamics(q, v, a), atol=1e-9)


def test_aba_inverts_the_equations_of_motion(servicer):
    rng = np.random.default_rng(3)
    for _ in range(20):
        q, v = random_state(servicer, rng)
        tau = rng.normal(size=servicer.nv)
        expected = np.linalg.solve(servicer.mass_matrix(q),
                                   tau - servicer.coriolis_matrix(q, v) @ v)
        np.testing.assert_allclose(servicer.forward_dynamics(q, v, tau), expected, atol=1e-9)
        np.testing.assert_allclose(servicer.inverse_mass_matrix(q),
                                   np.linalg.inv(servicer.mass_matrix(q)), atol=1e-9)


def test_hdot_minus_2c_is_skew_symmetric(servicer):
    rng = np.random.default_rng(4)
    h = 1e-6
    for _ in range(10):
        q, v = random_state(servicer, rng)
        # Hdot along the motion, by central differences on the configuration manifold.
        h_dot = (servicer.mass_matrix(pin.integrate(servicer.model, q, v * h))
                 - servicer.mass_matrix(pin.integrate(servicer.model, q, -v * h))) / (2 * h)
        n = h_dot - 2.0 * servicer.coriolis_matrix(q, v)
        scale = np.abs(h_dot).max()
        np.testing.assert_allclose(n + n.T, 0.0, atol=1e-6 * scale)
        # Not vacuous: Hdot itself is far from skew-symmetric.
        assert np.abs(h_dot + h_dot.T).max() > 1e-3 * scale


def test_ee_jacobian_matches_finite_differences_of_motion(servicer):
    rng = np.random.default_rng(5)
    h = 1e-6
    for _ in range(10):
        q, v = random_state(servicer, rng)
        before = servicer.ee_placement(pin.integrate(servicer.model, q, -v * h))
        after = servicer.ee_placement(pin.integrate(servicer.model, q, v * h))
        linear = (after.translation - before.translation) / (2 * h)
        angular = before.rotation @ pin.log3(before.rotation.T @ after.rotation) / (2 * h)
        twist = servicer.ee_jacobian(q) @ v
        np.testing.assert_allclose(twist[:3], linear, atol=1e-6)
        np.testing.assert_allclose(twist[3:], angular, atol=1e-6)


def test_gjm_singular_values_are_those_of_the_gjm():
    servicer = ServicerModel()
    q = servicer.configuration(joints=Q_M0)
    gjm = servicer.generalized_jacobian(q)
    assert gjm.shape == (6, 7)
    np.testing.assert_allclose(servicer.gjm_singular_values(q),
                               np.linalg.svd(gjm, compute_uv=False))
    # Stretching the arm straight (all joints 0) loses a direction: the GJM becomes singular.
    assert servicer.gjm_singular_values(servicer.configuration(joints=np.zeros(7)))[-1] < 1e-9
    assert servicer.gjm_singular_values(q)[-1] > 0.1


def test_rigid_payload_adds_its_mass_and_a_ball_joint_adds_three_dofs():
    bare = ServicerModel()
    rigid = ServicerModel(ServicerConfig(payload=PayloadConfig(kind='rigid', mass=20.0)))
    ball = ServicerModel(ServicerConfig(payload=PayloadConfig(kind='spherical', mass=20.0)))
    assert rigid.total_mass == pytest.approx(bare.total_mass + 20.0)
    assert (rigid.nq, rigid.nv) == (bare.nq, bare.nv)
    assert (ball.nq, ball.nv) == (bare.nq + 4, bare.nv + 3)
    assert ball.layout.n_arm == 7 and ball.layout.payload_v == slice(13, 16)
    # With the ball joint at rest the payload sits where the rigid one does: same GJM.
    q = rigid.configuration(joints=Q_M0)
    q_ball = ball.configuration(joints=Q_M0)
    np.testing.assert_allclose(ball.generalized_jacobian(q_ball), rigid.generalized_jacobian(q),
                               atol=1e-12)
    assert not np.allclose(bare.generalized_jacobian(q), rigid.generalized_jacobian(q))


def test_visual_shapes_follow_the_links():
    from space_manipulator_dynamics.core.visuals import ServicerVisuals
    servicer = ServicerModel()
    visuals = ServicerVisuals(servicer)
    q = servicer.configuration((1.0, 0.0, 0.0), joints=Q_M0)
    shapes = {shape.name: shape for shape in visuals.shapes(q)}
    assert len(shapes) == 8 and shapes['base_link_0'].kind == 'box'
    np.testing.assert_allclose(shapes['base_link_0'].size, (1.6, 1.6, 1.6))
    np.testing.assert_allclose(shapes['base_link_0'].placement.translation, (1.0, 0.0, 0.0))
    # The last link's cylinder ends at the ee: its centre is half its length behind it.
    ee = servicer.ee_placement(q)
    link7 = shapes['link7_0']
    np.testing.assert_allclose(link7.placement.translation,
                               ee.translation - ee.rotation[:, 0] * link7.size[2] / 2,
                               atol=1e-12)


def test_inertia_matrices_mirror_the_triangle_pinocchio_fills(servicer):
    rng = np.random.default_rng(2)
    for _ in range(5):
        q, _ = random_state(servicer, rng)
        for full, algorithm in ((servicer.mass_matrix(q), pin.crba),
                                (servicer.inverse_mass_matrix(q), pin.computeMinverse)):
            upper = algorithm(servicer.model, servicer.model.createData(), q)
            np.testing.assert_array_equal(full, np.triu(upper) + np.triu(upper, 1).T)
        np.testing.assert_allclose(servicer.inverse_mass_matrix(q) @ servicer.mass_matrix(q),
                                   np.eye(servicer.nv), atol=1e-9)
