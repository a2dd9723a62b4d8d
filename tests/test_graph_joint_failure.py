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


def test_a_health_message_naming_an_unknown_joint_is_rejected_and_counted(tmp_path):
    """The failure-aware guidance node refuses a health message naming a joint the arm lacks,
    or with a level that is neither OK nor ERROR; counted by kind, never served."""
    from drl_guidance.guidance_node import GuidanceNode
    from episode_loop.graph import write_episode_file
    from fuzz import Bench, GateReport, params
    from space_manipulator_dynamics.core.model import ServicerModel
    from spacegnc_util.ros import topics as T
    from spacegnc_util.ros.joint_health import joint_health_msg, stamped

    setup = episode_setup(near_goal())
    aware = replace(setup, guidance=select_guidance(setup.guidance, 'classical_aware'))
    names = ServicerModel(near_goal().servicer).joint_names
    bench = Bench()
    try:
        node = bench.add(GuidanceNode(context=bench.context, parameter_overrides=params(
            episode_file=str(write_episode_file(aware, tmp_path)))))
        unknown = joint_health_msg(names, (5,))
        unknown.status[4].name = 'joint8'
        stale = joint_health_msg(names, ())
        stale.status[0].level = b'\x03'
        report = GateReport('guidance')
        for msg in (unknown, stale, joint_health_msg(names, (5,))):
            bench.deliver(report, node, T.JOINT_HEALTH, stamped(msg, 0))
        assert not report.failures, report.failures
        assert node.rejections.by_topic == {(T.JOINT_HEALTH.name, 'names'): 1,
                                            (T.JOINT_HEALTH.name, 'level'): 1}
    finally:
        bench.close()
