"""ctc_controller: computed-torque control as a node.

Lockstep: the efforts of tick k are computed once the navigation states stamped k have arrived
(and, on a guidance tick, the set-point segment starting at k), and published stamped k.
Realtime: the newest complete navigation state is served at once with the newest segment that
has started; late or missing inputs are skipped, never waited for. A segment that arrives after
its start is late but still the newest: it serves from the next tick on (guidance's first one,
stamped 0, always comes after tick 0 has been answered).

Hostile input (``RELIABILITY.md``): set-points are taken from ``guidance`` only
(:mod:`spacegnc_util.ros.trusted`; the rest is counted as ``rejected.untrusted``). A stamp off
the grid (a state between ticks, a set-point between set-point ticks) or more than ``horizon``
sim seconds past the tick served next is rejected (``stamp``): in lockstep nothing of the graph
is ahead of that tick, so what a node keeps is bounded (``horizon`` / period stamps per input),
and a flood of future set-points never pushes out the tick the controller waits for.
"""

from __future__ import annotations

import numpy as np
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from spacegnc_util.ros import topics as T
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
from spacegnc_util.ros.stamp_join import StampJoin
from spacegnc_util.ros.trusted import TrustedInputs
from trajectory_msgs.msg import JointTrajectory

from .core.ctc import ComputedTorqueController, ControllerSetup
from .core.setpoint import JointSegment

