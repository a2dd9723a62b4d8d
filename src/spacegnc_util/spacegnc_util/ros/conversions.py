"""Messages <-> core arrays, for every node (common_interfaces only).

Every ``*_from_msg`` validates what it reads and raises :class:`MessageRejected` with a ``kind``
(``nan``, ``size``, ``names``, ``stamp``), so a node can count rejections per kind and log each
kind once, and nothing malformed reaches a core. A message is judged whole: a NaN in a field the
node does not use (a covariance, the efforts of a state) rejects it too, and an array it does
not use must be empty or of the joints' size. (A message taken for its stamp is kept until its
tick: one taken for the parts a node reads could complete a tick for another node that reads
the rest; found by ``tests/fuzz.py``.)

Time: the cores count integer nanoseconds of sim time from the episode's start (``tick k`` at
``k * dt_ns``), so lockstep nodes match inputs to ticks exactly, with no float round-off. On the
wire (stamps, ``/clock``, and so the bags' log times) that time starts at :data:`EPOCH_NS`, a
real date, so that RViz2, Foxglove and ``ros2 bag info`` show one rather than 1970; only
:func:`stamp_from_ns` and :func:`ns_from_stamp` (and the raw reader in ``stamp_filter``) cross
between the two.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Pose, PoseStamped, WrenchStamped
from nav_msgs.msg import Odometry
from numpy.typing import ArrayLike, NDArray
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

Vector = NDArray[np.float64]
NS = 1_000_000_000


class MessageRejected(ValueError):
    """A message a node refuses; ``kind`` groups rejections for counting and logging."""

    def __init__(self, kind: str, message: str) -> None:
        super().__init__(message)
        self.kind = kind


def _finite(field: str, values: ArrayLike, size: int | None = None) -> Vector:
    array = np.asarray(values, dtype=np.float64).reshape(-1)
    if size is not None and array.size != size:
        raise MessageRejected('size', f'{field}: expected {size} values, got {array.size}')
    if not np.isfinite(array).all():
        raise MessageRejected('nan', f'{field}: contains NaN or Inf')
    return array


def _unused(field: str, values: ArrayLike, size: int) -> None:
    """An array the node does not read: empty, or ``size`` finite values."""
    if len(values):
        _finite(field, values, size)


# --- time ---------------------------------------------------------------------------------
#: The wire time of the episode's start: 2000-01-01T12:00:00 UTC, the calendar instant of the
#: J2000 epoch of astrodynamics (J2000 proper is in TT, 64.184 s earlier in UTC), ns since 1970.
EPOCH_NS = 946_728_000 * NS


def stamp_from_ns(ns: int) -> Time:
    """The wire stamp of ``ns`` of episode time."""
    return Time(sec=int((ns + EPOCH_NS) // NS), nanosec=int((ns + EPOCH_NS) % NS))


def ns_from_stamp(stamp: Time) -> int:
    """The episode time of a wire stamp, ns (negative before the episode's start)."""
    return int(stamp.sec) * NS + int(stamp.nanosec) - EPOCH_NS


def seconds_from_ns(ns: int) -> float:
    return ns / NS


def check_stamp_order(topic: str, ns: int, last_ns: int | None, horizon_ns: int) -> None:
    """A state's stamp must be newer than the last taken on its topic (``last_ns``, None for
    the first) and at most ``horizon_ns`` after it: a forged far-future stamp, once taken,
    would make every real state after it look old."""
    if last_ns is None:
        return
    if ns <= last_ns:
        raise MessageRejected('stamp', f'{topic}: stamp {ns} ns is not newer than the '
                              f'last one, {last_ns} ns')
    if ns > last_ns + horizon_ns:
        raise MessageRejected('stamp', f'{topic}: stamp {ns} ns is more than '
                              f'{horizon_ns / NS:g} s after the last one, {last_ns} ns')


# --- poses ----------------------------------------------------------------------------------
def pose_msg(placement: pin.SE3) -> Pose:
    msg = Pose()
    x, y, z = placement.translation.tolist()
    msg.position.x, msg.position.y, msg.position.z = x, y, z
    qx, qy, qz, qw = pin.Quaternion(placement.rotation).coeffs().tolist()
    msg.orientation.x, msg.orientation.y, msg.orientation.z, msg.orientation.w = qx, qy, qz, qw
    return msg


def xyzquat_from_pose(msg: Pose, field: str = 'pose') -> Vector:
    """(7,) ``[x, y, z, qx, qy, qz, qw]``, quaternion renormalised (rejects a zero one)."""
    p, o = msg.position, msg.orientation
    values = _finite(field, (p.x, p.y, p.z, o.x, o.y, o.z, o.w))
    with np.errstate(over='ignore'):        # 1e300 components: norm inf, rejected, no warning
        norm = float(np.linalg.norm(values[3:]))
    if not 0.5 < norm < 1.5:
        raise MessageRejected('nan', f'{field}: quaternion norm {norm:.3g} is not ~1')
    if abs(norm - 1.0) > 1e-12:      # leave an already unit quaternion bit-exact
        values[3:] /= norm
    return values


def se3_from_pose(msg: Pose, field: str = 'pose') -> pin.SE3:
    return pin.XYZQUATToSE3(xyzquat_from_pose(msg, field))


def pose_stamped_msg(ns: int, frame_id: str, placement: pin.SE3) -> PoseStamped:
    msg = PoseStamped()
    msg.header.stamp = stamp_from_ns(ns)
    msg.header.frame_id = frame_id
    msg.pose = pose_msg(placement)
    return msg


# --- odometry: pose in frame_id, twist in child_frame_id (body) -------------------------
def odometry_msg(ns: int, frame_id: str, child_frame_id: str, xyzquat: ArrayLike,
                 twist_body: ArrayLike, pose_variance: ArrayLike | None = None,
                 twist_variance: ArrayLike | None = None) -> Odometry:
    """Odometry with diagonal covariances (6,) ``[x, y, z, rx, ry, rz]`` when given."""
    msg = Odometry()
    msg.header.stamp = stamp_from_ns(ns)
    msg.header.frame_id = frame_id
    msg.child_frame_id = child_frame_id
    msg.pose.pose = pose_msg(pin.XYZQUATToSE3(np.asarray(xyzquat, dtype=float)))
    tw = np.asarray(twist_body, dtype=float).tolist()
    lin, ang = msg.twist.twist.linear, msg.twist.twist.angular
    lin.x, lin.y, lin.z, ang.x, ang.y, ang.z = tw
    if pose_variance is not None:
        msg.pose.covariance = np.diag(np.asarray(pose_variance, dtype=float)).reshape(-1)
    if twist_variance is not None:
        msg.twist.covariance = np.diag(np.asarray(twist_variance, dtype=float)).reshape(-1)
    return msg


def odometry_arrays(msg: Odometry, field: str = 'odom') -> tuple[Vector, Vector]:
    """``(xyzquat (7,), twist_body (6,))`` from an Odometry."""
    tw = msg.twist.twist
    twist = _finite(f'{field}.twist', (tw.linear.x, tw.linear.y, tw.linear.z,
                                       tw.angular.x, tw.angular.y, tw.angular.z))
    pose = xyzquat_from_pose(msg.pose.pose, f'{field}.pose')
    _finite(f'{field}.pose.covariance', msg.pose.covariance)
    _finite(f'{field}.twist.covariance', msg.twist.covariance)
    return pose, twist


# --- joints -------------------------------------------------------------------------------
def joint_state_msg(ns: int, names: Sequence[str], positions: ArrayLike,
                    velocities: ArrayLike, efforts: ArrayLike | None = None) -> JointState:
    msg = JointState()
    msg.header.stamp = stamp_from_ns(ns)
    msg.name = list(names)
    msg.position = np.asarray(positions, dtype=float).tolist()
    msg.velocity = np.asarray(velocities, dtype=float).tolist()
    if efforts is not None:
        msg.effort = np.asarray(efforts, dtype=float).tolist()
    return msg


def _few(items: Sequence[str], most: int = 5, width: int = 40) -> str:
    """At most ``most`` of ``items``, each cut to ``width`` characters: the error is logged,
    and a message can hold 10 000 names of any length."""
    shown = [item if len(item) <= width else item[:width] + '...' for item in items[:most]]
    return str(shown) if len(items) <= most else f'{shown} and {len(items) - most} more'


def _order(msg_names: Sequence[str], names: Sequence[str], field: str) -> list[int]:
    if list(msg_names) == list(names):
        return list(range(len(names)))
    unknown = sorted(set(msg_names) - set(names))
    missing = sorted(set(names) - set(msg_names))
    if unknown or missing or len(msg_names) != len(names):
        raise MessageRejected('names', f'{field}: {len(msg_names)} names, unknown joints '
                              f'{_few(unknown)}, missing {_few(missing)}')
    return [list(msg_names).index(name) for name in names]


def joint_state_arrays(msg: JointState, names: Sequence[str],
                       field: str = 'joint_states') -> tuple[Vector, Vector]:
    """``(q, qd)`` ordered as ``names``; rejects unknown or missing joints and NaN (the
    effort, not read, empty or of the joints' size)."""
    n = len(names)
    order = _order(msg.name, names, field)
    q = _finite(f'{field}.position', msg.position, n)[order]
    qd = _finite(f'{field}.velocity', msg.velocity, n)[order]
    _unused(f'{field}.effort', msg.effort, n)
    return q, qd


def joint_effort_arrays(msg: JointState, names: Sequence[str],
                        field: str = 'joint_effort') -> Vector:
    """The efforts ordered as ``names`` (position and velocity, not read, empty or of the
    joints' size)."""
    order = _order(msg.name, names, field)
    effort = _finite(f'{field}.effort', msg.effort, len(names))[order]
    _unused(f'{field}.position', msg.position, len(names))
    _unused(f'{field}.velocity', msg.velocity, len(names))
    return effort


# --- base wrench --------------------------------------------------------------------------
def wrench_msg(ns: int, frame_id: str, wrench: ArrayLike) -> WrenchStamped:
    msg = WrenchStamped()
    msg.header.stamp = stamp_from_ns(ns)
    msg.header.frame_id = frame_id
    f, t = msg.wrench.force, msg.wrench.torque
    f.x, f.y, f.z, t.x, t.y, t.z = np.asarray(wrench, dtype=float).tolist()
    return msg


def wrench_array(msg: WrenchStamped, field: str = 'base_wrench') -> Vector:
    f, t = msg.wrench.force, msg.wrench.torque
    return _finite(field, (f.x, f.y, f.z, t.x, t.y, t.z))


# --- arm set-point segments ---------------------------------------------------------------
def segment_msg(ns: int, names: Sequence[str], positions: ArrayLike, velocities: ArrayLike,
                accelerations: ArrayLike) -> JointTrajectory:
    """A set-point segment as a one-point trajectory: its start state, stamped with its start."""
    msg = JointTrajectory()
    msg.header.stamp = stamp_from_ns(ns)
    msg.joint_names = list(names)
    point = JointTrajectoryPoint()
    point.positions = np.asarray(positions, dtype=float).tolist()
    point.velocities = np.asarray(velocities, dtype=float).tolist()
    point.accelerations = np.asarray(accelerations, dtype=float).tolist()
    msg.points = [point]
    return msg


def segment_arrays(msg: JointTrajectory, names: Sequence[str],
                   field: str = 'setpoint') -> tuple[int, Vector, Vector, Vector]:
    """``(t0_ns, q, qd, qdd)`` of a one-point set-point trajectory, ordered as ``names``."""
    if len(msg.points) != 1:
        raise MessageRejected('size', f'{field}: expected 1 point, got {len(msg.points)}')
    order = _order(msg.joint_names, names, field)
    point = msg.points[0]
    n = len(names)
    segment = (ns_from_stamp(msg.header.stamp),
               _finite(f'{field}.positions', point.positions, n)[order],
               _finite(f'{field}.velocities', point.velocities, n)[order],
               _finite(f'{field}.accelerations', point.accelerations, n)[order])
    _unused(f'{field}.effort', point.effort, n)
    return segment
