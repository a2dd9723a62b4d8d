"""Bad input to every subscriber of the graph: rejected, counted, logged once per kind, and the
episode is the same as without it.

A lockstep episode runs in a thread; an injector node on the graph's ROS_DOMAIN_ID publishes,
while it runs, NaN/Inf, wrong-length arrays, unknown joint names and out-of-order stamps on
every topic the episode's nodes subscribe to (``/clock`` aside: it carries integers only, and
target_sim skips ticks it has served), each kind twice (NaN then Inf, one value short then one
too many, an unknown name in two places), and waits until every node that should reject the
message has counted it (``rejected.<kind>`` on ``episode/status``;
nav_noise too). A message only reaches a node's parse step if its stamp is one
the node looks at, so:

- guidance, ctc_controller and episode_monitor get nan/size/names stamped at a far-future tick
  that is a guidance, check and sample tick (3000 s); an out-of-order stamp is tick 0, once the
  episode is past it (the monitor ignores ticks it has judged: it has no ``stamp`` kind);
- plant_sim checks the stamp first (lockstep: only the current tick), so its nan/size/names
  are stamped with the tick of the newest ``/clock`` and sent again at later ticks until they
  arrive in time (a late one is a ``stamp`` rejection, which is also counted).

The commands (``guidance/setpoint``, ``control/joint_effort``, ``control/base_wrench``) are
taken from the contract's publisher only (``spacegnc_util.ros.trusted``): the injector's are
counted as ``untrusted`` before they are parsed (their nan/size/names/stamp checks are the node
tests'; ``tests/test_graph_hostile.py`` sends well-formed hostile commands).

Then: the error series and verdict equal the in-process episode's to 1e-9 (no bad value was
integrated, every node kept running), and each node's log has one ``rejecting`` line per kind.
"""

from __future__ import annotations

import re
import time
from collections import Counter, defaultdict
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pytest
from episode_loop.core.pose_errors import Thresholds
from episode_loop.graph import EpisodeGraph
from episode_loop.tasks.motion_sync import MotionSyncScenario, episode_setup
from episodes import assert_same_episode, in_process, near_goal
from geometry_msgs.msg import PoseStamped, WrenchStamped
from hostile import EpisodeRun, GraphClient, quiet_domain_id
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from space_manipulator_dynamics.core.model import ServicerModel
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import NS, stamp_from_ns
from spacegnc_util.ros.topics import Topic
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

#: A guidance (0.3 s), singularity-check (0.3 s) and sample (0.1 s) tick far ahead.
FUTURE_NS = 3000 * NS
START_S = 1.0                          # sim time before injecting: every node is past tick 0
UNKNOWN_JOINT = 'no_such_joint'


# --- bad messages: ``kind``, ``i`` (0: first send, 1: second, a variant) and the stamp -------
def _values(kind: str, i: int, n: int) -> list[float]:
    if kind == 'size':
        return [0.0] * (n - 1 if i == 0 else n + 1)
    values = [0.0] * n
    if kind == 'nan':
        values[i % n] = (np.nan, np.inf)[i]
    return values


def _names(kind: str, i: int, names: tuple[str, ...]) -> list[str]:
    names = list(names)
    if kind == 'names':
        names[i] = UNKNOWN_JOINT
    return names


def joint_state(kind: str, i: int, ns: int, names: tuple[str, ...]) -> JointState:
    msg = JointState(name=_names(kind, i, names), position=_values(kind, i, len(names)),
                     velocity=[0.0] * len(names))
    msg.header.stamp = stamp_from_ns(ns)
    return msg


def joint_effort(kind: str, i: int, ns: int, names: tuple[str, ...]) -> JointState:
    msg = JointState(name=_names(kind, i, names), effort=_values(kind, i, len(names)))
    msg.header.stamp = stamp_from_ns(ns)
    return msg


def odometry(kind: str, i: int, ns: int, names: tuple[str, ...]) -> Odometry:
    msg = Odometry(child_frame_id='base')
    msg.header.stamp = stamp_from_ns(ns)
    msg.header.frame_id = 'world'
    msg.pose.pose.orientation.w = 1.0
    msg.twist.twist.angular.z = _values(kind, i, 1)[0]
    return msg


