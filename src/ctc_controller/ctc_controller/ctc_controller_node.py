"""ctc_controller: computed-torque control as a node.

Lockstep: the efforts of tick k are computed once the navigation states stamped k have arrived
(and, on a guidance tick, the set-point segment starting at k), and published stamped k.
Realtime: the newest complete navigation state is served at once with the newest segment that
has started; late or missing inputs are skipped, never waited for. A segment that arrives after
its start is late but still the newest: it serves from the next tick on (guidance's first one,
stamped 0, always comes after tick 0 has been answered).
"""

from __future__ import annotations

import numpy as np
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from spacegnc_util.ros.conversions import (
    MessageRejected,
    joint_state_arrays,
    joint_state_msg,
    ns_from_stamp,
    odometry_arrays,
    seconds_from_ns,
    segment_arrays,
    wrench_msg,
)
from spacegnc_util.ros.episode_file import load_section
from spacegnc_util.ros.graph_node import GraphNode
from spacegnc_util.ros.node_main import run
from spacegnc_util.ros.params import Param, declare
from spacegnc_util.ros.qos import EPISODE_QOS
from spacegnc_util.ros.rejections import Rejections
from trajectory_msgs.msg import JointTrajectory

from .core.ctc import ComputedTorqueController, ControllerSetup
from .core.setpoint import JointSegment

PARAMS = (
    Param('episode_file', '', 'episode YAML written by spacegnc launch (controller section)'),
    Param('mode', 'lockstep', 'lockstep: wait for every input of a tick; realtime: serve the '
          'newest state with the newest set-point', choices=('lockstep', 'realtime')),
)


class CtcControllerNode(GraphNode):
    """Computed-torque controller: navigation states + set-point -> efforts."""

    def __init__(self, **kwargs) -> None:
        """:param kwargs: passed to :class:`rclpy.node.Node` (tests: parameter overrides)."""
        super().__init__('ctc_controller', **kwargs)
        params = declare(self, PARAMS)
        setup = load_section(params['episode_file'], 'controller', ControllerSetup)
        self._controller = ComputedTorqueController(setup.config)
        self._names = self._controller.servicer.joint_names
        self._base_reference = setup.base_reference()
        self._segment = setup.initial_segment()
        self._segment_ns = -1     # realtime: start of guidance's segment in use; -1: none yet
        self._tick_ns = round(1e9 / setup.rate_hz)
        self._setpoint_ns = round(setup.setpoint_period * 1e9)
        self._realtime = params['mode'] == 'realtime'
        self._next_ns = 0                         # the tick whose efforts come next
        self._joints: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._odom: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._segments: dict[int, JointSegment] = {}
        self._rejections = Rejections(self)
        self._effort = self.create_publisher(JointState, 'control/joint_effort', EPISODE_QOS)
        self._wrench = self.create_publisher(WrenchStamped, 'control/base_wrench', EPISODE_QOS)
        self.create_subscription(JointState, 'nav/servicer/joint_states', self._on_joints,
                                 EPISODE_QOS)
        self.create_subscription(Odometry, 'nav/servicer/base/odom', self._on_odom, EPISODE_QOS)
        self.create_subscription(JointTrajectory, 'guidance/setpoint', self._on_setpoint,
                                 EPISODE_QOS)

    def _fresh(self, ns: int, topic: str) -> int:
        if ns < self._next_ns:
            raise MessageRejected('stamp', f'{topic}: stamp {ns} ns is older than tick '
                                  f'{self._next_ns} ns')
        return ns

    def _on_joints(self, msg: JointState) -> None:
        try:
            ns = self._fresh(ns_from_stamp(msg.header.stamp), 'nav/servicer/joint_states')
            self._joints[ns] = joint_state_arrays(msg, self._names, 'nav/servicer/joint_states')
        except MessageRejected as error:
            self._rejections.reject('nav/servicer/joint_states', error)
            return
        self._run()

    def _on_odom(self, msg: Odometry) -> None:
        try:
            ns = self._fresh(ns_from_stamp(msg.header.stamp), 'nav/servicer/base/odom')
            self._odom[ns] = odometry_arrays(msg, 'nav/servicer/base/odom')
        except MessageRejected as error:
            self._rejections.reject('nav/servicer/base/odom', error)
            return
        self._run()

    def _newest_segment(self, t0_ns: int) -> None:
        """Realtime: a segment is taken while no newer one is in use or waiting."""
        latest = max(self._segments, default=self._segment_ns)
        if t0_ns <= latest:
            raise MessageRejected('stamp', f'guidance/setpoint: stamp {t0_ns} ns is not newer '
                                  f'than the segment of {latest} ns')

    def _on_setpoint(self, msg: JointTrajectory) -> None:
        try:
            t0_ns, q, qd, qdd = segment_arrays(msg, self._names, 'guidance/setpoint')
            if self._realtime:
                self._newest_segment(t0_ns)
            else:
                self._fresh(t0_ns, 'guidance/setpoint')
            self._segments[t0_ns] = JointSegment(seconds_from_ns(t0_ns), q, qd, qdd)
        except MessageRejected as error:
            self._rejections.reject('guidance/setpoint', error)
            return
        self._run()

    def _run(self) -> None:
        """Compute every tick whose inputs are complete: in order (lockstep) or the newest."""
        while True:
            if self._realtime:
                complete = sorted(set(self._joints) & set(self._odom))
                if not complete:
                    return
                ns = complete[-1]
                for old in [k for k in self._joints if k < ns]:
                    del self._joints[old]
                for old in [k for k in self._odom if k < ns]:
                    del self._odom[old]
                started = [t0 for t0 in self._segments if t0 <= ns]
                if started:
                    self._segment_ns = max(started)
                    self._segment = self._segments[self._segment_ns]
                    for t0 in started:
                        del self._segments[t0]
            else:
                ns = self._next_ns
                needs_segment = ns % self._setpoint_ns == 0
                if ns not in self._joints or ns not in self._odom or (
                        needs_segment and ns not in self._segments):
                    return
                if needs_segment:
                    self._segment = self._segments.pop(ns)
            (q_arm, v_arm), (xyzquat, twist) = self._joints.pop(ns), self._odom.pop(ns)
            t = seconds_from_ns(ns)
            efforts = self._controller.compute(
                np.concatenate((xyzquat, q_arm)), np.concatenate((twist, v_arm)),
                self._base_reference.at(t), self._segment.at(t))
            self._effort.publish(joint_state_msg(ns, self._names, [], [],
                                                 efforts.joint_torque))
            self._wrench.publish(wrench_msg(ns, 'base', efforts.base_wrench))
            self._next_ns = ns + self._tick_ns


def main(args: list[str] | None = None) -> None:
    run(CtcControllerNode, 'ctc_controller', args)
