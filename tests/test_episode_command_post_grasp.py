"""spacegnc episode post_grasp: paper 001's case 1 in process, its scenario files and their
bad input (exit 2 naming the field)."""

import pytest
from drl_guidance.core.policy_check import SHIPPED_POLICY
from spacegnc.cli import main


def test_a_post_grasp_episode_runs_and_exits_on_its_verdict(tmp_path, capsys):
    assert main(['episode', 'post_grasp', '--seed', '3', '--duration', '60',
                 '--out', str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    assert 'post-grasp reconfiguration' in printed and '20.0 kg rigid target' in printed
    assert 'verdict: SUCCESS' in printed
    assert (tmp_path / 'ee_errors.png').is_file()


def test_a_post_grasp_scenario_file_is_told_by_its_keys(tmp_path, capsys):
    scenario = tmp_path / 'ball.yaml'
    scenario.write_text('payload_kind: spherical\ntarget: {mass: 50.0}\n'
                        'residual_spin_deg: [1.0, 0.0, 0.0]\n')
    assert main(['episode', str(scenario), '--duration', '3', '--out', str(tmp_path)]) == 1
    assert '50.0 kg spherical target' in capsys.readouterr().out


@pytest.mark.parametrize(('text', 'field'), [
    ('payload_kind: hinge\n', 'payload_kind'),
    ('payload_kind: rigid\ntarget: {mass: -3.0}\n', 'geometry.mass'),
    ('payload_kind: rigid\ntarget: {mass: .nan}\n', 'geometry.mass'),
    ('goal_position: [5.0, 0.0, 0.0]\n', 'goal_position'),
])
def test_bad_input_exits_2_naming_the_field(tmp_path, capsys, text, field):
    scenario = tmp_path / 'bad.yaml'
    scenario.write_text(text)
    assert main(['episode', str(scenario), '--out', str(tmp_path)]) == 2
    assert f'{field}: ' in capsys.readouterr().err


def test_a_policy_trained_for_another_task_exits_2(tmp_path, capsys):
    """Motion synchronisation's policy: refused, as `spacegnc mc` refuses it."""
    assert main(['episode', 'post_grasp', '--guidance', str(SHIPPED_POLICY),
                 '--out', str(tmp_path)]) == 2
    assert "meta.trained_by is 'spacegnc train motion_sync'" in capsys.readouterr().err