def pose(kind: str, i: int, ns: int, names: tuple[str, ...]) -> PoseStamped:
    msg = PoseStamped()
    msg.header.stamp = stamp_from_ns(ns)
    msg.header.frame_id = 'world'
    msg.pose.orientation.w = 1.0
    msg.pose.position.x = _values(kind, i, 1)[0]
    return msg


def wrench(kind: str, i: int, ns: int, names: tuple[str, ...]) -> WrenchStamped:
    msg = WrenchStamped()
    msg.header.stamp = stamp_from_ns(ns)
    msg.header.frame_id = 'base'
    msg.wrench.torque.z = _values(kind, i, 1)[0]
    return msg


def segment(kind: str, i: int, ns: int, names: tuple[str, ...]) -> JointTrajectory:
    msg = JointTrajectory(joint_names=_names(kind, i, names))
    msg.header.stamp = stamp_from_ns(ns)
    n = len(names)
    msg.points = [JointTrajectoryPoint(positions=_values(kind, i, n), velocities=[0.0] * n,
                                       accelerations=[0.0] * n)]
    return msg


Build = Callable[[str, int, int, tuple[str, ...]], object]

#: (topic, builder, kinds, nodes that must reject each of them). A topic with two subscribers
#: is rejected by both; the monitor only parses the ticks it judges (not tick 0).
SUBSCRIBERS: tuple[tuple[Topic, Build, tuple[str, ...], tuple[str, ...]], ...] = (
    (T.JOINT_STATES, joint_state, ('nan', 'size', 'names'),
     ('nav_noise', 'episode_monitor', 'state_publisher')),
    (T.JOINT_STATES, joint_state, ('stamp',), ('nav_noise', 'state_publisher')),
    (T.BASE_ODOM, odometry, ('nan',), ('nav_noise', 'episode_monitor', 'state_publisher')),
    (T.BASE_ODOM, odometry, ('stamp',), ('nav_noise', 'state_publisher')),
    (T.TARGET_ODOM, odometry, ('nan', 'stamp'), ('nav_noise', 'state_publisher')),
    (T.GRASP_POSE, pose, ('nan',), ('nav_noise', 'episode_monitor', 'state_publisher')),
    (T.GRASP_POSE, pose, ('stamp',), ('nav_noise', 'state_publisher')),
    (T.EE_POSE, pose, ('nan',), ('episode_monitor',)),
    (T.NAV_JOINT_STATES, joint_state, ('nan', 'size', 'names', 'stamp'),
     ('guidance', 'ctc_controller')),
    (T.NAV_BASE_ODOM, odometry, ('nan', 'stamp'), ('guidance', 'ctc_controller')),
    (T.NAV_TARGET_ODOM, odometry, ('nan', 'stamp'), ('guidance',)),
    (T.NAV_GRASP_POSE, pose, ('nan', 'stamp'), ('guidance',)),
    (T.SETPOINT, segment, ('nan', 'size', 'names', 'stamp'), ('ctc_controller',)),
    (T.JOINT_EFFORT, joint_effort, ('nan', 'size', 'names', 'stamp'), ('plant_sim',)),
    (T.BASE_WRENCH, wrench, ('nan', 'stamp'), ('plant_sim',)),
)
AT_TICK = {T.JOINT_EFFORT.name, T.BASE_WRENCH.name}   # plant_sim: current tick only
#: Topics whose subscribers take the contract's publisher only: the injector is untrusted.
TRUSTED_ONLY = {T.SETPOINT.name, T.JOINT_EFFORT.name, T.BASE_WRENCH.name}
SENDS = 2                                                   # each kind twice: logged once


@dataclass(frozen=True)
class Case:
    topic: str
    build: Build
    kind: str
    nodes: tuple[str, ...]

    @property
    def at_tick(self) -> bool:
        return self.topic in AT_TICK and self.kind != 'stamp' and not self.untrusted

    @property
    def untrusted(self) -> bool:
        return self.topic in TRUSTED_ONLY

    @property
    def counted(self) -> str:
        """The kind the nodes count it as."""
        return 'untrusted' if self.untrusted else self.kind


