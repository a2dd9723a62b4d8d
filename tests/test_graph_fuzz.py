"""Message fuzzing (``RELIABILITY.md``): a short seeded sample of ``benchmarks/fuzz_graph.py``,
and one regression test per defect the fuzzer found.

The sample (``tests/fuzz.py``): 200 messages to every topic a node of the running lockstep
graph subscribes to, one flood of 1000 in under a second, then 200 to each gated parser in
process. No node dies, each counts exactly what it was sent by topic and kind, logs each kind
once, stays within its memory, and the episode equals the in-process one (to 1e-9).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from episode_loop.core.pose_errors import Thresholds
from episode_loop.graph import write_episode_file
from episode_loop.tasks.motion_sync import episode_setup
from episodes import near_goal
from fuzz import (
    FLOOD_TOPIC,
    GRAPHS,
    INT32_MAX,
    UINT32_MAX,
    Bench,
    GateReport,
    Options,
    docking_episode,
    params,
)
from rosgraph_msgs.msg import Clock
from space_manipulator_dynamics.core.model import ServicerModel
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import (
    NS,
    MessageRejected,
    joint_effort_arrays,
    joint_state_arrays,
    joint_state_msg,
    ns_from_stamp,
    odometry_arrays,
    odometry_msg,
    pose_stamped_msg,
    segment_arrays,
    segment_msg,
    stamp_from_ns,
)
from spacegnc_util.ros.graph_node import GraphNode
from trajectory_msgs.msg import JointTrajectory

#: The CI sample of each graph: messages a topic, its one flood, the episode's sim seconds.
SAMPLE = {'motion_sync': Options(seed=7, per_topic=200, duration=30.0),
          'docking': Options(seed=7, per_topic=200, duration=400.0)}


@pytest.mark.parametrize('graph', sorted(GRAPHS))
def test_fuzzing_a_running_graph_changes_nothing_and_every_rejection_is_counted(
        graph, tmp_path):
    options = SAMPLE[graph]
    options = Options(**{**options.__dict__, 'floods': (FLOOD_TOPIC[graph],)})
    report = GRAPHS[graph](tmp_path, options)
    print('\n' + '\n'.join(report.lines()))
    assert not report.failures, report.failures
    assert min(report.sent.values()) >= options.per_topic
    assert report.floods[FLOOD_TOPIC[graph]] < 1.0
    assert all(gate.sent for gate in report.gates)


# --- regression tests of the defects the fuzzer found ---------------------------------------
NAMES = ServicerModel(near_goal().servicer).joint_names
POSE = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])


@pytest.fixture
def motion_file(tmp_path) -> Path:
    setup = episode_setup(near_goal(duration=12.0, thresholds=Thresholds(hold_time=1.0)))
    return write_episode_file(setup, tmp_path)


@pytest.fixture
def docking_file(tmp_path) -> Path:
    from multi_agent_docking.core.episode import DockingEpisodeFile

    return write_episode_file(DockingEpisodeFile(docking_episode(120.0)), tmp_path)


@pytest.fixture
def bench():
    made = Bench()
    yield made
    made.close()


def deliver(bench: Bench, node, topic, msg) -> None:
    """``msg`` to ``node``'s callback for ``topic``; it must neither raise nor hang."""
    report = GateReport(node.get_name())
    bench.deliver(report, node, topic, msg)
    assert not report.failures, report.failures


def stamped(msg, ns: int):
    msg.header.stamp = stamp_from_ns(ns)
    return msg


def test_a_clock_rclpy_cannot_hold_is_counted_and_the_node_lives(bench):
    """Every sim-time node died of one /clock with a negative ``sec`` (rclpy's time source
    raised in its callback); one past 2^31 s killed it at its next status."""
    node = bench.add(GraphNode('probe', context=bench.context,
                               parameter_overrides=params(use_sim_time=True)))
    for clock in (Time(sec=-1), Time(sec=-1, nanosec=4 * 10 ** 9),
                  Time(sec=INT32_MAX, nanosec=UINT32_MAX), Time(sec=5)):
        deliver(bench, node, T.CLOCK, Clock(clock=clock))
    assert node.rejections.counts == {'stamp': 3}
    assert node.rejections.by_topic == {('/clock', 'stamp'): 3}
    assert node.get_clock().now().nanoseconds == 5 * NS
    node.rejections.publish()                       # its status still goes out


