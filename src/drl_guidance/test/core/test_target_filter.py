"""The safety filter on the 7-DOF servicer (issue 15): the clearance rates with the base turning
against finite differences, and the filter keeping the classical law off the target's face
where it drives the ee into it without."""

from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest
from drl_guidance.core.pair_rates import target_clearance
from drl_guidance.core.safety_filter import FilteredGuidance
from drl_guidance.core.selection import build_guidance, select_guidance
from episode_loop.core.loop import EpisodeSim
from episode_loop.core.nav_state import NavState
from episode_loop.core.pose_errors import Thresholds
from episode_loop.core.run import run_episode
from episode_loop.tasks.motion_sync import MotionSyncScenario, episode_setup
from episode_loop.tasks.post_grasp import PostGraspScenario
from episode_loop.tasks.post_grasp import episode_setup as post_grasp_setup

#: The goal on the target's face (standoff 0): the ee capsule's 6 cm radius must go into it.
ON_THE_FACE = MotionSyncScenario(omega_trg_deg=2.0, base_offset=(0.02, -0.01, 0.01),
                                 joint_offsets_deg=(1.0, -1.5, 1.0, 2.0, -1.0, 1.5, -2.0),
                                 grasp_point=(0.1, -0.05), standoff=0.0, duration=30.0,
                                 thresholds=Thresholds(hold_time=4.0))


def run(scenario: MotionSyncScenario, guidance: str):
    setup = episode_setup(scenario)
    setup = replace(setup, guidance=select_guidance(setup.guidance, guidance))
    law = build_guidance(setup.guidance)
    return run_episode(setup, law), law


def test_clearance_rates_with_the_base_turning_match_finite_differences():
    setup = episode_setup(replace(ON_THE_FACE, standoff=0.4, omega_trg_deg=3.0))
    sim = EpisodeSim(setup)
    for _ in range(10):
        sim.step(np.full(7, 0.03))
    nav = sim.nav_state()
    assert np.linalg.norm(nav.v[3:6]) > 0.04          # the base turns (3 deg/s)
    geometry = target_clearance(setup.guidance)
    state = geometry.at(nav)
    rates = np.array([0.05, -0.04, 0.03, 0.05, -0.02, 0.04, 0.01])
    h = 1e-3        # coal's GJK stops at ~1e-6 m on the cylinder: a smaller step is its noise
    model = geometry.model
    q = pin.integrate(model, nav.q, h * np.concatenate((nav.v[:6], rates)))
    goal = pin.SE3(pin.exp3(h * nav.goal_twist[3:]) @ nav.goal.rotation,
                   nav.goal.translation + h * nav.goal_twist[:3])
    geometry.forget()
    later = geometry.at(NavState(nav.t + h, q, nav.v, goal, nav.goal_twist)).distances.distance
    predicted = state.gradient @ rates + state.drift
    np.testing.assert_allclose((later - state.distances.distance) / h, predicted, atol=1e-3)
    assert np.abs(state.drift).max() > 5e-3           # the turning counts


def test_the_filter_keeps_the_classical_law_off_the_face():
    blind, _ = run(ON_THE_FACE, 'classical')
    assert blind.min_clearance < -0.05 and blind.closest_pair == 'link7-body'
    filtered, law = run(ON_THE_FACE, 'classical+filter')
    assert isinstance(law, FilteredGuidance)
    margin = episode_setup(ON_THE_FACE).guidance.safety.margin
    assert filtered.min_clearance == pytest.approx(margin, abs=1e-3)
    stats = law.filter.stats
    assert stats.changed > 0 and stats.infeasible == 0
    assert np.abs(filtered.along[-1]) > margin        # held short of the goal inside the face


def test_a_nominal_episode_is_left_alone():
    scenario = replace(ON_THE_FACE, standoff=0.4, duration=15.0)
    blind, _ = run(scenario, 'classical')
    filtered, law = run(scenario, 'classical+filter')
    assert law.filter.stats.changed == 0
    np.testing.assert_allclose(filtered.along, blind.along, atol=1e-9)
    assert filtered.min_clearance == pytest.approx(blind.min_clearance, abs=1e-9)
    assert blind.min_clearance > 0.2


def test_a_learned_law_gets_the_filter_at_its_own_rate_bound():
    setup = episode_setup(ON_THE_FACE).guidance
    chosen = select_guidance(setup, 'ppo+filter')
    assert chosen.kind == 'policy' and chosen.safety.enabled
    law = build_guidance(chosen)
    assert law.filter.config.rate_limit == law.law.policy.max_joint_rate


def test_the_filter_is_refused_where_the_arm_holds_the_target():
    setup = post_grasp_setup(PostGraspScenario()).guidance
    with pytest.raises(ValueError, match=r'guidance: the safety filter keeps the arm off the '
                                         r'target; the post_grasp task does not'):
        select_guidance(setup, 'classical+filter')
