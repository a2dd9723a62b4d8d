"""ROS domains of a graph: a given id is checked (0..232), a picked one is free (no live
participant's port, no other graph's claim); ``spacegnc launch`` says how far the episode got.

The domains here are 140..150, this suite's own.
"""

from __future__ import annotations

import socket
import time

import pytest
import rclpy
from episode_loop.graph import (
    PORT_BASE,
    EpisodeGraph,
    GraphResult,
    check_domain_id,
    claim_free_domain,
    domain_in_use,
)
from spacegnc.cli import main


@pytest.mark.parametrize('value', [-1, 233, 300, True, 1.5, '7'])
def test_a_domain_id_outside_0_232_is_refused(value):
    with pytest.raises(ValueError, match=r'domain_id: must be an integer in 0\.\.232'):
        check_domain_id(value)
    with pytest.raises(ValueError, match='domain_id'):
        EpisodeGraph(None, '/nonexistent', domain_id=value)


@pytest.mark.parametrize('value', ['-1', '300'])
def test_spacegnc_launch_exits_2_on_a_bad_domain_id_before_starting_anything(
        tmp_path, capsys, value):
    out = tmp_path / 'launch'
    assert main(['launch', '--domain-id', value, '--duration', '3', '--out', str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith('spacegnc: error: domain_id: must be an integer in 0..232')
    assert not out.exists()


def test_a_live_participant_marks_its_domain_in_use():
    """What Fast DDS binds: the domain's discovery/unicast ports (7400 + 250 d ...)."""
    domain_id = next(d for d in range(140, 151) if not domain_in_use(d))
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain_id)
    try:
        node = rclpy.create_node('domain_probe', context=context)
        deadline = time.monotonic() + 5.0
        while not domain_in_use(domain_id) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert domain_in_use(domain_id)
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)
    deadline = time.monotonic() + 5.0
    while domain_in_use(domain_id) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not domain_in_use(domain_id)


def test_a_picked_domain_has_no_participant_and_no_other_graphs_claim(monkeypatch):
    free = [d for d in range(140, 151) if not domain_in_use(d)]
    assert len(free) >= 2
    taken, spare = free[:2]
    # A participant's socket on ``taken`` (participant 0's metatraffic unicast port)...
    occupant = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    occupant.bind(('127.0.0.1', PORT_BASE + 250 * taken + 10))
    try:
        assert domain_in_use(taken)
        monkeypatch.setenv('SPACEGNC_DOMAIN_IDS', f'{taken}-{taken}')
        with pytest.raises(ValueError, match='domain_id: no free ROS domain among'):
            claim_free_domain()                             # ...is never picked
        monkeypatch.setenv('SPACEGNC_DOMAIN_IDS', f'{min(free)}-{max(free)}')
        for _ in range(10):
            picked, claim = claim_free_domain()
            claim.close()
            assert picked != taken
    finally:
        occupant.close()
    # A domain another graph claimed is not picked until that graph releases it.
    monkeypatch.setenv('SPACEGNC_DOMAIN_IDS', f'{spare}-{spare}')
    graph = EpisodeGraph(None, '/nonexistent')
    assert graph.domain_id == spare
    with pytest.raises(ValueError, match='no free ROS domain'):
        EpisodeGraph(None, '/nonexistent')
    graph.release_domain()
    again = EpisodeGraph(None, '/nonexistent')
    assert again.domain_id == spare
    again.release_domain()


def test_the_domain_range_variable_is_checked(monkeypatch):
    for text in ('abc', '140-300', '150-140'):
        monkeypatch.setenv('SPACEGNC_DOMAIN_IDS', text)
        with pytest.raises(ValueError, match='SPACEGNC_DOMAIN_IDS|domain_id'):
            claim_free_domain()


def test_launch_prints_the_time_the_episode_reached_not_its_duration(
        tmp_path, capsys, monkeypatch):
    """A graph whose monitor stopped at 4.1 s (a singular arm, a lost node) of a 30 s episode."""
    def stopped_early(self, timeout):
        return GraphResult({'success': False, 'cause': 'singular', 'first_entry': None,
                            'longest_inside': 0.0, 't': [0.1 * k for k in range(1, 42)]},
                           wall=2.0)

    monkeypatch.setattr(EpisodeGraph, 'run', stopped_early)
    monkeypatch.setenv('SPACEGNC_DOMAIN_IDS', '140-150')
    assert main(['launch', '--duration', '30', '--out', str(tmp_path)]) == 1
    out = capsys.readouterr().out
    assert '4.1 s simulated (stopped before its 30.0 s) in 2.0 s wall' in out
    assert '30.0 s simulated' not in out
