"""The post_grasp campaign system: paper 001's shipped cases, their checks and their rows."""

import numpy as np
import pytest
from drl_guidance.core.policy_check import SHIPPED_POLICIES, SHIPPED_POLICY
from episode_loop.tasks.post_grasp import TASK, PostGraspScenario
from monte_carlo.campaign import load_campaign, shipped_scenarios
from monte_carlo.core.scenario_file import parse_campaign, run_spec
from monte_carlo.core.systems import get_system
from monte_carlo.motion_sync_system import guidance_setup
from monte_carlo.post_grasp_system import SYSTEM

CASES = ('post_grasp', 'post_grasp_mass', 'post_grasp_spherical', 'post_grasp_spin',
         'post_grasp_damping')


def campaign(**data):
    return parse_campaign({'system': 'post_grasp', **data}, 'test')


def test_the_system_is_installed_and_ships_the_four_cases_and_the_damping_sweep():
    assert get_system('post_grasp') is SYSTEM
    assert set(CASES) <= set(shipped_scenarios())
    for name in CASES:
        spec = load_campaign(name)
        assert spec.system == 'post_grasp' and spec.runs >= 100
        SYSTEM.validate(spec)


@pytest.mark.parametrize('data, message', [
    ({'fixed': {'target': {'mass': -1.0}}}, 'geometry.mass'),
    ({'fixed': {'target': {'mass': float('nan')}}},
     'geometry.mass: must be a positive number, got nan'),
    ({'fixed': {'payload_kind': 'hinge'}}, 'payload_kind'),
    ({'fixed': {'goal_position': [5.0, 0.0, 0.0]}}, 'goal_position'),
    ({'randomisation': {'mass': [200.0, 10.0]}}, 'randomisation.mass: expected 0 < low'),
    ({'randomisation': {'mass': [-10.0, 10.0]}}, 'randomisation.mass: expected 0 < low'),
    ({'distributions': {'target.mass': {'dist': 'uniform', 'low': -10.0, 'high': 10.0}}},
     'distributions.target.mass = -10.0'),
])
def test_a_bad_file_is_one_error_naming_the_field(data, message):
    with pytest.raises(ValueError, match=message.replace('.', r'\.')):
        SYSTEM.validate(campaign(**data))


def test_a_run_gives_paper_001s_columns_on_the_ball_joint():
    spec = campaign(fixed={'duration': 6.0, 'payload_kind': 'spherical'},
                    randomisation={'mass': [10.0, 200.0], 'residual_spin_deg': 5.0})
    SYSTEM.validate(spec)
    rows = list(SYSTEM.run_batch([run_spec(spec, 0), run_spec(spec, 1)]))
    assert [row['run'] for row in rows] == [0, 1]
    for row in rows:
        assert row['payload_kind'] == 'spherical' and 10.0 <= row['mass'] <= 200.0
        assert 0.0 < row['residual_spin_deg'] <= 5.0 * np.sqrt(3)
        assert row['max_joint_angle_deg'] > 0.0
        assert np.isfinite(row['final_ee_attitude_deg'])
        assert set(SYSTEM.parameters) <= set(row)
    assert rows[0]['mass'] != rows[1]['mass']
    again = list(SYSTEM.run_batch([run_spec(spec, 1)]))[0]
    assert again['final_across'] == rows[1]['final_across']            # a run is its seed


def test_a_policy_trained_for_another_task_is_refused_naming_the_field():
    with pytest.raises(ValueError, match=r"^guidance: cannot use '.*motion_sync_ppo.pt': "
                                         r".*meta\.trained_by is 'spacegnc train motion_sync'"):
        SYSTEM.validate(campaign(guidance=str(SHIPPED_POLICY)))


def test_ppo_names_the_policy_shipped_for_post_grasp():
    SYSTEM.validate(campaign(guidance='ppo'))
    setup = guidance_setup(TASK.setup(PostGraspScenario()).guidance, 'ppo')
    assert setup.policy_file == str(SHIPPED_POLICIES['post_grasp'])


def test_a_law_that_is_no_policy_needs_no_training():
    SYSTEM.validate(campaign(guidance='classical_aware'))     # the health-aware DLS: no file
