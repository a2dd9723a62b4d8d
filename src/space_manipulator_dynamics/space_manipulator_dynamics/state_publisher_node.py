"""state_publisher: the servicer's and the target's frames on TF, and the URDF, for RViz2 and
Foxglove (what ``robot_state_publisher`` does for a fixed-base robot).

It listens to the true states the plant and the target publish and is on no path of the
control loop: nothing waits for it, so the lockstep episode is the same with or without it.

- ``robot_description`` (std_msgs/String, transient local): the URDF the plant's model is
  built from, once at start.
- ``/tf_static``: the links on fixed joints (``link7 -> ee``), once at start.
- ``/tf``, at every plant tick (100 Hz) or every ``period``: ``world -> base_link`` (the
  free-flyer) and every arm link in its parent, once the tick's ``servicer/joint_states`` and
  ``servicer/base/odom`` are both in (joined by stamp); ``world -> target`` and
  ``world -> goal`` as ``target/odom`` and ``target/grasp/pose`` come (every target period).

Every transform has the stamp of the state it comes from. NaN/Inf, wrong sizes, other joint
names, a stamp off the plant's grid, not newer than the last one on its topic or more than
``horizon`` after it are rejected: nothing is published for them, each kind is logged once and
the counts go out on ``episode/status`` (:mod:`spacegnc_util.ros.rejections`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from functools import partial
from typing import Any

import numpy as np
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import (
    MessageRejected,
    check_stamp_order,
    joint_state_arrays,
    ns_from_stamp,
    odometry_arrays,
    xyzquat_from_pose,
)
from spacegnc_util.ros.episode_file import load_section
from spacegnc_util.ros.graph_node import GraphNode
from spacegnc_util.ros.node_main import run
from spacegnc_util.ros.params import Param, declare
from spacegnc_util.ros.stamp_join import StampJoin
from std_msgs.msg import String

from .core.config import PayloadConfig, resolve_urdf
from .core.frames import WORLD, ServicerFrames, placement_transform
from .core.model import ServicerModel
from .core.plant import PlantSetup
from .ros.tf import tf_message

PARAMS = (
    Param('episode_file', '', 'episode YAML written by spacegnc launch (plant section: the '
          'servicer model and its control period)'),
    Param('period', 0.0, 'sim seconds between two servicer transforms on /tf, a multiple of '
          'the control period (0: every plant tick, 100 Hz)', 0.0, 100.0),
    Param('horizon', 1.0, 'a state stamped more than this many sim seconds after the last one '
          'of its topic is rejected (the plant and the target send every tick; at least one '
          'tick)', 0.01, 100.0),
    Param('target_frame', 'target', 'TF name of the target body frame'),
    Param('goal_frame', 'goal', 'TF name of the desired end-effector pose (target/grasp/pose)'),
)

JOINTS, BASE, TARGET, GOAL = (T.JOINT_STATES.name, T.BASE_ODOM.name, T.TARGET_ODOM.name,
                              T.GRASP_POSE.name)


class StatePublisherNode(GraphNode):
    """True states in, TF and the robot description out."""

    def __init__(self, **kwargs: Any) -> None:
        """:param kwargs: passed to :class:`rclpy.node.Node` (tests: context, overrides)."""
        super().__init__('state_publisher', **kwargs)
        params = declare(self, PARAMS)
        setup = load_section(params['episode_file'], 'plant', PlantSetup)
        # The arm's frames without a held payload: a ball-jointed one (paper 001) adds joints
        # that servicer/joint_states does not carry (its state is servicer/payload/odom).
        servicer = ServicerModel(replace(setup.config.servicer, payload=PayloadConfig()))
        self._frames = ServicerFrames(servicer)
        self._names = servicer.joint_names
        self._dt_ns = round(setup.config.dt * 1e9)
        period_ns = round(params['period'] * 1e9)
        if period_ns % self._dt_ns:
            raise ValueError(f'period: {params["period"]:g} s is not a multiple of the control '
                             f'period, {self._dt_ns / 1e9:g} s')
        self._every_ns = period_ns or self._dt_ns
        self._horizon_ns = round(params['horizon'] * 1e9)
        self._target_frame, self._goal_frame = params['target_frame'], params['goal_frame']
        self._last_ns: dict[str, int] = {}
        self._join = StampJoin(('joints', 'base'))
        self._tf = T.publisher(self, T.TF)
        description = T.publisher(self, T.ROBOT_DESCRIPTION)
        description.publish(String(data=resolve_urdf(setup.config.servicer.urdf).read_text()))
        T.publisher(self, T.TF_STATIC).publish(tf_message(0, self._frames.static_transforms()))
        self._take(T.JOINT_STATES, lambda m, name: joint_state_arrays(m, self._names, name)[0],
                   partial(self._servicer_tick, 'joints', JOINTS))
        self._take(T.BASE_ODOM, lambda m, name: odometry_arrays(m, name)[0],
                   partial(self._servicer_tick, 'base', BASE))
        self._take(T.TARGET_ODOM, lambda m, name: odometry_arrays(m, name)[0],
                   partial(self._world_pose, self._target_frame))
        self._take(T.GRASP_POSE, lambda m, name: xyzquat_from_pose(m.pose, name),
                   partial(self._world_pose, self._goal_frame))
        self.get_logger().info(f'{len(self._frames.links)} links, /tf every '
                               f'{self._every_ns / 1e6:g} ms of sim time')

    def _take(self, topic: T.Topic, parse: Callable[[Any, str], np.ndarray],
              then: Callable[[int, np.ndarray], None]) -> None:
        """Subscribe to ``topic``: each message parsed and its stamp accepted, else rejected
        and counted."""
        def on_message(msg: Any) -> None:
            try:
                value = parse(msg, topic.name)
                ns = self._accept(topic.name, msg.header.stamp)
            except MessageRejected as error:
                self.rejections.reject(topic.name, error)
                return
            then(ns, value)
        T.subscription(self, topic, on_message)

    # --- the servicer: joints and base joined by stamp ------------------------------------
    def _servicer_tick(self, name: str, topic: str, ns: int, value: np.ndarray) -> None:
        if ns % self._every_ns:
            return
        if self._join.put(name, ns, value):
            self.rejections.reject(topic, MessageRejected(
                'full', f'{topic}: {len(self._join)} ticks wait already'))
        both = self._join.take(ns)
        if both is None:
            return
        self._join.drop_before(ns)
        joints, base = both
        self._tf.publish(tf_message(ns, self._frames.transforms(np.concatenate((base, joints)))))

    # --- the target and the goal: world poses ---------------------------------------------
    def _world_pose(self, frame: str, ns: int, pose: np.ndarray) -> None:
        self._tf.publish(tf_message(ns, [placement_transform(WORLD, frame, pose)]))

    def _accept(self, topic: str, stamp: Any) -> int:
        """The stamp in ns, if it is on the plant's grid, newer than the last on ``topic``
        and within ``horizon`` of it (a forged far-future stamp would freeze the view)."""
        ns = ns_from_stamp(stamp)
        last = self._last_ns.get(topic)
        if ns < 0 or ns % self._dt_ns:
            raise MessageRejected('stamp', f'{topic}: stamp {ns} ns is off the control grid '
                                  f'({self._dt_ns} ns)')
        check_stamp_order(topic, ns, last, self._horizon_ns)
        self._last_ns[topic] = ns
        return ns


def main(args: list[str] | None = None) -> None:
    run(StatePublisherNode, 'state_publisher', args)
