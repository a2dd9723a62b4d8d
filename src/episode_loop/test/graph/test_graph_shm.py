"""What a killed node leaves in /dev/shm goes with it: the launcher removes a participant
segment and its lock once no process holds the lock, a port lock only in its own domain's ports,
and nothing a live process holds (stand-in files in a temporary folder)."""

from __future__ import annotations

import fcntl
import os

import pytest
from episode_loop import graph
from episode_loop.graph import (
    domain_ports,
    remove_dead_shm,
    remove_recorded_shm,
    shm_lock_held,
    shm_locks,
    shm_port,
)


@pytest.fixture
def shm(tmp_path, monkeypatch):
    monkeypatch.setattr(graph, 'SHM_DIR', tmp_path)
    for name in ('fastrtps_0123456789abcdef', 'fastrtps_0123456789abcdef_el',
                 'fastrtps_fedcba9876543210', 'fastrtps_fedcba9876543210_el',
                 'fastrtps_port54911', 'fastrtps_port54911_el',
                 'fastrtps_port7003', 'fastrtps_port7003_el'):
        (tmp_path / name).write_bytes(b'')
    return tmp_path


def test_only_what_no_live_process_holds_is_removed(shm):
    live = os.open(shm / 'fastrtps_fedcba9876543210_el', os.O_RDWR)
    fcntl.flock(live, fcntl.LOCK_EX)            # a participant still alive
    try:
        locks = {'fastrtps_0123456789abcdef_el', 'fastrtps_fedcba9876543210_el',
                 'fastrtps_port54911_el', 'fastrtps_port7003_el'}
        assert shm_lock_held('fastrtps_fedcba9876543210_el') is True
        assert shm_lock_held('fastrtps_0123456789abcdef_el') is False
        removed = remove_dead_shm(locks, domain_ports(190))
        assert sorted(removed) == ['fastrtps_0123456789abcdef', 'fastrtps_0123456789abcdef_el',
                                   'fastrtps_port54911_el']
        assert shm_lock_held('fastrtps_0123456789abcdef_el') is None
        # A port segment stays (Fast DDS's, reused); so does a port outside the domain.
        assert {p.name for p in shm.iterdir()} == {
            'fastrtps_fedcba9876543210', 'fastrtps_fedcba9876543210_el', 'fastrtps_port54911',
            'fastrtps_port7003', 'fastrtps_port7003_el'}
        assert remove_dead_shm({'fastrtps_port7003_el'}, None) == []
    finally:
        os.close(live)


def test_the_locks_a_process_holds_are_read_from_its_fds(shm):
    with (shm / 'fastrtps_port54911_el').open('a'), (shm / 'fastrtps_port7003').open('a'):
        assert shm_locks(os.getpid()) == {'fastrtps_port54911_el'}
    assert shm_port('fastrtps_port54911_el') == 54911
    assert shm_port('fastrtps_0123456789abcdef_el') is None


def test_what_a_graph_killed_with_its_launcher_left_is_removed_from_its_record(shm, tmp_path):
    run_dir = tmp_path / 'run'
    run_dir.mkdir()
    (run_dir / graph.SHM_RECORD).write_text(
        'fastrtps_0123456789abcdef_el\nfastrtps_port54911_el\n')
    assert sorted(remove_recorded_shm(run_dir)) == ['fastrtps_0123456789abcdef',
                                                    'fastrtps_0123456789abcdef_el']
    assert not (run_dir / graph.SHM_RECORD).exists()
    assert (shm / 'fastrtps_port54911_el').exists()      # no domain known: ports stay
    assert remove_recorded_shm(run_dir) == []
