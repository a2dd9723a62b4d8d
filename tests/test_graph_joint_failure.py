"""Paper 002 in the graph: joint 5 fails at 120 s, unannounced to the controller; plant_sim says
so on ``servicer/joint_health``, the failure-aware guidance reads it, the monitor names it, and
the lockstep episode equals the in-process one to 1e-9."""

from dataclasses import replace

from drl_guidance.core.selection import build_guidance, select_guidance
from episode_loop.core.run import run_episode
from episode_loop.graph import EpisodeGraph
from episode_loop.tasks.motion_sync import episode_setup
from episodes import assert_same_episode, near_goal
from space_manipulator_dynamics.core.plant import JointLock


def test_a_failure_at_120_s_gives_the_in_process_episode_in_the_graph(tmp_path):
    scenario = near_goal(duration=126.0, locks=(JointLock(joint=5, time=120.0),))
    setup = episode_setup(scenario)
    aware = replace(setup, guidance=select_guidance(setup.guidance, 'classical_aware'))
    reference = run_episode(aware, build_guidance(aware.guidance))
    outcome = EpisodeGraph(aware, tmp_path).run(timeout=900.0)
    assert_same_episode(outcome, reference, samples=1260)
    assert outcome.result['failures'] == '5@120.00'
    assert 'joints [5] locked at t = 120.00 s' in outcome.logs['plant_sim']
