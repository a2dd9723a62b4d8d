"""The frame tree for TF: its transforms compose to Pinocchio's placements, whatever q."""

import numpy as np
import pinocchio as pin
import pytest
from space_manipulator_dynamics.core.config import PayloadConfig, ServicerConfig
from space_manipulator_dynamics.core.frames import (
    WORLD,
    FrameTransform,
    ServicerFrames,
    placement_transform,
)
from space_manipulator_dynamics.core.model import ServicerModel


def _se3(t: FrameTransform) -> pin.SE3:
    return pin.XYZQUATToSE3(np.concatenate((t.translation, t.quaternion)))


def _world_placements(transforms: list[FrameTransform]) -> dict[str, pin.SE3]:
    """Every child's placement in world, composing parent before child."""
    placed = {WORLD: pin.SE3.Identity()}
    pending = list(transforms)
    while pending:
        t = next(t for t in pending if t.parent in placed)
        placed[t.child] = placed[t.parent] * _se3(t)
        pending.remove(t)
    return placed


@pytest.mark.parametrize('urdf, links', [
    ('servicer_7dof', ('base_link', *(f'link{i}' for i in range(1, 8)), 'ee')),
    ('servicer_3dof', None)])
def test_transforms_compose_to_every_link_placement(urdf, links):
    servicer = ServicerModel(ServicerConfig(urdf=urdf))
    frames = ServicerFrames(servicer)
    if links is not None:
        assert frames.links == links
    assert frames.root == 'base_link'
    rng = np.random.default_rng(3)
    q = servicer.configuration(rng.normal(size=3), rng.normal(size=4),
                               rng.uniform(-3, 3, servicer.layout.n_arm))
    moving, static = frames.transforms(q), frames.static_transforms()
    assert {t.child for t in moving} | {t.child for t in static} == set(frames.links)
    assert next(t for t in moving if t.child == 'base_link').parent == WORLD
    placed = _world_placements(moving + static)
    data = servicer.model.createData()
    pin.framesForwardKinematics(servicer.model, data, q)
    for name in frames.links:
        expected = data.oMf[servicer.model.getFrameId(name)]
        assert np.abs(placed[name].homogeneous - expected.homogeneous).max() < 1e-12, name
    assert np.abs(placed['ee'].homogeneous - servicer.ee_placement(q).homogeneous).max() < 1e-12


def test_only_fixed_joints_are_static_and_they_do_not_move():
    servicer = ServicerModel()
    frames = ServicerFrames(servicer)
    (ee,) = frames.static_transforms()
    assert (ee.parent, ee.child) == ('link7', 'ee')
    np.testing.assert_allclose(ee.translation, [0.25, 0.0, 0.0])
    np.testing.assert_allclose(ee.quaternion, [0.0, 0.0, 0.0, 1.0])
    assert all(t.child != 'ee' for t in frames.transforms(servicer.configuration()))


def test_a_payload_frame_is_no_urdf_link():
    servicer = ServicerModel(ServicerConfig(payload=PayloadConfig(kind='rigid', mass=10.0)))
    assert 'payload' not in ServicerFrames(servicer).links


def test_placement_transform_normalises_the_quaternion():
    t = placement_transform(WORLD, 'target', np.array([1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 2.0]))
    assert (t.parent, t.child) == (WORLD, 'target')
    np.testing.assert_array_equal(t.quaternion, [0.0, 0.0, 0.0, 1.0])
