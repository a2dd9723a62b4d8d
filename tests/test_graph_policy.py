"""The guidance node with a learned policy: a bad policy file is one clear error at start-up,
and the shipped policy closes the same episode in the graph as in process."""

from dataclasses import replace

from drl_guidance.core.selection import build_guidance, select_guidance
from episode_loop.core.loop import EpisodeSim
from episode_loop.core.run import run_episode
from episode_loop.graph import EpisodeGraph
from episode_loop.tasks.motion_sync import episode_setup
from episodes import assert_same_episode, near_goal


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


def test_the_shipped_policy_gives_the_in_process_episode_in_the_graph(tmp_path):
    scenario = near_goal()
    setup = episode_setup(scenario)
    learned = replace(setup, guidance=select_guidance(setup.guidance, 'ppo'))
    reference = run_episode(setup, build_guidance(learned.guidance))
    assert EpisodeSim(episode_setup(scenario)).setup.guidance.kind == 'dls'   # scenario unchanged
    outcome = EpisodeGraph(learned, tmp_path).run(timeout=240.0)
    assert_same_episode(outcome, reference, samples=150)
