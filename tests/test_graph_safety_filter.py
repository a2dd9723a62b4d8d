"""Issue 15's safety filter as a stage of the ``guidance`` node (``-p safety_filter:=true``):
with the goal 7 cm off the target's face the ee capsule (6 cm radius) would pass within 1 cm of
it; the filter holds 3 cm, the episode still succeeds, and the lockstep graph equals the
in-process filtered episode to 1e-9, its clearance included."""

from dataclasses import replace

from drl_guidance.core.selection import build_guidance, select_guidance
from episode_loop.core.run import run_episode
from episode_loop.graph import EpisodeGraph
from episode_loop.tasks.motion_sync import episode_setup
from episodes import assert_same_episode, near_goal


def test_the_filter_stage_of_the_guidance_node_gives_the_in_process_episode(tmp_path):
    setup = episode_setup(near_goal(standoff=0.07, duration=30.0))
    filtered = replace(setup, guidance=select_guidance(setup.guidance, 'classical+filter'))
    law = build_guidance(filtered.guidance)
    reference = run_episode(filtered, law)
    assert reference.verdict.success
    assert abs(reference.min_clearance - setup.guidance.safety.margin) < 1e-3
    assert law.filter.stats.changed > 0
    # the episode file asks for no filter: the node's parameter puts it in
    outcome = EpisodeGraph(setup, tmp_path,
                           node_params={'guidance': ('safety_filter:=true',)}).run(timeout=900.0)
    assert_same_episode(outcome, reference, samples=300)
    log = outcome.logs['guidance']
    assert 'the safety filter guards the guidance law' in log
    assert f'changed {law.filter.stats.changed}/100 commands' in log, log[-2000:]
