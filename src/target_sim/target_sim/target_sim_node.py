"""target_sim: the tumbling target as a node.

On every ``/clock`` tick that is a multiple of its period it integrates the target to that
time and publishes ``target/odom`` (pose in world, twist in the target frame) and
``target/grasp/pose`` (the desired end-effector pose, world), stamped with the tick.
"""

from __future__ import annotations

from rosgraph_msgs.msg import Clock
from space_manipulator_dynamics.ros.markers import marker_array
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import (
    ns_from_stamp,
    odometry_msg,
    pose_stamped_msg,
)
from spacegnc_util.ros.episode_file import load_section
from spacegnc_util.ros.graph_node import GraphNode
from spacegnc_util.ros.node_main import run
from spacegnc_util.ros.params import Param, declare

from .core.setup import TargetSetup, target_shapes

PARAMS = (
    Param('episode_file', '', 'episode YAML written by spacegnc launch (target section)'),
)


class TargetSimNode(GraphNode):
    """Torque-free target, stepped on the plant's clock."""

    def __init__(self) -> None:
        super().__init__('target_sim')
        params = declare(self, PARAMS)
        self._setup = load_section(params['episode_file'], 'target', TargetSetup)
        self._target = self._setup.build()
        self._period_ns = round(self._setup.period * 1e9)
        self._next_ns = 0
        self._odom = T.publisher(self, T.TARGET_ODOM)
        self._goal = T.publisher(self, T.GRASP_POSE)
        self._markers = T.publisher(self, T.TARGET_MARKERS)
        T.subscription(self, T.CLOCK, self._on_clock)

    def _on_clock(self, msg: Clock) -> None:
        ns = ns_from_stamp(msg.clock)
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
