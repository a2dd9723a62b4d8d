"""Hostile input to the graph (``RELIABILITY.md``): well-formed messages from a process on the
graph's domain that is none of its nodes, one attack per episode, each a defect of the
reliability issue:

1. ``efforts_1e30``: one ``control/joint_effort`` and one ``control/base_wrench`` of 1e30,
   stamped with the plant's current tick (it died: ``integration diverged``, ``lost_node``);
2. ``future_setpoints``: 5 000 valid set-points stamped in the future, in about 0.75 s (the
   controller lost the tick it waited for: safe hold at 5.1 s);
3. ``fake_verdict``: a status named ``episode_monitor`` with a verdict (the plant stopped, the
   launcher waited for its timeout);
4. ``foreign_setpoints``: 900 set-points for the coming guidance ticks (the arm followed them:
   ``not_held``).

Each message is rejected and counted by the node it was meant for (``rejected.untrusted`` on
``episode/status``, logged once), no node dies, and the episode equals the in-process one to
1e-9.
"""

from __future__ import annotations

import re
import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from episode_loop.core.pose_errors import Thresholds
from episode_loop.graph import EpisodeGraph
from episode_loop.tasks.motion_sync import Q_M0_DEG, MotionSyncScenario, episode_setup
from episodes import assert_same_episode, in_process, near_goal
from hostile import EpisodeRun, GraphClient, quiet_domain_id
from rclpy.duration import Duration
from space_manipulator_dynamics.core.model import ServicerModel
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import (
    NS,
    joint_state_msg,
    segment_msg,
    wrench_msg,
)

START_S = 1.0                   # sim time before the attack: every node is past tick 0
SETPOINT_NS = 300_000_000       # guidance's period
TICK_NS = 10_000_000


class Hostile(GraphClient):
    """A node on the graph's domain that is none of the graph's: it sends, and it reads the
    rejection counts."""

    def __init__(self, domain_id: int, names: tuple[str, ...]) -> None:
        super().__init__(domain_id, 'hostile')
        self.names = names
        self.sent = 0
        self.setpoint = T.publisher(self.node, T.SETPOINT)
        self.effort = T.publisher(self.node, T.JOINT_EFFORT)
        self.wrench = T.publisher(self.node, T.BASE_WRENCH)
        self.status = T.publisher(self.node, T.STATUS)

    def untrusted(self, node: str) -> int:
        return self.count(node, 'untrusted')

    def setpoints(self, stamps: list[int], offset: float) -> None:
        """Valid set-points: the nominal arm pose + ``offset`` rad, at rest."""
        q = np.deg2rad(Q_M0_DEG) + offset
        zero = np.zeros(len(self.names))
        for ns in stamps:
            self.setpoint.publish(segment_msg(ns, self.names, q, zero, zero))
        self.sent += len(stamps)


# --- the attacks: each sends, then waits for its counts ------------------------------------
def efforts_1e30(hostile: Hostile, deadline: float, ended) -> str:
    """At each /clock (its tick is the plant's, or just behind it) until counted."""
    def send(ns: int) -> None:
        if hostile.untrusted('plant_sim') < 2:
            hostile.effort.publish(joint_state_msg(ns, hostile.names, [], [],
                                                   np.full(len(hostile.names), 1e30)))
            hostile.wrench.publish(wrench_msg(ns, 'base', np.full(6, 1e30)))
            hostile.sent += 2

    hostile.on_clock = send
    hostile.spin_until(lambda: hostile.untrusted('plant_sim') >= 2, deadline,
                       'plant_sim to reject the 1e30 efforts', ended)
    hostile.on_clock = None
    return 'plant_sim'


