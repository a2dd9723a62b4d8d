"""The graph under SCHED_FIFO (``spacegnc launch --rt-priority``): the control loop at the
priority, the other nodes ten below, each with a budget of CPU without sleeping, and the
lockstep episode unchanged."""

import os
import resource
import threading
import time
from pathlib import Path

import pytest
from episode_loop.graph import EPISODE_NODES, EpisodeGraph, check_rt_priority
from episode_loop.tasks.motion_sync import episode_setup
from episodes import assert_same_episode, in_process, near_goal

PRIORITY = 50


def _fifo_allowed() -> bool:
    try:
        check_rt_priority(PRIORITY)
    except ValueError:
        return False
    return True


def test_a_priority_out_of_range_is_refused_naming_it(tmp_path):
    with pytest.raises(ValueError, match='rt_priority'):
        EpisodeGraph(episode_setup(near_goal()), tmp_path, rt_priority=5)


@pytest.mark.skipif(not _fifo_allowed(), reason='SCHED_FIFO is not allowed on this machine')
def test_the_nodes_run_fifo_and_the_episode_is_the_in_process_one(tmp_path):
    scenario = near_goal()
    graph = EpisodeGraph(episode_setup(scenario), tmp_path, rt_priority=PRIORITY)
    outcome, policies, budgets = {}, {}, {}
    runner = threading.Thread(target=lambda: outcome.setdefault('r', graph.run(timeout=300.0)))
    runner.start()
    deadline = time.monotonic() + 60.0
    while (len(policies) < len(EPISODE_NODES) and time.monotonic() < deadline
           and runner.is_alive()):
        for name, pid in graph.pids.items():
            try:    # chrt sets the policy, then execs the node: same pid
                program = Path(f'/proc/{pid}/cmdline').read_text().split('\0')[0]
                if name not in policies and Path(program).name != 'chrt':
                    policies[name] = (os.sched_getscheduler(pid),
                                      os.sched_getparam(pid).sched_priority)
                    budgets[name] = resource.prlimit(pid, resource.RLIMIT_RTTIME)
            except (OSError, ProcessLookupError):
                pass
        time.sleep(0.05)
    runner.join(timeout=300.0)
    loop = {'plant_sim', 'nav_noise', 'ctc_controller'}
    assert policies == {name: (os.SCHED_FIFO, PRIORITY if name in loop else PRIORITY - 10)
                        for name in graph.pids}
    # A node that stops sleeping gets SIGXCPU after 1 s of CPU (SIGKILL after 2 s).
    assert budgets == {name: (1_000_000, 2_000_000) for name in graph.pids}
    assert_same_episode(outcome['r'], in_process(scenario), samples=150)
