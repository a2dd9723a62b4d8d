"""The guidance node with a learned policy: a bad policy file is one clear error at start-up,
and the shipped policy closes the same episode in the graph as in process."""

from dataclasses import replace

import pytest
from drl_guidance.core.policy_check import SHIPPED_POLICIES
from drl_guidance.core.selection import build_guidance, select_guidance
from episode_loop.core.run import run_episode
from episode_loop.graph import EpisodeGraph
from episode_loop.tasks import post_grasp
from episode_loop.tasks.motion_sync import episode_setup
from episodes import POST_GRASP_NEAR_GOAL, assert_same_episode, near_goal
from target_sim.core.geometry import TargetGeometry


def test_a_bad_policy_file_stops_the_guidance_node_at_start_up(tmp_path):
    broken = tmp_path / 'broken.pt'
    broken.write_text('not a policy')
    graph = EpisodeGraph(episode_setup(near_goal()), tmp_path,
                         node_params={'guidance': (f'policy_file:={broken}',)})
    outcome = graph.run(timeout=60.0)
    assert outcome.result is None
    assert outcome.cause == 'node guidance exited with code 2'
    log = outcome.logs['guidance']
    assert f'policy_file {broken}: not a weights-only torch file' in log
    assert 'Traceback' not in log


@pytest.mark.parametrize('setup', [
    episode_setup(near_goal()),
    post_grasp.TASK.setup(replace(POST_GRASP_NEAR_GOAL, target=TargetGeometry(mass=150.0))),
], ids=['motion_sync', 'post_grasp'])
def test_the_shipped_policy_gives_the_in_process_episode_in_the_graph(setup, tmp_path):
    """Each task's own (``ppo``); post-grasp's with the set-point anti-windup around it, in the
    guidance node as in process (a 150 kg target, so that it has work to do)."""
    learned = replace(setup, guidance=select_guidance(setup.guidance, 'ppo'))
    assert learned.guidance.policy_file == str(SHIPPED_POLICIES[setup.monitor.task])
    reference = run_episode(learned, build_guidance(learned.guidance))
    assert reference.verdict.success, reference.verdict
    outcome = EpisodeGraph(learned, tmp_path).run(timeout=240.0)
    assert_same_episode(outcome, reference, samples=len(reference.t))
