"""spacegnc episode / launch with a joint failure (paper 002): --set locks a joint, a bad lock
exits 2 naming the field, --guidance picks the failure-aware baseline."""

import pytest
from spacegnc.cli import main


@pytest.mark.parametrize('command', ['episode', 'launch'])
@pytest.mark.parametrize('lock, message', [
    ('[{joint: 0}]', 'locks[0]: lock.joint: must be a joint number >= 1, got 0'),
    ('[{joint: 8}]', 'locks[0].joint: must be an arm joint 1..7, got 8'),
    ('[{joint: 3, time: -1}]', 'locks[0]: lock.time: must be >= 0, got -1'),
])
def test_a_bad_lock_exits_2_naming_the_field(command, lock, message, capsys):
    assert main([command, '--set', f'locks={lock}', '--duration', '30',
                 '--out', '/tmp/unused']) == 2
    assert message in capsys.readouterr().err


def test_a_failure_mid_episode_with_the_aware_baseline(tmp_path, capsys):
    assert main(['episode', '--seed', '3', '--set', 'locks=[{joint: 5, time: 30}]',
                 '--guidance', 'classical_aware', '--duration', '60',
                 '--out', str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    assert 'classical_aware guidance' in printed and 'joint 5 locked at 30 s' in printed
    assert 'verdict: SUCCESS' in printed
