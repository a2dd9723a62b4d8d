"""Which node the launcher names when several are found dead at once: not the one that died of
its real-time budget (SIGXCPU), the consequence of another's death (stand-in processes)."""

from __future__ import annotations

import signal
import time
from dataclasses import dataclass

from episode_loop.graph import LOST_NODE_EXIT, EpisodeGraph, GraphResult
from episode_loop.tasks.motion_sync import episode_setup, sample_scenario
from numpy.random import default_rng


@dataclass
class Exited:
    """A finished process, as ``subprocess.Popen`` shows one."""

    returncode: int
    pid: int = -1

    def poll(self) -> int:
        return self.returncode


def test_a_node_dead_of_its_rt_budget_is_named_only_when_alone(tmp_path, monkeypatch):
    graph = EpisodeGraph(episode_setup(sample_scenario(default_rng(0))), tmp_path)
    monkeypatch.setattr(EpisodeGraph, 'judges', property(lambda self: set(self._processes)))
    try:
        graph._processes = {'target_sim': Exited(-signal.SIGXCPU),
                            'plant_sim': Exited(-signal.SIGKILL)}
        cause = graph._wait(tmp_path / 'result.json', time.monotonic() + 5.0)
        assert (graph._lost, cause) == ('plant_sim', 'node plant_sim exited with code -9')
        graph._processes = {'target_sim': Exited(-signal.SIGXCPU)}
        assert graph._wait(tmp_path / 'result.json', time.monotonic() + 5.0) == \
            'node target_sim exited with code -24'
    finally:
        graph.release_domain()
    assert GraphResult(None, cause, lost='plant_sim').exit_code == LOST_NODE_EXIT
    assert GraphResult({'success': True}).exit_code == 0
    assert GraphResult({'success': False}).exit_code == 1