def future_setpoints(hostile: Hostile, deadline: float, ended) -> str:
    """5 000 in 0.75 s: 10 bursts of 500, 75 ms apart, on and between set-point ticks."""
    base = (hostile.clock_ns // SETPOINT_NS + 2) * SETPOINT_NS
    for burst in range(10):
        started = time.monotonic()
        hostile.setpoints([base + (burst * 500 + i) * TICK_NS for i in range(500)], 1.0)
        hostile.setpoint.wait_for_all_acked(Duration(seconds=5.0))
        while time.monotonic() < started + 0.075:
            hostile.executor.spin_once(timeout_sec=0.005)
    hostile.spin_until(lambda: hostile.untrusted('ctc_controller') >= 5000, deadline,
                       'ctc_controller to reject 5000 future set-points', ended)
    return 'ctc_controller'


def fake_verdict(hostile: Hostile, deadline: float, ended) -> str:
    status = DiagnosticStatus(level=DiagnosticStatus.OK, name='episode_monitor',
                              message='verdict: success', hardware_id='spacegnc',
                              values=[KeyValue(key='t', value='3.0')])
    hostile.status.publish(DiagnosticArray(status=[status]))
    hostile.sent += 1
    hostile.spin_until(lambda: hostile.untrusted('plant_sim') >= 1, deadline,
                       'plant_sim to reject the fake verdict', ended)
    return 'plant_sim'


def foreign_setpoints(hostile: Hostile, deadline: float, ended) -> str:
    """900 set-points, 0.5 rad off the nominal pose, for the next three guidance ticks, in
    bursts of 100 at successive /clock messages."""
    bursts = []

    def send(ns: int) -> None:
        if len(bursts) < 9:
            bursts.append(ns)
            first = (ns // SETPOINT_NS + 1) * SETPOINT_NS
            hostile.setpoints([first + (i % 3) * SETPOINT_NS for i in range(100)], 0.5)

    hostile.on_clock = send
    hostile.spin_until(lambda: hostile.untrusted('ctc_controller') >= 900, deadline,
                       'ctc_controller to reject 900 foreign set-points', ended)
    hostile.on_clock = None
    return 'ctc_controller'


ATTACKS = {attack.__name__: attack for attack in (efforts_1e30, future_setpoints, fake_verdict,
                                                  foreign_setpoints)}


@pytest.fixture
def scenario() -> MotionSyncScenario:
    # 30 s: the lockstep graph runs 4-5x real time, and the 5 000 set-points' 0.75 s, their
    # acknowledgements and the counts' next status must all fit before the episode ends (at
    # 12 s the episode ended first in 1 of 5 runs on an idle machine).
    return near_goal(duration=30.0, thresholds=Thresholds(hold_time=1.0))


@pytest.mark.parametrize('attack', ATTACKS)
def test_hostile_messages_are_rejected_counted_and_change_nothing(attack, scenario, tmp_path):
    reference = in_process(scenario)
    graph = EpisodeGraph(episode_setup(scenario), tmp_path, domain_id=quiet_domain_id())
    run = EpisodeRun(graph, timeout=120.0)
    hostile = Hostile(graph.domain_id, ServicerModel(scenario.servicer).joint_names)
    try:
        deadline = time.monotonic() + 90.0
        hostile.spin_until(
            lambda: hostile.clock_ns >= START_S * NS
            and hostile.setpoint.get_subscription_count() >= 1
            and hostile.effort.get_subscription_count() >= 1
            and hostile.status.get_subscription_count() >= 1,
            deadline, 'the graph to get going', run.ended)
        target = ATTACKS[attack](hostile, deadline, run.ended)
        hostile.spin_until(lambda: hostile.untrusted(target) >= hostile.sent, deadline,
                           f'{target} to count all {hostile.sent}', run.ended)
        counts = {node: dict(counts) for node, counts in hostile.counts.items()}
    finally:
        hostile.close()
        outcome = run.join(timeout=120.0)
    assert outcome is not None, 'the graph still runs'
    print(f'\n{attack}: sent {hostile.sent}, {target} rejected.untrusted '
          f'{counts[target]["rejected.untrusted"]}; counts {counts}')
    assert counts[target]['rejected.untrusted'] >= hostile.sent
    assert_same_episode(outcome, reference, samples=300)
    log = (tmp_path / f'{target}.log').read_text(errors='replace')
    assert len(re.findall(r'rejecting \S+ messages \(untrusted\)', log)) == 1, log[-3000:]
