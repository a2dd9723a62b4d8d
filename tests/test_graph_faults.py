"""Faults in the graph: a node killed mid-episode ends it, named, with every process stopped."""

import os
import signal
import threading
import time
from dataclasses import replace

import numpy as np
import pytest
import rclpy
from episode_loop.graph import EpisodeGraph
from episode_loop.tasks.motion_sync import episode_setup, sample_scenario
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import ns_from_stamp


def wait_for_sim_time(domain_id: int, seconds: float, timeout: float = 120.0) -> None:
    """Block until the graph's /clock reaches ``seconds``."""
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain_id)
    node = rclpy.create_node('fault_injector', context=context)
    now = [0.0]
    T.subscription(node, T.CLOCK, lambda m: now.__setitem__(0, ns_from_stamp(m.clock) / 1e9))
    executor = rclpy.executors.SingleThreadedExecutor(context=context)
    executor.add_node(node)
    deadline = time.monotonic() + timeout
    try:
        while now[0] < seconds:
            assert time.monotonic() < deadline, 'the graph never got going'
            executor.spin_once(timeout_sec=0.1)
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=context)


@pytest.mark.parametrize('victim', ['ctc_controller', 'guidance', 'nav_noise'])
def test_a_killed_node_ends_the_episode_naming_it(victim, tmp_path):
    setup = episode_setup(replace(sample_scenario(np.random.default_rng(1)), duration=120.0))
    graph = EpisodeGraph(setup, tmp_path)
    outcome = {}
    runner = threading.Thread(target=lambda: outcome.setdefault('r', graph.run(timeout=120.0)))
    runner.start()
    try:
        wait_for_sim_time(graph.domain_id, 1.0)            # mid-episode
    finally:
        os.kill(graph.pids[victim], signal.SIGKILL)
        runner.join(timeout=60.0)
    assert not runner.is_alive()
    result, cause = outcome['r'].result, outcome['r'].cause
    # The monitor names the node from its lapsed liveliness; when its event does not come in
    # time (seen under load), the launcher names it from the process it watched die.
    if result is not None:
        assert not result['success']
        assert result['cause'] == f'lost_node:{victim}'
        assert 1.0 <= result['t'][-1] < 120.0              # judged up to the loss
    else:
        assert cause == f'node {victim} exited with code -9'
    for pid in graph.pids.values():                        # nothing left behind
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)