PARAMS = (
    Param('episode_file', '', 'episode YAML written by spacegnc launch (controller section)'),
    Param('mode', 'lockstep', 'lockstep: wait for every input of a tick; realtime: serve the '
          'newest state with the newest set-point', choices=('lockstep', 'realtime')),
    Param('horizon', 1.0, 'set-points (and, in lockstep, states) stamped more than this many '
          'sim seconds after the tick served next are rejected: nothing of the graph is that '
          'far ahead', 0.0, 100.0),
)
STATES = ('joints', 'odom')       # the navigation states of a tick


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
        self._horizon_ns = round(params['horizon'] * 1e9)
        self._next_ns = 0                         # the tick whose efforts come next
        self._join = StampJoin((*STATES, 'segment'))   # realtime: the states only
        self._segments: dict[int, JointSegment] = {}   # realtime: segments not started yet
        self._rejections = self.rejections
        self._effort = T.publisher(self, T.JOINT_EFFORT)
        self._wrench = T.publisher(self, T.BASE_WRENCH)
        T.subscription(self, T.NAV_JOINT_STATES, self._on_joints)
        T.subscription(self, T.NAV_BASE_ODOM, self._on_odom)
        TrustedInputs(self, self._rejections).subscription(T.SETPOINT, self._on_setpoint)

    def _admit(self, ns: int, topic: str, grid_ns: int, late: bool = False,
               ahead: bool = True) -> int:
        """``ns`` if a stamp of this input can be served: on its grid (``grid_ns``), not older
        than the tick served next (unless ``late`` is allowed), and (``ahead``) not past the
        horizon."""
        if ns % grid_ns:
            raise MessageRejected('stamp', f'{topic}: stamp {ns} ns is not on the '
                                  f'{grid_ns / 1e6:g} ms grid')
        if not late and ns < self._next_ns:
            raise MessageRejected('stamp', f'{topic}: stamp {ns} ns is older than tick '
                                  f'{self._next_ns} ns')
        if ahead and ns > self._next_ns + self._horizon_ns:
            raise MessageRejected('stamp', f'{topic}: stamp {ns} ns is more than '
                                  f'{self._horizon_ns / 1e9:g} s after tick {self._next_ns} ns')
        return ns

    def _on_joints(self, msg: JointState) -> None:
        topic = T.NAV_JOINT_STATES.name
        try:
            joints = joint_state_arrays(msg, self._names, topic)
            ns = self._admit_state(ns_from_stamp(msg.header.stamp), topic)
        except MessageRejected as error:
            self._rejections.reject(topic, error)
            return
        self._keep('joints', ns, joints)

    def _admit_state(self, ns: int, topic: str) -> int:
        # Realtime: no horizon, a controller that fell behind must still catch up.
        return self._admit(ns, topic, self._tick_ns, ahead=not self._realtime)

    def _on_odom(self, msg: Odometry) -> None:
        topic = T.NAV_BASE_ODOM.name
        try:
            odom = odometry_arrays(msg, topic)
            ns = self._admit_state(ns_from_stamp(msg.header.stamp), topic)
        except MessageRejected as error:
            self._rejections.reject(topic, error)
            return
        self._keep('odom', ns, odom)

    def _newer_segment(self, t0_ns: int) -> None:
        """Realtime: a segment is taken if newer than the one in use (one waiting with the
        same start is replaced)."""
        if t0_ns <= self._segment_ns:
            raise MessageRejected('stamp', f'{T.SETPOINT.name}: stamp {t0_ns} ns is not newer '
                                  f'than the segment in use, of {self._segment_ns} ns')

    def _on_setpoint(self, msg: JointTrajectory) -> None:
        topic = T.SETPOINT.name
        try:
            t0_ns, q, qd, qdd = segment_arrays(msg, self._names, topic)
            if self._realtime:
                self._newer_segment(t0_ns)
            self._admit(t0_ns, topic, self._setpoint_ns, late=self._realtime)
            segment = JointSegment(seconds_from_ns(t0_ns), q, qd, qdd)
        except MessageRejected as error:
            self._rejections.reject(topic, error)
            return
        if self._realtime:          # served from the first tick at or after its start
            self._segments[t0_ns] = segment
        else:
            self._keep('segment', t0_ns, segment)

    def _keep(self, name: str, ns: int, value: object) -> None:
        if self._join.put(name, ns, value):      # past the join's limit (realtime states)
            self._rejections.reject(name, MessageRejected(
                'full', f'{name}: {len(self._join)} stamps wait already; the farthest went'))
        if self._realtime:
            self._serve_newest(ns)
        else:
            self._serve_in_order()

    def _serve_in_order(self) -> None:
        """Lockstep: every tick from the next on whose states (and, at a set-point period, the
        segment starting there) are in."""
        while True:
            ns = self._next_ns
            needs_segment = ns % self._setpoint_ns == 0
            inputs = self._join.take(ns, (*STATES, 'segment') if needs_segment else STATES)
            if inputs is None:
                return
            if needs_segment:
                self._segment = inputs[2]
            self._compute(ns, *inputs[:2])

    def _serve_newest(self, ns: int) -> None:
        """Realtime: tick ``ns`` once its states are in (older incomplete ones are skipped),
        with the newest segment that has started by then."""
        states = self._join.take(ns, STATES)
        if states is None:
            return
        self._join.drop_before(ns)
        started = [t0 for t0 in self._segments if t0 <= ns]
        if started:
            self._segment_ns = max(started)
            self._segment = self._segments[self._segment_ns]
            for t0 in started:
                del self._segments[t0]
        self._compute(ns, *states)

    def _compute(self, ns: int, joints: tuple[np.ndarray, np.ndarray],
                 odom: tuple[np.ndarray, np.ndarray]) -> None:
        (q_arm, v_arm), (xyzquat, twist) = joints, odom
        t = seconds_from_ns(ns)
        efforts = self._controller.compute(
            np.concatenate((xyzquat, q_arm)), np.concatenate((twist, v_arm)),
            self._base_reference.at(t), self._segment.at(t))
        self._effort.publish(joint_state_msg(ns, self._names, [], [], efforts.joint_torque))
        self._wrench.publish(wrench_msg(ns, 'base_link', efforts.base_wrench))
        self._next_ns = ns + self._tick_ns


def main(args: list[str] | None = None) -> None:
    run(CtcControllerNode, 'ctc_controller', args)
