"""The graph's nodes talk UDP on 127.0.0.1 only, never Fast DDS's shared memory: with it, a
lockstep graph under load stalled for good, the plant deaf to what was sent to it after tick 0
(``episode_loop.graph``, Transport)."""

from __future__ import annotations

import os
import socket
import threading
import time
from pathlib import Path

from episode_loop.graph import EpisodeGraph, GraphResult, transport_environment
from episode_loop.tasks.motion_sync import episode_setup
from episodes import near_goal


def udp_addresses(pid: int) -> set[str]:
    """The local IPv4 addresses of the UDP sockets process ``pid`` holds."""
    inodes = set()
    for fd in os.listdir(f'/proc/{pid}/fd'):
        try:
            target = os.readlink(f'/proc/{pid}/fd/{fd}')
        except OSError:
            continue
        if target.startswith('socket:['):
            inodes.add(target[len('socket:['):-1])
    addresses = set()
    for line in Path('/proc/net/udp').read_text().splitlines()[1:]:
        fields = line.split()
        if fields[9] in inodes:              # local_address is little-endian hex: 0100007F
            addresses.add(socket.inet_ntoa(bytes.fromhex(fields[1].split(':')[0])[::-1]))
    return addresses


def shared_memory(pid: int) -> set[str]:
    """The Fast DDS shared-memory files process ``pid`` maps."""
    return {line.split()[-1] for line in Path(f'/proc/{pid}/maps').read_text().splitlines()
            if '/dev/shm/fastrtps' in line}


def test_every_node_talks_udp_on_loopback_only(tmp_path, monkeypatch):
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    graph = EpisodeGraph(episode_setup(near_goal(duration=3.0)), tmp_path)
    outcome: list[GraphResult] = []
    runner = threading.Thread(target=lambda: outcome.append(graph.run(timeout=120.0)))
    runner.start()
    seen: dict[str, tuple[set[str], set[str]]] = {}
    plant_log = tmp_path / 'plant_sim.log'
    while runner.is_alive() and not seen:
        # Once tick 0 is out every node is up and has talked to the others.
        if plant_log.is_file() and 'lockstep start' in plant_log.read_text():
            try:
                seen = {name: (udp_addresses(pid), shared_memory(pid))
                        for name, pid in graph.pids.items()}
            except FileNotFoundError:        # a node gone: the outcome says why
                break
        time.sleep(0.1)
    runner.join()
    assert outcome[0].result is not None, (outcome[0].cause, outcome[0].logs)
    assert len(seen) == 7, seen
    for name, log in outcome[0].logs.items():        # Fast DDS took every element of it
        assert 'XMLPARSER' not in log and 'XMLPROFILEPARSER' not in log, (name, log)
    for name, (addresses, segments) in seen.items():
        assert addresses == {'127.0.0.1'}, (name, addresses)
        assert not segments, (name, segments)


def test_another_discovery_range_is_left_as_it_is(tmp_path):
    assert transport_environment(tmp_path, 'SUBNET') == {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET'}
    assert not list(tmp_path.iterdir())
