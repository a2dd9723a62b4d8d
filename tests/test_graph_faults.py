"""Faults in the graph: a node SIGKILLed mid-episode ends it, named by the launcher and by the
monitor, exit code 3, every process stopped and nothing of it left in ``/dev/shm``; in realtime
the plant goes to its safe hold within 3 ticks. The seeded CI sample of
``benchmarks/fault_matrix.py`` (the whole matrix, 20 kills per node and mode): every node once in
lockstep, two in realtime; the checks are ``faults.check``'s."""

import pytest
from faults import NODES, fifo_priority, kill_tick, run_trial

SEED = 2026
SAMPLE = [*((victim, 'lockstep') for victim in NODES),
          ('ctc_controller', 'realtime'), ('plant_sim', 'realtime')]


@pytest.mark.parametrize(('victim', 'mode'), SAMPLE)
def test_a_killed_node_ends_the_episode_named_and_leaves_nothing(victim, mode, tmp_path):
    trial = run_trial(victim, mode, kill_tick(SEED, victim, mode, 0), tmp_path,
                      rt_priority=fifo_priority())
    assert trial.passed, (trial.failures, trial.hold)
