"""Bad input: one clear error naming the field, and nothing integrated."""

import numpy as np
import pytest
from space_manipulator_dynamics.core.config import PayloadConfig, ServicerConfig, resolve_urdf
from space_manipulator_dynamics.core.model import ServicerModel
from space_manipulator_dynamics.core.plant import JointLock, PlantConfig, ServicerPlant


def test_missing_urdf_names_the_field(tmp_path):
    with pytest.raises(ValueError, match=r'servicer.urdf: file not found'):
        ServicerModel(ServicerConfig(urdf=str(tmp_path / 'nope.urdf')))


def test_malformed_urdf_names_the_field(tmp_path):
    bad = tmp_path / 'bad.urdf'
    bad.write_text('<robot name="x"><link name="base">')
    with pytest.raises(ValueError, match=r'servicer.urdf: cannot parse'):
        ServicerModel(ServicerConfig(urdf=str(bad)))


def test_negative_mass_in_urdf_is_rejected(tmp_path):
    text = resolve_urdf('servicer_7dof').read_text().replace(
        '<mass value="14"/>', '<mass value="-14"/>', 1)
    bad = tmp_path / 'negative.urdf'
    bad.write_text(text)
    with pytest.raises(ValueError, match=r'servicer.urdf: .*(mass|definite)'):
        ServicerModel(ServicerConfig(urdf=str(bad)))


def test_missing_ee_frame_names_the_field():
    with pytest.raises(ValueError, match=r'servicer.ee_frame'):
        ServicerModel(ServicerConfig(ee_frame='gripper'))


@pytest.mark.parametrize('kwargs, field', [
    ({'mode': 'floating'}, 'servicer.mode'),
    ({'payload': {'kind': 'glued'}}, 'payload.kind'),
    ({'payload': {'mass': -1.0}}, 'payload.mass'),
    ({'payload': {'mass': float('nan')}}, 'payload.mass'),
    ({'payload': {'inertia': (1.0, 1.0, 5.0)}}, 'payload.inertia'),
    ({'payload': {'stiffness': -2.0}}, 'payload.stiffness'),
])
def test_config_errors_name_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        if 'payload' in kwargs:
            PayloadConfig(**kwargs['payload'])
        else:
            ServicerConfig(**kwargs)


def test_plant_rejects_nan_and_wrong_sizes_and_keeps_its_state():
    plant = ServicerPlant(PlantConfig())
    q, v, t = plant.q, plant.v, plant.t
    bad = np.zeros(7)
    bad[2] = np.nan
    with pytest.raises(ValueError, match='joint_torque: contains NaN'):
        plant.step(bad, np.zeros(6))
    with pytest.raises(ValueError, match='joint_torque: expected 7 values, got 6'):
        plant.step(np.zeros(6), np.zeros(6))
    with pytest.raises(ValueError, match='base_wrench: contains NaN'):
        plant.step(np.zeros(7), [0, 0, np.inf, 0, 0, 0])
    np.testing.assert_array_equal(plant.q, q)
    np.testing.assert_array_equal(plant.v, v)
    assert plant.t == t
    with pytest.raises(ValueError, match='^v: contains NaN'):
        plant.reset(q, np.full(13, np.nan))


def test_locks_are_validated():
    with pytest.raises(ValueError, match='lock.joint'):
        JointLock(joint=0)
    with pytest.raises(ValueError, match='lock.joint'):
        ServicerPlant(PlantConfig(locks=(JointLock(joint=8),)))
    with pytest.raises(ValueError, match='plant.dt'):
        PlantConfig(dt=0.0)


def test_state_is_the_state_without_copies_and_read_only():
    plant = ServicerPlant(PlantConfig())
    q0, v0 = np.array(plant.q), np.full(13, 0.01)
    plant.reset(q0, v0)
    v0[0] = 1.0                               # the caller's arrays are not the state
    q, v = plant.state
    assert v[0] == 0.01
    np.testing.assert_array_equal(q, plant.q)
    with pytest.raises(ValueError, match='read-only'):
        q[0] = 1.0
    plant.step(np.zeros(7), np.zeros(6))
    np.testing.assert_array_equal(plant.state[1], plant.v)
    assert not plant.state[1].flags.writeable
    plant.lock_joint(2)
    assert plant.state[1][7] == 0.0 and not plant.state[1].flags.writeable
