"""The coal distances of :mod:`collision` against an independent computation.

The reference is a convex minimisation with scipy over the capsules' axis segments (a capsule's
distance to a convex set is its segment's distance minus the radius), written from the shapes'
definitions, not from coal.
"""

import re

import numpy as np
import pinocchio as pin
import pytest
from scipy.optimize import minimize, minimize_scalar
from space_manipulator_dynamics.core.collision import (
    ARM_LINKS_7DOF,
    BoxObstacle,
    CollisionScene,
    CylinderObstacle,
)
from space_manipulator_dynamics.core.config import ServicerConfig, resolve_urdf
from space_manipulator_dynamics.core.model import load_urdf_model

URDF = resolve_urdf('servicer_3dof')
RADIUS = 0.04
BODY = BoxObstacle('body', (0.4, 0.5, 0.3), (0.05, -0.1, 0.0))


@pytest.fixture(scope='module')
def model():
    return load_urdf_model(ServicerConfig(urdf='servicer_3dof'))


def scene(model, urdf=URDF, obstacles=(BODY,)):
    return CollisionScene(model, urdf, obstacles=obstacles)


def segment(sc: CollisionScene, link: str):
    """World end points of the link's capsule axis (the URDF cylinder's axis)."""
    gid = sc.geometry.getGeometryId(link)
    placement = sc.geometry_data.oMg[gid]
    half = sc.geometry.geometryObjects[gid].geometry.halfLength
    axis = placement.rotation[:, 2]
    return placement.translation - half * axis, placement.translation + half * axis


def segment_box_distance(a, b, box_pose: pin.SE3, box: BoxObstacle) -> float:
    """Distance of segment ab to the box (>= 0), by a bounded 1-D convex minimisation."""
    half = np.asarray(box.size) / 2.0
    centre = np.asarray(box.center)

    def gap(s: float) -> float:
        local = box_pose.actInv(a + s * (b - a)) - centre
        return float(np.linalg.norm(local - np.clip(local, -half, half)))

    return min(minimize_scalar(gap, bounds=(0.0, 1.0), method='bounded',
                               options={'xatol': 1e-10}).fun, gap(0.0), gap(1.0))


def segment_segment_distance(a, b, c, d) -> float:
    def gap(x):
        return float(np.linalg.norm(a + x[0] * (b - a) - c - x[1] * (d - c)))
    starts = [(0.5, 0.5), (0.0, 0.0), (1.0, 1.0), (0.0, 1.0), (1.0, 0.0)]
    return min(minimize(gap, s, bounds=[(0, 1), (0, 1)], method='L-BFGS-B',
                        options={'ftol': 1e-14, 'gtol': 1e-12}).fun for s in starts)


def configuration(model, joints, base=(0.0, 0.0, -0.6)):
    q = pin.neutral(model)
    q[:3] = base
    q[7:] = joints
    return q


def test_pairs_skip_the_adjacent_ones(model):
    assert scene(model).pairs == (
        ('link1', 'body'), ('link1', 'link3'), ('link2', 'base_link'), ('link2', 'body'),
        ('link3', 'base_link'), ('link3', 'body'))


def test_capsule_box_and_capsule_capsule_match_the_reference(model):
    sc = scene(model)
    rng = np.random.default_rng(3)
    pairs = sc.pairs
    checked = 0
    for _ in range(40):
        q = configuration(model, rng.uniform(-np.pi, np.pi, 3))
        rotation = pin.rpy.rpyToMatrix(*rng.uniform(-np.pi, np.pi, 3))
        pose = pin.SE3(rotation, rng.uniform([-0.2, -1.0, -0.2], [1.2, 1.0, 1.4]))
        distances = sc.update(q, pose)
        for k, (arm, other) in enumerate(pairs):
            a, b = segment(sc, arm)
            if other == 'body':
                expected = segment_box_distance(a, b, pose, BODY) - RADIUS
            elif other == 'base_link':
                base_box = BoxObstacle('base', (1.0, 2.0, 1.0))
                expected = segment_box_distance(a, b, pin.SE3(np.eye(3), q[:3]), base_box) - RADIUS
            else:
                expected = segment_segment_distance(a, b, *segment(sc, other)) - 2 * RADIUS
            if expected > 1e-3:          # the reference is exact only for separated shapes
                assert distances.distance[k] == pytest.approx(expected, abs=1e-6), (arm, other)
                gap = distances.point_other[k] - distances.point_arm[k]
                assert np.linalg.norm(gap) == pytest.approx(distances.distance[k], abs=1e-6)
                np.testing.assert_allclose(gap / np.linalg.norm(gap), distances.normal[k],
                                           atol=1e-6)
                checked += 1
    assert checked > 150


def test_overlap_is_a_negative_distance_of_the_penetration_depth(model):
    sc = scene(model, obstacles=(BoxObstacle('body', (0.4, 0.4, 0.4)),))
    q = configuration(model, [0.0, np.pi / 2, 0.0])   # arm straight up the mount's z axis
    # box face at x = 0.02: the capsule axis (x = 0) is 0.02 m from it, radius 0.04 inside
    distances = sc.update(q, pin.SE3(np.eye(3), np.array([0.22, 0.0, 0.8])))
    assert distances.collision
    k = sc.pairs.index(('link3', 'body'))
    assert distances.distance[k] == pytest.approx(0.02 - RADIUS, abs=1e-6)
    distances = sc.update(q, pin.SE3(np.eye(3), np.array([0.30, 0.0, 0.8])))
    assert not distances.collision
    assert distances.distance[k] == pytest.approx(0.10 - RADIUS, abs=1e-6)


