"""guidance: desired arm joint rates every guidance period, as controller set-point segments.

The guidance law is the episode file's (classical, or a policy file), or the policy file named
by the ``policy_file`` parameter; a policy acts with its mean action (an ``.onnx`` export with
onnxruntime, and then the node never imports torch). Lockstep: at every guidance
tick k (a multiple of the period) it waits for the navigation states of the servicer and the
target stamped k, runs the guidance core on them and publishes
the set-point segment starting at k on ``guidance/setpoint``. A failure-aware law (its
``uses_health``: ``classical_aware``) also waits for ``servicer/joint_health`` stamped k and is
told the locked joints; the others never subscribe to it (the unaware case of paper 002).
With ``safety_filter`` (or a ``+filter`` guidance in the episode file) the law's rates pass
through the control-barrier-function filter (``drl_guidance.core.safety_filter``) that keeps
the arm clear of the target and its base, and the node logs every
:data:`FILTER_LOG_STEPS` steps how many commands it changed and by how much.

Hostile input (``RELIABILITY.md``): an input is parsed first (NaN/Inf, sizes, names are
counted by kind), then its stamp: older than the next guidance tick, or more than ``horizon``
after the newest input taken (or the next tick), is a ``stamp`` rejection. Without the horizon,
four well-formed inputs stamped past the episode's end completed a tick there: guidance served
it, and rejected every real tick after it as old. (Not from the next tick alone: a realtime
guidance that falls behind must still take the real inputs, which are never more than a period
after the newest.)
"""

from __future__ import annotations

from functools import partial
from typing import Any

import numpy as np
import pinocchio as pin
from episode_loop.core.episode_setup import GuidanceSetup
from episode_loop.core.nav_state import NavState
from episode_loop.core.rates import RateIntegrator
from spacegnc_util.ros import topics as T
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
from spacegnc_util.ros.joint_health import failed_joints
from spacegnc_util.ros.node_main import run
from spacegnc_util.ros.params import Param, declare
from spacegnc_util.ros.stamp_filter import subscribe_by_stamp
from spacegnc_util.ros.stamp_join import StampJoin
from target_sim.core.setup import goal_twist

from .core.safety_filter import FilteredGuidance
from .core.selection import build_guidance, select_guidance, with_safety_filter

#: Guidance steps between two logs of what the safety filter changed (30 s at 0.3 s).
FILTER_LOG_STEPS = 100

PARAMS = (
    Param('episode_file', '', 'episode YAML written by spacegnc launch (guidance section)'),
    Param('policy_file', '', "act with this policy file instead of the episode file's "
          "guidance law ('ppo': the policy drl_guidance ships for the episode's task; a .onnx "
          "file: served by onnxruntime, torch not imported; '': keep it)"),
    Param('safety_filter', False, "put the safety filter behind the guidance law (the episode "
          "file's choice when false)"),
    Param('horizon', 1.0, 'inputs stamped more than this many sim seconds after the next '
          'guidance tick, or after the newest input taken, are rejected: nothing of the graph '
          'is that far ahead', 0.01, 100.0),
)


class GuidanceNode(GraphNode):
    """Runs one guidance law (the classical baseline, or a policy) on navigation states."""

    def __init__(self, **kwargs: Any) -> None:
        """:param kwargs: passed to :class:`rclpy.node.Node` (tests: context, overrides)."""
        super().__init__('guidance', **kwargs)
        params = declare(self, PARAMS)
        setup = load_section(params['episode_file'], 'guidance', GuidanceSetup)
        if params['policy_file']:
            setup = select_guidance(setup, params['policy_file'])
        if params['safety_filter']:
            setup = with_safety_filter(setup)
        self._guidance = build_guidance(setup)     # a bad policy file stops here, exit code 2
        filtered = isinstance(self._guidance, FilteredGuidance)
        self._filter_stats = self._guidance.filter.stats if filtered else None
        if filtered:
            self.get_logger().info('the safety filter guards the guidance law')
        if setup.kind == 'policy':
            self.get_logger().info(f'acting with the policy {setup.policy_file}')
        self._names = self._guidance.servicer.joint_names
        self._rates = RateIntegrator(setup.arm_q0, setup.period)
        self._period_ns = round(setup.period * 1e9)
        self._next_ns = 0
        self._horizon_ns = round(params['horizon'] * 1e9)
        self._newest_ns = 0                       # the newest stamp of an input taken
        inputs = [('joints', T.NAV_JOINT_STATES,
                   lambda m, name: joint_state_arrays(m, self._names, name)),
                  ('base', T.NAV_BASE_ODOM, odometry_arrays),
                  ('target', T.NAV_TARGET_ODOM, odometry_arrays),
                  ('goal', T.NAV_GRASP_POSE, lambda m, name: se3_from_pose(m.pose, name))]
        if getattr(self._guidance, 'uses_health', False):
            inputs.append(('health', T.JOINT_HEALTH,
                           lambda m, name: failed_joints(m, self._names, name)))
        self._join = StampJoin(tuple(key for key, _, _ in inputs))
        self._rejections = self.rejections
        self._setpoint = T.publisher(self, T.SETPOINT)
        for key, topic, parse in inputs:
            subscribe_by_stamp(self, topic, self._is_guidance_tick,
                               partial(self._keep, key, topic.name, parse))

    def _is_guidance_tick(self, ns: int) -> bool:
        return ns % self._period_ns == 0

    def _keep(self, key: str, topic: str, parse, msg: object, ns: int) -> None:
        """Store the parsed input of a guidance tick (the ticks in between never get here);
        serve the tick once all four are in. Older incomplete ticks (lost in realtime) are
        dropped."""
        try:
            value = parse(msg, topic)
            if ns < self._next_ns:
                raise MessageRejected('stamp', f'{topic}: stamp {ns} ns is older than the '
                                      f'next guidance tick {self._next_ns} ns')
            newest = max(self._next_ns, self._newest_ns)
            if ns > newest + self._horizon_ns:
                raise MessageRejected('stamp', f'{topic}: stamp {ns} ns is more than '
                                      f'{self._horizon_ns / 1e9:g} s after {newest} ns')
        except MessageRejected as error:
            self._rejections.reject(topic, error)
            return
        self._newest_ns = max(self._newest_ns, ns)
        if self._join.put(key, ns, value):   # a flood of future stamps: the farthest went
            self._rejections.reject(topic, MessageRejected(
                'full', f'{topic}: {len(self._join)} guidance ticks wait already'))
        inputs = self._join.take(ns)
        if inputs is not None:
            self._join.drop_before(ns)
            self._serve(ns, *inputs)

    def _serve(self, ns: int, joints: tuple, base: tuple, target: tuple, goal: pin.SE3,
               health: tuple[int, ...] = ()) -> None:
        (q_arm, v_arm), (base_pose, base_twist), (target_pose, target_twist) = joints, base, target
        t = seconds_from_ns(ns)
        nav = NavState(t, np.concatenate((base_pose, q_arm)), np.concatenate((base_twist, v_arm)),
                       goal, goal_twist(pin.XYZQUATToSE3(target_pose), target_twist, goal),
                       health)
        segment = self._rates.segment(t, self._guidance(nav))
        self._setpoint.publish(segment_msg(ns, self._names, segment.positions,
                                           segment.velocities, segment.accelerations))
        self._next_ns = ns + self._period_ns
        stats = self._filter_stats
        if stats is not None and stats.steps % FILTER_LOG_STEPS == 0:
            self.get_logger().info(f'safety filter at t = {t:g} s: {stats}')


def main(args: list[str] | None = None) -> None:
    run(GuidanceNode, 'guidance', args)
