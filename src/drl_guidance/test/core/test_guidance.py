"""The classical DLS baseline and the motion-synchronisation episode it closes."""

import numpy as np
import pinocchio as pin
import pytest
from drl_guidance.core.classical import DlsConfig, DlsGuidance, relative_goal_twist
from episode_loop.core.loop import EpisodeSim
from episode_loop.tasks.motion_sync import (
    Q_M0_DEG,
    MotionSyncScenario,
    Randomisation,
    episode_setup,
    sample_scenario,
)
from target_sim.core.geometry import TargetGeometry

Q_M0 = np.deg2rad(Q_M0_DEG)


def baseline() -> DlsGuidance:
    return DlsGuidance(nominal_joints=Q_M0)


def test_dls_rates_move_the_ee_toward_the_goal_within_the_rate_limit():
    sim = EpisodeSim(episode_setup(MotionSyncScenario(joint_offsets_deg=(5, -5, 5, -5, 5, -5, 5))))
    nav = sim.nav_state()
    rates = baseline()(nav)
    assert np.abs(rates).max() <= DlsConfig().max_joint_rate + 1e-15
    servicer = sim.plant.servicer
    q = sim.plant.q
    jac = servicer.ee_jacobian(q)[:, servicer.layout.arm_v]
    ee = servicer.ee_placement(q)
    position_error = nav.goal.translation - ee.translation
    attitude_error = pin.log3(nav.goal.rotation @ ee.rotation.T)
    twist = jac @ rates
    assert twist[:3] @ position_error > 0.0
    assert twist[3:] @ attitude_error > 0.0


def test_goal_is_still_relative_to_a_synchronised_base_and_drifts_with_omega_err():
    synced = EpisodeSim(episode_setup(
        MotionSyncScenario(omega_trg_deg=3.0, grasp_point=(0.3, -0.2))))
    np.testing.assert_allclose(relative_goal_twist(synced.nav_state()), 0.0, atol=1e-15)
    drifting = EpisodeSim(episode_setup(
        MotionSyncScenario(omega_trg_deg=3.0, omega_err_deg=0.5, grasp_point=(0.3, -0.2))))
    relative = relative_goal_twist(drifting.nav_state())
    assert relative[3] == pytest.approx(np.deg2rad(0.5))
    assert np.linalg.norm(relative[:3]) > 1e-3


def test_scenarios_are_validated_field_by_field():
    with pytest.raises(ValueError, match='grasp_point'):
        MotionSyncScenario(grasp_point=(2.0, 0.0))
    with pytest.raises(ValueError, match='joint_offsets_deg'):
        MotionSyncScenario(joint_offsets_deg=(0.0,) * 6)
    with pytest.raises(ValueError, match='omega_trg_deg'):
        MotionSyncScenario(omega_trg_deg=float('nan'))
    with pytest.raises(ValueError, match='guidance_period'):
        MotionSyncScenario(guidance_period=0.25)


def test_sampling_is_reproducible_and_inside_the_papers_ranges():
    draws = [sample_scenario(np.random.default_rng(seed)) for seed in range(200)]
    again = sample_scenario(np.random.default_rng(7))
    assert again == draws[7]
    omegas = np.array([d.omega_trg_deg for d in draws])
    offsets = np.array([d.base_offset for d in draws])
    joints = np.array([d.joint_offsets_deg for d in draws])
    grasp = np.array([np.hypot(*d.grasp_point) for d in draws])
    assert -3.0 <= omegas.min() < -2.5 and 2.5 < omegas.max() <= 3.0
    assert np.abs(offsets).max() <= 0.25 and np.abs(offsets).max() > 0.2
    assert np.abs(joints).max() <= 15.0 and np.abs(joints).max() > 14.0
    assert grasp.max() <= 0.6 * TargetGeometry().radius
    radii = [sample_scenario(np.random.default_rng(s), Randomisation(target_radius=(0.5, 1.5)))
             .target.radius for s in range(50)]
    assert 0.5 <= min(radii) < 0.7 and 1.3 < max(radii) <= 1.5