def test_point_jacobian_matches_finite_differences(model):
    sc = scene(model)
    rng = np.random.default_rng(5)
    q = configuration(model, rng.uniform(-1.0, 1.0, 3))
    distances = sc.update(q, pin.SE3(np.eye(3), np.array([0.8, 0.0, 0.6])))
    k = sc.pairs.index(('link3', 'body'))
    point = distances.point_arm[k]
    jacobian = sc.point_jacobian('link3', point)
    oMj = sc.data.oMi[sc.link_joints['link3']].copy()
    local = oMj.actInv(point)
    for i in range(model.nv):
        dv = np.zeros(model.nv)
        dv[i] = 1e-7
        pin.forwardKinematics(model, sc.data, pin.integrate(model, q, dv))
        moved = sc.data.oMi[sc.link_joints['link3']].act(local)
        np.testing.assert_allclose((moved - point) / 1e-7, jacobian[:, i], atol=1e-5)


def _urdf_with(tmp_path, pattern: str, replacement: str):
    text = URDF.read_text()
    edited, count = re.subn(pattern, replacement, text, count=1, flags=re.S)
    assert count == 1
    path = tmp_path / 'edited.urdf'
    path.write_text(edited)
    return path


def test_a_checked_link_without_collision_geometry_is_an_error(model, tmp_path):
    path = _urdf_with(tmp_path, r'(<link name="link3">.*?)<collision>.*?</collision>', r'\1')
    with pytest.raises(ValueError, match=r"collision\.link3: link 'link3' has no <collision>"):
        scene(model, path)


def test_a_degenerate_cylinder_is_an_error(model, tmp_path):
    path = _urdf_with(tmp_path, r'(<link name="link2">.*?<collision>.*?)radius="0.04"',
                      r'\1radius="0"')
    with pytest.raises(ValueError, match=r'collision\.link2: degenerate cylinder'):
        scene(model, path)


@pytest.mark.parametrize('size', [(0.4, 0.0, 0.3), (0.4, -0.1, 0.3)])
def test_a_degenerate_box_is_an_error(size):
    with pytest.raises(ValueError, match=r'body\.size: a degenerate box'):
        BoxObstacle('body', size)


def test_an_obstacle_on_the_arm_at_start_is_an_error(model):
    sc = scene(model)
    q = configuration(model, [0.0, np.pi / 2, 0.0])
    distances = sc.update(q, pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.9])))
    with pytest.raises(ValueError, match=r'obstacles\.body: body is -.* m from link2 at'):
        sc.check_clear(distances)


def segment_cylinder_distance(a, b, cylinder_pose: pin.SE3, cylinder: CylinderObstacle) -> float:
    """Distance of segment ab to the solid cylinder (axis: the obstacle frame's x), >= 0."""
    centre = np.asarray(cylinder.center)

    def gap(s: float) -> float:
        local = cylinder_pose.actInv(a + s * (b - a)) - centre
        axial = max(abs(local[0]) - cylinder.length / 2.0, 0.0)
        radial = max(float(np.hypot(local[1], local[2])) - cylinder.radius, 0.0)
        return float(np.hypot(axial, radial))

    return min(minimize_scalar(gap, bounds=(0.0, 1.0), method='bounded',
                               options={'xatol': 1e-10}).fun, gap(0.0), gap(1.0))


def test_the_7dof_arm_against_a_cylinder_and_panels_matches_the_reference():
    """The 7-DOF servicer's capsules (radius 0.06 m) against the paper-000 target's body (a
    cylinder along its x) and panels (thin boxes), without the link-link pairs; ``closest``
    agrees with ``update``."""
    config = ServicerConfig()
    model = load_urdf_model(config)
    obstacles = (CylinderObstacle('body', 0.5, 0.4, (0.1, 0.0, 0.0)),
                 BoxObstacle('panel', (0.02, 0.8, 0.3), (0.0, 0.9, 0.0)))
    sc = CollisionScene(model, resolve_urdf(config.urdf), ARM_LINKS_7DOF, obstacles=obstacles,
                        self_collision=False)
    assert all(other in ('base_link', 'body', 'panel') for _, other in sc.pairs)
    assert len(sc.pairs) == 6 + 7 * 2                 # link1 sits on the base
    rng = np.random.default_rng(11)
    checked = 0
    for _ in range(30):
        q = pin.neutral(model)
        q[7:] = rng.uniform(-np.pi, np.pi, 7)
        rotation = pin.rpy.rpyToMatrix(*rng.uniform(-np.pi, np.pi, 3))
        pose = pin.SE3(rotation, rng.uniform([1.0, -1.5, -1.5], [3.5, 1.5, 1.5]))
        distances = sc.update(q, pose)
        # GJK warm-starts from the last call: on the cylinder, the same pair to its tolerance
        assert sc.closest(q, pose) == (distances.closest,
                                       pytest.approx(distances.distance.min(), abs=1e-6))
        for k, (arm, other) in enumerate(sc.pairs):
            a, b = segment(sc, arm)
            if other == 'body':     # GJK on a curved shape stops at its tolerance, ~1e-6 m
                expected, tolerance = (segment_cylinder_distance(a, b, pose, obstacles[0])
                                       - 0.06), 1e-5
            elif other == 'panel':
                expected, tolerance = segment_box_distance(a, b, pose, obstacles[1]) - 0.06, 1e-6
            else:
                continue
            if expected > 1e-3:
                assert distances.distance[k] == pytest.approx(expected, abs=tolerance), (arm,
                                                                                       other)
                checked += 1
    assert checked > 300


@pytest.mark.parametrize('radius, length', [(0.0, 0.4), (0.5, -0.1), (float('nan'), 0.4)])
def test_a_degenerate_cylinder_obstacle_is_an_error(radius, length):
    with pytest.raises(ValueError, match=r'body\.(radius|length): a degenerate cylinder'):
        CylinderObstacle('body', radius, length)