CASES = tuple(Case(topic.name, build, kind, nodes) for topic, build, kinds, nodes in SUBSCRIBERS
              for kind in kinds)


class Injector(GraphClient):
    """Publishes the bad messages and reads the rejection counts, on the graph's domain."""

    def __init__(self, domain_id: int, names: tuple[str, ...]) -> None:
        super().__init__(domain_id, 'bad_input_injector')
        self._names = names
        self.case: Case | None = None
        self.sent = 0
        self._last_sent_tick = -1
        self.publishers = {topic.name: T.publisher(self.node, topic)
                           for topic, _, _, _ in SUBSCRIBERS}
        self.on_clock = self._at_tick

    def _at_tick(self, clock_ns: int) -> None:
        case = self.case
        if case is not None and case.at_tick and clock_ns != self._last_sent_tick:
            # Sent from the callback, at once: it must reach the plant before the tick's
            # efforts do, or it counts as a stamp rejection and goes again at a later tick.
            self._last_sent_tick = clock_ns
            self._publish(case, clock_ns)

    def _publish(self, case: Case, ns: int) -> None:
        self.publishers[case.topic].publish(case.build(case.kind, self.sent % SENDS, ns,
                                                       self._names))
        self.sent += 1

    def inject(self, case: Case, deadline: float, ended: Callable[[], str]) -> None:
        """Send ``case`` (twice, or at ticks until twice in time) and wait for the counts."""
        wanted = {node: self.count(node, case.counted) + SENDS for node in case.nodes}
        self.case, self.sent = case, 0
        if not case.at_tick:
            ns = 0 if case.kind == 'stamp' else FUTURE_NS
            for _ in range(SENDS):
                self._publish(case, ns)
        try:
            self.spin_until(lambda: all(self.count(node, case.counted) >= count
                                        for node, count in wanted.items()),
                            deadline, f'{case.nodes} to reject {case.kind} on {case.topic} '
                            f'({case.counted})', ended, step=0.05)
        finally:
            self.case = None


@pytest.fixture
def scenario() -> MotionSyncScenario:
    # The parity test's scenario, shorter, with a hold it still makes: a success to agree on.
    return near_goal(duration=12.0, thresholds=Thresholds(hold_time=1.0))


def test_bad_input_is_rejected_counted_logged_once_and_changes_nothing(scenario, tmp_path):
    reference = in_process(scenario)
    graph = EpisodeGraph(episode_setup(scenario), tmp_path, domain_id=quiet_domain_id())
    run = EpisodeRun(graph, timeout=120.0)
    injector = Injector(graph.domain_id, ServicerModel(scenario.servicer).joint_names)
    try:
        deadline = time.monotonic() + 90.0
        injector.spin_until(
            lambda: injector.clock_ns >= START_S * NS and all(
                injector.publishers[case.topic].get_subscription_count() >= len(case.nodes)
                for case in CASES),
            deadline, 'the graph to get going and every subscriber to match', run.ended)
        for case in CASES:
            injector.inject(case, deadline, run.ended)
        counts = {node: dict(counts) for node, counts in injector.counts.items()}
    finally:
        injector.close()
        outcome = run.join(timeout=120.0)
    assert outcome is not None, 'the graph still runs'

    # (1) The same episode as without bad input: nothing bad integrated, no node lost.
    assert_same_episode(outcome, reference, samples=120)

    # (2) Counted: every kind a node was sent, twice; nav_noise also by topic.
    kinds = defaultdict(set)
    for case in CASES:
        for node in case.nodes:
            kinds[node].add(case.counted)
            if node == 'nav_noise':
                assert counts[node][f'rejected.{case.topic}.{case.kind}'] >= SENDS, case
    for node, node_kinds in kinds.items():
        for kind in node_kinds:
            assert counts[node][f'rejected.{kind}'] >= SENDS, (node, kind, counts[node])

    # (3) Logged once per kind, however many were rejected.
    for node, node_kinds in kinds.items():
        log = (tmp_path / f'{node}.log').read_text(errors='replace')
        logged = Counter(re.findall(r'rejecting \S+ messages? \((\w+)\)', log))
        assert logged == dict.fromkeys(node_kinds, 1), (node, log[-3000:])