def test_a_state_stamped_far_ahead_does_not_blind_nav_noise(bench, motion_file):
    """A well-formed state stamped past the episode was taken: every real one after it was
    'not newer', and the graph stalled."""
    from navigation.nav_noise_node import NavNoiseNode

    nav = bench.add(NavNoiseNode(context=bench.context,
                                 parameter_overrides=params(episode_file=str(motion_file))))
    q = np.zeros(len(NAMES))
    for ns in (0, 3000 * NS, INT32_MAX * NS, 10_000_000):
        deliver(bench, nav, T.JOINT_STATES, joint_state_msg(ns, NAMES, q, q))
    assert nav.rejections.by_topic == {(T.JOINT_STATES.name, 'stamp'): 2}


def test_guidance_never_serves_a_tick_far_ahead(bench, motion_file):
    """Four well-formed inputs stamped past the episode completed a tick: guidance served it
    and rejected every real tick after it as old."""
    from drl_guidance.guidance_node import GuidanceNode

    guidance = bench.add(GuidanceNode(context=bench.context,
                                      parameter_overrides=params(episode_file=str(motion_file))))
    setpoints: list[JointTrajectory] = []
    T.subscription(bench.helper('listener'), T.SETPOINT, setpoints.append)
    q = np.deg2rad(np.array([0.0, -30.0, 0.0, 60.0, 0.0, 30.0, 0.0]))

    def inputs(ns: int) -> None:
        deliver(bench, guidance, T.NAV_JOINT_STATES, joint_state_msg(ns, NAMES, q, 0 * q))
        deliver(bench, guidance, T.NAV_BASE_ODOM,
                odometry_msg(ns, 'world', 'base', POSE, np.zeros(6)))
        deliver(bench, guidance, T.NAV_TARGET_ODOM,
                odometry_msg(ns, 'world', 'target', POSE + [2.0, 0, 0, 0, 0, 0, 0], np.zeros(6)))
        deliver(bench, guidance, T.NAV_GRASP_POSE, pose_stamped_msg(
            ns, 'world', pin.XYZQUATToSE3(POSE + [1.0, 0, 0, 0, 0, 0, 0])))

    inputs(3000 * 300_000_000)                  # a guidance tick, 900 s ahead
    assert guidance.rejections.counts == {'stamp': 4}
    inputs(0)
    assert bench.spin_until(lambda: len(setpoints) == 1)
    assert ns_from_stamp(setpoints[0].header.stamp) == 0
    assert guidance.rejections.counts == {'stamp': 4}


def test_target_sim_takes_the_plants_clock_only_and_never_steps_past_its_horizon(
        bench, motion_file):
    """A /clock from anyone stepped the target; one at 2^31 s had it step 2e10 times."""
    from target_sim.target_sim_node import TargetSimNode

    target = bench.add(TargetSimNode(context=bench.context,
                                     parameter_overrides=params(episode_file=str(motion_file))))
    hostile = T.publisher(bench.helper('hostile'), T.CLOCK)
    assert bench.spin_until(lambda: hostile.get_subscription_count() >= 1)
    hostile.publish(Clock(clock=Time(sec=3)))
    assert bench.spin_until(lambda: target.rejections.counts['untrusted'] == 1)
    for clock in (Time(sec=INT32_MAX), *(stamp_from_ns(sec * NS) for sec in (5, 16, 15))):
        deliver(bench, target, T.CLOCK, Clock(clock=clock))    # the plant's, by its callback
    assert target.rejections.counts == {'untrusted': 1, 'stamp': 2}
    assert target._next_ns == 151 * target._period_ns       # stepped to 15 s, not further


@pytest.mark.parametrize('message, parse', [
    (odometry_msg(0, 'world', 'base', POSE, np.zeros(6), pose_variance=[math.nan] * 6),
     odometry_arrays),
    (joint_state_msg(0, NAMES, np.zeros(7), np.zeros(7), [math.inf] * 7),
     lambda m: joint_state_arrays(m, NAMES)),
    (joint_state_msg(0, NAMES, [math.nan] * 7, [], np.zeros(7)),
     lambda m: joint_effort_arrays(m, NAMES)),
])
def test_a_nan_in_a_field_no_node_reads_rejects_the_message(message, parse):
    """A NaN in a covariance, or in the efforts of a state, was taken: a message kept for its
    stamp could complete a tick for a node reading the rest."""
    with pytest.raises(MessageRejected) as error:
        parse(message)
    assert error.value.kind == 'nan'


