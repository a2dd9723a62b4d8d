"""nav_noise: true states in, navigation measurements out (the measurement models of
:mod:`navigation.core.measurement`).

Exactly one output per accepted input, with the input's stamp and frame ids, so lockstep
consumers match ticks by stamp; a delayed measurement is the value of an earlier tick carried
under the current stamp. NaN/Inf, wrong sizes, other joint names, and stamps not newer than the
last on their topic or more than ``horizon`` after it are rejected: nothing is published for
them, each kind is logged once and the counts go out on ``episode/status`` (by kind and by
topic, at most every 0.1 s: :mod:`spacegnc_util.ros.rejections`).

Hostile input (``RELIABILITY.md``): the state topics are not gated, and a well-formed state
stamped far ahead (past the episode's end, 2^31 s) was taken: every real one after it was
"not newer" and the graph stalled. Nothing of the graph is ever more than one period ahead of
the last state on a topic, so ``horizon`` (1 s) bounds how far a stamp may jump.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from geometry_msgs.msg import Pose, PoseStamped, Twist
from nav_msgs.msg import Odometry
from rclpy.publisher import Publisher
from sensor_msgs.msg import JointState
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import (
    MessageRejected,
    check_stamp_order,
    joint_effort_arrays,
    joint_state_arrays,
    ns_from_stamp,
    odometry_arrays,
    xyzquat_from_pose,
)
from spacegnc_util.ros.episode_file import load_section
from spacegnc_util.ros.graph_node import GraphNode
from spacegnc_util.ros.node_main import run
from spacegnc_util.ros.params import Param, declare

from .core.measurement import NavigationSetup, load_config

PARAMS = (
    Param('episode_file', '', 'episode YAML written by spacegnc launch: its navigation section '
          'sets the models and the seed (then config_file and seed are not used)'),
    Param('config_file', '', 'YAML of NavNoiseConfig (measurement models and input periods); '
          'empty: perfect navigation'),
    Param('seed', 0, 'seed of the measurement noise (np.random.SeedSequence)', 0, 2 ** 62),
    Param('horizon', 1.0, 'a stamp more than this many sim seconds after the last accepted on '
          'its topic is rejected (the plant and the target send every tick; at least one '
          'tick)', 0.01, 100.0),
)

JOINTS, BASE = T.JOINT_STATES.name, T.BASE_ODOM.name
TARGET, GOAL = T.TARGET_ODOM.name, T.GRASP_POSE.name
Measure = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]


class NavNoiseNode(GraphNode):
    """Navigation measurement models between the true-state topics and guidance."""

    def __init__(self, **kwargs: Any) -> None:
        """:param kwargs: passed to :class:`rclpy.node.Node` (tests: context, overrides)."""
        super().__init__('nav_noise', **kwargs)
        params = declare(self, PARAMS)
        if params['episode_file']:
            setup = load_section(params['episode_file'], 'navigation', NavigationSetup)
            source = f'the episode file, seed {setup.seed}'
        else:
            setup = NavigationSetup(load_config(params['config_file']), params['seed'])
            source = f'{params["config_file"]}, seed {setup.seed}'
        config = setup.config
        self._noise = setup.build()
        self._periods = {JOINTS: config.servicer_period, BASE: config.servicer_period,
                         TARGET: config.target_period, GOAL: config.target_period}
        self._base_cov = _covariances(self._noise.base.pose_variance,
                                      self._noise.base.twist_variance)
        self._target_cov = _covariances(self._noise.target.pose_variance,
                                        self._noise.target.twist_variance)
        self._horizon_ns = round(params['horizon'] * 1e9)
        self._names: list[str] | None = None       # fixed by the first accepted joint_states
        self._last_ns: dict[str, int] = {}
        self._period_checked: set[str] = set()
        self._joints_out = T.publisher(self, T.NAV_JOINT_STATES)
        self._base_out = T.publisher(self, T.NAV_BASE_ODOM)
        self._target_out = T.publisher(self, T.NAV_TARGET_ODOM)
        self._goal_out = T.publisher(self, T.NAV_GRASP_POSE)
        T.subscription(self, T.JOINT_STATES, self._on_joint_states)
        T.subscription(self, T.BASE_ODOM, self._on_base_odom)
        T.subscription(self, T.TARGET_ODOM, self._on_target_odom)
        T.subscription(self, T.GRASP_POSE, self._on_goal)
        self.get_logger().info('perfect navigation' if config.is_zero
                               else f'measurement models from {source}')

    def _on_joint_states(self, msg: JointState) -> None:
        try:
            names = self._names if self._names is not None else _first_names(msg.name)
            q, qd = joint_state_arrays(msg, names, JOINTS)
            effort = joint_effort_arrays(msg, names, JOINTS) if len(msg.effort) else None
            self._accept_stamp(JOINTS, msg.header.stamp)
        except MessageRejected as error:
            self._reject(JOINTS, error)
            return
        self._names = names
        q, qd = self._noise.measure_joints(q, qd)
        out = JointState(header=msg.header, name=names, position=q.tolist(),
                         velocity=qd.tolist())
        if effort is not None:       # not a navigation quantity: passed on as measured
            out.effort = effort.tolist()
        self._joints_out.publish(out)

    def _on_base_odom(self, msg: Odometry) -> None:
        self._odometry(BASE, msg, self._noise.measure_base, self._base_cov, self._base_out)

    def _on_target_odom(self, msg: Odometry) -> None:
        self._odometry(TARGET, msg, self._noise.measure_target, self._target_cov,
                       self._target_out)

    def _on_goal(self, msg: PoseStamped) -> None:
        try:
            pose = xyzquat_from_pose(msg.pose, GOAL)
            self._accept_stamp(GOAL, msg.header.stamp)
        except MessageRejected as error:
            self._reject(GOAL, error)
            return
        out = PoseStamped(header=msg.header)
        _fill_pose(out.pose, self._noise.measure_goal(pose))
        self._goal_out.publish(out)

    def _odometry(self, topic: str, msg: Odometry, measure: Measure,
                  covariances: tuple[np.ndarray, np.ndarray], publisher: Publisher) -> None:
        try:
            pose, twist = odometry_arrays(msg, topic)
            self._accept_stamp(topic, msg.header.stamp)
        except MessageRejected as error:
            self._reject(topic, error)
            return
        pose, twist = measure(pose, twist)
        out = Odometry(header=msg.header, child_frame_id=msg.child_frame_id)
        _fill_pose(out.pose.pose, pose)
        _fill_twist(out.twist.twist, twist)
        out.pose.covariance, out.twist.covariance = covariances
        publisher.publish(out)

    def _accept_stamp(self, topic: str, stamp: Any) -> None:
        """Last check of a message: its stamp must be newer than the last accepted one."""
        ns = ns_from_stamp(stamp)
        last = self._last_ns.get(topic)
        check_stamp_order(topic, ns, last, self._horizon_ns)
        if last is not None and topic not in self._period_checked:
            self._period_checked.add(topic)
            period_ns = round(self._periods[topic] * 1e9)
            if ns - last != period_ns:
                self.get_logger().warning(
                    f'{topic}: input period {(ns - last) / 1e6:g} ms, the config says '
                    f'{period_ns / 1e6:g} ms: delays and bias steps assume the config')
        self._last_ns[topic] = ns

    def _reject(self, topic: str, error: MessageRejected) -> None:
        self.rejections.reject(topic, error)


def _first_names(names: Sequence[str]) -> list[str]:
    names = list(names)
    if len(set(names)) != len(names):
        raise MessageRejected('names', f'{JOINTS}: duplicate joint names {names}')
    return names


def _covariances(pose_variance: np.ndarray,
                 twist_variance: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Row-major 6x6 diagonal covariances (36,) for Odometry's pose and twist."""
    return np.diag(pose_variance).reshape(-1), np.diag(twist_variance).reshape(-1)


def _fill_pose(msg: Pose, xyzquat: np.ndarray) -> None:
    """Write ``[x, y, z, qx, qy, qz, qw]`` as is (no rotation-matrix round trip)."""
    p, o = msg.position, msg.orientation
    p.x, p.y, p.z, o.x, o.y, o.z, o.w = xyzquat.tolist()


def _fill_twist(msg: Twist, twist: np.ndarray) -> None:
    lin, ang = msg.linear, msg.angular
    lin.x, lin.y, lin.z, ang.x, ang.y, ang.z = twist.tolist()


def main(args: list[str] | None = None) -> None:
    run(NavNoiseNode, 'nav_noise', args)
