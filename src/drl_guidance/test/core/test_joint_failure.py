"""Paper 002's failure: a locked joint in the scenario, its health told to guidance (never to
the controller), and the failure-aware DLS that drops the locked joint's column."""

from dataclasses import replace

import numpy as np
import pytest
from drl_guidance.core.classical import DlsConfig, DlsGuidance
from drl_guidance.core.selection import build_guidance, select_guidance
from episode_loop.core.loop import EpisodeSim
from episode_loop.tasks.motion_sync import Q_M0_DEG, MotionSyncScenario, episode_setup
from space_manipulator_dynamics.core.plant import JointLock

Q_M0 = np.deg2rad(Q_M0_DEG)
OFF_GOAL = MotionSyncScenario(joint_offsets_deg=(5, -5, 5, -5, 5, -5, 5), duration=30.0)


def aware() -> DlsGuidance:
    return DlsGuidance(DlsConfig(failure_aware=True), nominal_joints=Q_M0)


@pytest.mark.parametrize('locks, field', [
    ([{'joint': 0}], r'locks\[0\].*joint.*>= 1'),
    ([{'joint': 8}], r'locks\[0\].joint: must be an arm joint 1..7'),
    ([{'joint': True}], r'locks\[0\].joint: expected an integer'),
    ([{'joint': 3, 'time': -1.0}], r'locks\[0\].*time: must be >= 0'),
    ([{'joint': 3, 'time': 30.0}], r'locks\[0\].time: must be before the end'),
])
def test_a_bad_lock_names_its_field(locks, field):
    from spacegnc_util.core.dataclass_io import from_dict
    with pytest.raises(ValueError, match=field):
        from_dict(MotionSyncScenario, {'duration': 30.0, 'locks': locks}, 'scenario')


def test_health_reports_a_failure_from_its_tick_on_and_the_locked_joint_stops():
    sim = EpisodeSim(episode_setup(replace(OFF_GOAL, locks=(JointLock(5, 0.9),))))
    guidance = aware()
    while sim.t < 0.9 - 1e-9:
        assert sim.nav_state().failed_joints == ()
        sim.step(guidance(sim.nav_state()))
    assert sim.nav_state().failed_joints == (5,)    # told at the tick the lock bites
    sim.step(guidance(sim.nav_state()))
    angle = sim.plant.q[7 + 4]
    for _ in range(10):
        sim.step(guidance(sim.nav_state()))
    assert sim.plant.q[7 + 4] == angle
    assert sim.plant.v[6 + 4] == 0.0


def test_the_aware_dls_gives_the_locked_joint_no_rate_and_is_the_dls_of_the_others():
    sim = EpisodeSim(episode_setup(OFF_GOAL))
    nav = replace(sim.nav_state(), failed_joints=(2,))
    rates = aware()(nav)
    assert rates[1] == 0.0
    assert np.abs(rates).max() > 1e-3
    # the unaware law ignores the health, and the healthy aware law is the unaware one
    unaware = DlsGuidance(nominal_joints=Q_M0)
    np.testing.assert_array_equal(unaware(nav), unaware(sim.nav_state()))
    np.testing.assert_array_equal(aware()(sim.nav_state()), unaware(sim.nav_state()))
    # the same rates as a DLS on the six remaining columns (the arm reduced by hand)
    servicer = unaware.servicer
    q = nav.q
    rotation_t = nav.base_rotation.T
    jac_w = servicer.ee_jacobian(q)[:, servicer.layout.arm_v]
    jac = np.vstack((rotation_t @ jac_w[:3], rotation_t @ jac_w[3:]))
    free = [0, 2, 3, 4, 5, 6]
    reduced = jac[:, free]
    cfg = DlsConfig()
    ee = servicer.ee_placement(q)
    import pinocchio as pin
    twist = np.concatenate((
        cfg.position_gain * rotation_t @ (nav.goal.translation - ee.translation),
        cfg.attitude_gain * rotation_t @ pin.log3(nav.goal.rotation @ ee.rotation.T)))
    pinv = reduced.T @ np.linalg.inv(reduced @ reduced.T + cfg.damping ** 2 * np.eye(6))
    expected = pinv @ twist + (np.eye(6) - pinv @ reduced) @ (
        cfg.nullspace_gain * (Q_M0[free] - nav.joints[free]))
    peak = np.abs(expected).max()
    if peak > cfg.max_joint_rate:
        expected *= cfg.max_joint_rate / peak
    np.testing.assert_allclose(rates[free], expected, rtol=0, atol=1e-12)


def test_health_naming_a_joint_the_arm_lacks_is_an_error_naming_the_field():
    nav = replace(EpisodeSim(episode_setup(OFF_GOAL)).nav_state(), failed_joints=(8,))
    with pytest.raises(ValueError, match='failed_joints'):
        aware()(nav)


def test_classical_aware_is_selected_by_name_and_built_aware():
    setup = episode_setup(OFF_GOAL).guidance
    chosen = select_guidance(setup, 'classical_aware')
    assert chosen.kind == 'dls_aware'
    assert build_guidance(chosen).config.failure_aware
    assert not build_guidance(select_guidance(setup, 'classical')).config.failure_aware


def test_the_aware_dls_reaches_the_goal_where_the_unaware_one_fights_a_joint_1_lock():
    """A short episode with joint 1 locked from the start: the aware law converges."""
    from episode_loop.core.run import run_episode
    scenario = replace(OFF_GOAL, duration=90.0, locks=(JointLock(1, 0.0),))
    result = run_episode(episode_setup(scenario), aware())
    assert result.verdict.first_entry is not None and result.verdict.first_entry < 60.0