def test_an_unused_array_of_another_size_rejects_the_message():
    segment = segment_msg(0, NAMES, np.zeros(7), np.zeros(7), np.zeros(7))
    segment.points[0].effort = [0.0] * 3
    with pytest.raises(MessageRejected, match='effort') as error:
        segment_arrays(segment, NAMES)
    assert error.value.kind == 'size'
    with pytest.raises(MessageRejected, match='and 9995 more'):     # a short log line
        joint_state_arrays(joint_state_msg(0, [f'j{k}' for k in range(10_000)], [], []),
                           NAMES)


def test_the_monitors_t_past_any_sim_time_is_counted_not_fatal(bench, motion_file):
    """t = 1e300 from the monitor overflowed to an integer of ns and killed the plant."""
    from space_manipulator_dynamics.plant_sim_node import PlantSimNode

    plant = bench.add(PlantSimNode(context=bench.context, parameter_overrides=params(
        episode_file=str(motion_file))))
    for value in ('1e300', '-3', 'nan', '2.5'):
        status = DiagnosticStatus(name='episode_monitor', values=[KeyValue(key='t',
                                                                           value=value)])
        deliver(bench, plant, T.STATUS, DiagnosticArray(status=[status]))
    assert plant.rejections.counts == {'stamp': 2, 'nan': 1}
    assert plant._monitor_ns == 2_500_000_000


def test_docking_commands_from_another_node_are_untrusted(bench, docking_file):
    """A command from anyone, stamped with the current step, was integrated."""
    from multi_agent_docking.docking_plant_node import DockingPlantNode
    from multi_agent_docking.ros import topics as D
    from multi_agent_docking.ros.messages import command_msg

    plant = bench.add(DockingPlantNode(context=bench.context, parameter_overrides=params(
        episode_file=str(docking_file), min_publishers=0)))
    hostile = T.publisher(bench.helper('hostile'), D.command(0))
    assert bench.spin_until(lambda: hostile.get_subscription_count() >= 1)
    hostile.publish(command_msg(0, (0.005, 0.0, 0.0)))
    assert bench.spin_until(lambda: plant.rejections.counts['untrusted'] == 1)
    assert plant._commands == {}


def test_comm_link_refuses_the_stamps_no_sub_step_has(bench, docking_file):
    """comm_link took a sample of well-formed states stamped far ahead: every real one after
    it was old."""
    from multi_agent_docking.comm_link_node import CommLinkNode
    from multi_agent_docking.ros import topics as D
    from multi_agent_docking.ros.messages import planar_msg

    link = bench.add(CommLinkNode(context=bench.context,
                                  parameter_overrides=params(episode_file=str(docking_file))))
    def sample(ns: int) -> None:
        for i in range(3):
            deliver(bench, link, D.chaser_state(i), planar_msg(ns, (1.0 + i, 0.0), (0.0, 0.0)))

    sample(0)
    sample(500 * NS)
    assert link.rejections.counts == {'stamp': 3}
    sample(100_000_000)                              # the next sub-step is taken
    sample(50_000_001)                               # off the sub-step grid
    assert link.rejections.counts == {'stamp': 6}


def test_docking_guidance_acts_once_a_step(bench, docking_file):
    """A docking guidance acted again on inputs of a step it had acted on (its heard filter
    moved)."""
    from multi_agent_docking.docking_guidance_node import DockingGuidanceNode
    from multi_agent_docking.ros import topics as D
    from multi_agent_docking.ros.messages import planar_msg

    guidance = bench.add(DockingGuidanceNode(
        context=bench.context, parameter_overrides=params(episode_file=str(docking_file))))
    commands = []
    T.subscription(bench.helper('plant'), D.command(0), commands.append)
    for _ in range(2):                               # step 0's inputs, twice
        for topic in (D.chaser_state(0), D.TARGET, D.heard(0, 1), D.heard(0, 2)):
            deliver(bench, guidance, topic, planar_msg(0, (1.0, 0.0), (0.0, 0.0)))
    assert bench.spin_until(lambda: len(commands) == 1)
    assert guidance.rejections.counts == {'stamp': 4}
