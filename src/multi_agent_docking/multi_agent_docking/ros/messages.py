"""Docking messages <-> arrays (common_interfaces only); the topics are in :mod:`.topics`.

Chaser and target states are ``nav_msgs/Odometry`` in ``world``: planar position in
``pose.position.{x, y}``, attitude as a yaw quaternion, and the twist expressed in ``world``
too (``child_frame_id: world``), so no rotation round-off enters the loop. What a chaser hears
of another is the same message type without attitude. Commands are ``geometry_msgs/
WrenchStamped``: force x, y (N) and torque z (N m). Stamps: integer ns of sim time, sub-step
``n`` at ``n * dt``.
"""

from __future__ import annotations

import math

import numpy as np
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from numpy.typing import ArrayLike, NDArray
from spacegnc_util.ros.conversions import (
    MessageRejected,
    stamp_from_ns,
    wrench_array,
)

Vector = NDArray[np.float64]


def planar_msg(ns: int, position: ArrayLike, velocity: ArrayLike, theta: float = 0.0,
               rate: float = 0.0) -> Odometry:
    msg = Odometry()
    msg.header.stamp = stamp_from_ns(ns)
    msg.header.frame_id = msg.child_frame_id = 'world'
    p, v = np.asarray(position, dtype=float), np.asarray(velocity, dtype=float)
    msg.pose.pose.position.x, msg.pose.pose.position.y = float(p[0]), float(p[1])
    msg.pose.pose.orientation.z = math.sin(0.5 * theta)
    msg.pose.pose.orientation.w = math.cos(0.5 * theta)
    msg.twist.twist.linear.x, msg.twist.twist.linear.y = float(v[0]), float(v[1])
    msg.twist.twist.angular.z = float(rate)
    return msg


def planar_arrays(msg: Odometry, field: str) -> tuple[Vector, Vector, float, float]:
    """``(position (2,), velocity (2,), theta, rate)``; NaN/Inf anywhere (the fields it does
    not read, the covariances, too) or a non-unit quaternion is a :class:`MessageRejected`."""
    p, o, tw = msg.pose.pose.position, msg.pose.pose.orientation, msg.twist.twist
    values = np.array((p.x, p.y, tw.linear.x, tw.linear.y, o.z, o.w, tw.angular.z))
    unread = (p.z, o.x, o.y, tw.linear.z, tw.angular.x, tw.angular.y, *msg.pose.covariance,
              *msg.twist.covariance)
    if not (np.isfinite(values).all() and np.isfinite(unread).all()):
        raise MessageRejected('nan', f'{field}: contains NaN or Inf')
    if abs(math.hypot(o.z, o.w) - 1.0) > 1e-6 or o.x or o.y:
        raise MessageRejected('size', f'{field}: orientation is not a unit yaw quaternion')
    return values[:2], values[2:4], 2.0 * math.atan2(o.z, o.w), float(values[6])


def command_msg(ns: int, force: ArrayLike) -> WrenchStamped:
    """``force (3,)``: f_x, f_y (N), tau (N m)."""
    msg = WrenchStamped()
    msg.header.stamp = stamp_from_ns(ns)
    msg.header.frame_id = 'world'
    f = np.asarray(force, dtype=float)
    msg.wrench.force.x, msg.wrench.force.y, msg.wrench.torque.z = (float(x) for x in f)
    return msg


def command_array(msg: WrenchStamped, field: str) -> Vector:
    """(3,) force x, y and torque z; NaN/Inf rejected."""
    return wrench_array(msg, field)[[0, 1, 5]]
