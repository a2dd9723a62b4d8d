"""target_sim: the tumbling target as a node.

On every ``/clock`` tick that is a multiple of its period it integrates the target to that
time and publishes ``target/odom`` (pose in world, twist in the target frame) and
``target/grasp/pose`` (the desired end-effector pose, world), stamped with the tick.

Hostile input (``RELIABILITY.md``): ``/clock`` is taken from ``plant_sim`` only
(:mod:`spacegnc_util.ros.trusted`; the rest is counted as ``rejected.untrusted``): a forged
clock far ahead had it step the target there, one period at a time, for ever (2^31 s is 2e10
steps), and one a little ahead ran the target ahead of the episode. A clock more than
``horizon`` past its next step (the plant's clock period is 10 s at the most) is counted as
``stamp`` and changes nothing.
"""

from __future__ import annotations

from typing import Any

from rosgraph_msgs.msg import Clock
from space_manipulator_dynamics.ros.markers import marker_array
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import (
    MessageRejected,
    ns_from_stamp,
    odometry_msg,
    pose_stamped_msg,
)
from spacegnc_util.ros.episode_file import load_section
from spacegnc_util.ros.graph_node import GraphNode
from spacegnc_util.ros.node_main import run
from spacegnc_util.ros.params import Param, declare
from spacegnc_util.ros.trusted import TrustedInputs

from .core.setup import TargetSetup, target_shapes

PARAMS = (
    Param('episode_file', '', 'episode YAML written by spacegnc launch (target section)'),
    Param('horizon', 10.0, 'a /clock more than this many sim seconds past the next step is '
          'rejected (the plant publishes one every 10 s at the most)', 0.0, 1000.0),
)


class TargetSimNode(GraphNode):
    """Torque-free target, stepped on the plant's clock."""

    def __init__(self, **kwargs: Any) -> None:
        """:param kwargs: passed to :class:`rclpy.node.Node` (tests: context, overrides)."""
        super().__init__('target_sim', **kwargs)
        params = declare(self, PARAMS)
        self._setup = load_section(params['episode_file'], 'target', TargetSetup)
        self._target = self._setup.build()
        self._period_ns = round(self._setup.period * 1e9)
        self._next_ns = 0
        self._horizon_ns = round(params['horizon'] * 1e9)
        self._odom = T.publisher(self, T.TARGET_ODOM)
        self._goal = T.publisher(self, T.GRASP_POSE)
        self._markers = T.publisher(self, T.TARGET_MARKERS)
        TrustedInputs(self, self.rejections).subscription(T.CLOCK, self._on_clock)

    def _on_clock(self, msg: Clock) -> None:
        ns = ns_from_stamp(msg.clock)
        if ns > self._next_ns + self._horizon_ns:
            self.rejections.reject(T.CLOCK.name, MessageRejected(
                'stamp', f'{T.CLOCK.name}: {ns} ns is more than {self._horizon_ns / 1e9:g} s '
                f'past the next step, {self._next_ns} ns'))
            return
        while ns >= self._next_ns:       # one step per period reached, never twice
            if self._next_ns > 0:
                self._target.step(self._setup.period)
            self._publish(self._next_ns)
            self._next_ns += self._period_ns

    def _publish(self, ns: int) -> None:
        target = self._target
        goal = self._setup.goal(target)
        self._odom.publish(odometry_msg(ns, 'world', 'target', target.q, target.v))
        self._goal.publish(pose_stamped_msg(ns, 'world', goal))
        self._markers.publish(marker_array(ns, 'world', 'target', target_shapes(target, goal),
                                           (0.85, 0.65, 0.2, 1.0)))


def main(args: list[str] | None = None) -> None:
    run(TargetSimNode, 'target_sim', args)
