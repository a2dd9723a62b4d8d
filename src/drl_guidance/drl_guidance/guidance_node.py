"""guidance: desired arm joint rates every guidance period, as controller set-point segments.

The guidance law is the episode file's (classical, or a policy file), or the policy file named
by the ``policy_file`` parameter; a policy acts with its mean action. Lockstep: at every guidance
tick k (a multiple of the period) it waits for the navigation states of the servicer and the
target stamped k, runs the guidance core on them and publishes
the set-point segment starting at k on ``guidance/setpoint``.
"""

from __future__ import annotations

from functools import partial

import numpy as np
import pinocchio as pin
from episode_loop.core.episode_setup import GuidanceSetup
from episode_loop.core.nav_state import NavState
from episode_loop.core.rates import RateIntegrator
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from spacegnc_util.ros.conversions import (
    MessageRejected,
    joint_state_arrays,
    odometry_arrays,
    se3_from_pose,
    seconds_from_ns,
    segment_msg,
)
from spacegnc_util.ros.episode_file import load_section
from spacegnc_util.ros.graph_node import GraphNode
from spacegnc_util.ros.node_main import run
from spacegnc_util.ros.params import Param, declare
from spacegnc_util.ros.qos import EPISODE_QOS
from spacegnc_util.ros.rejections import Rejections
from spacegnc_util.ros.stamp_filter import subscribe_by_stamp
from target_sim.core.setup import goal_twist
from trajectory_msgs.msg import JointTrajectory

from .core.selection import build_guidance, select_guidance

PARAMS = (
    Param('episode_file', '', 'episode YAML written by spacegnc launch (guidance section)'),
    Param('policy_file', '', "act with this policy file instead of the episode file's "
          "guidance law ('ppo': the policy shipped with drl_guidance; '': keep it)"),
)


class GuidanceNode(GraphNode):
    """Runs one guidance law (the classical baseline, or a policy) on navigation states."""

    def __init__(self) -> None:
        super().__init__('guidance')
        params = declare(self, PARAMS)
        setup = load_section(params['episode_file'], 'guidance', GuidanceSetup)
        if params['policy_file']:
            setup = select_guidance(setup, params['policy_file'])
        self._guidance = build_guidance(setup)     # a bad policy file stops here, exit code 2
        if setup.kind == 'policy':
            self.get_logger().info(f'acting with the policy {setup.policy_file}')
        self._names = self._guidance.servicer.joint_names
        self._rates = RateIntegrator(setup.arm_q0, setup.period)
        self._period_ns = round(setup.period * 1e9)
        self._next_ns = 0
        self._inputs: dict[str, dict[int, object]] = {
            'joints': {}, 'base': {}, 'target': {}, 'goal': {}}
        self._rejections = Rejections(self)
        self._setpoint = self.create_publisher(JointTrajectory, 'guidance/setpoint', EPISODE_QOS)
        for key, msg_type, topic, parse in (
                ('joints', JointState, 'nav/servicer/joint_states',
                 lambda m: joint_state_arrays(m, self._names, 'nav/servicer/joint_states')),
                ('base', Odometry, 'nav/servicer/base/odom',
                 lambda m: odometry_arrays(m, 'nav/servicer/base/odom')),
                ('target', Odometry, 'nav/target/odom',
                 lambda m: odometry_arrays(m, 'nav/target/odom')),
                ('goal', PoseStamped, 'nav/target/grasp/pose',
                 lambda m: se3_from_pose(m.pose, 'nav/target/grasp/pose'))):
            subscribe_by_stamp(self, msg_type, topic, EPISODE_QOS, self._is_guidance_tick,
                               partial(self._keep, key, topic, parse))

    def _is_guidance_tick(self, ns: int) -> bool:
        return ns % self._period_ns == 0

    def _keep(self, key: str, topic: str, parse, msg: object, ns: int) -> None:
        """Store the parsed input of a guidance tick (the ticks in between never get here)."""
        try:
            if ns < self._next_ns:
                raise MessageRejected('stamp', f'{topic}: stamp {ns} ns is older than the '
                                      f'next guidance tick {self._next_ns} ns')
            self._inputs[key][ns] = parse(msg)
        except MessageRejected as error:
            self._rejections.reject(topic, error)
            return
        self._run()

    def _run(self) -> None:
        """Serve the oldest guidance tick whose inputs are all in; older incomplete ones (lost
        in realtime) are dropped."""
        complete = set.intersection(*(set(stored) for stored in self._inputs.values()))
        if not complete:
            return
        ns = min(complete)
        for stored in self._inputs.values():
            for old in [k for k in stored if k < ns]:
                del stored[old]
        (q_arm, v_arm), (base_pose, base_twist) = (self._inputs['joints'].pop(ns),
                                                   self._inputs['base'].pop(ns))
        target_pose, target_twist = self._inputs['target'].pop(ns)
        goal = self._inputs['goal'].pop(ns)
        t = seconds_from_ns(ns)
        nav = NavState(t, np.concatenate((base_pose, q_arm)), np.concatenate((base_twist, v_arm)),
                       goal, goal_twist(pin.XYZQUATToSE3(target_pose), target_twist, goal))
        segment = self._rates.segment(t, self._guidance(nav))
        self._setpoint.publish(segment_msg(ns, self._names, segment.positions,
                                           segment.velocities, segment.accelerations))
        self._next_ns = ns + self._period_ns


def main(args: list[str] | None = None) -> None:
    run(GuidanceNode, 'guidance', args)
