"""rclpy side of the bag nodes: QoS <-> rosbag2 metadata dicts, message classes by type name.

Imported by the recorder and replay nodes only (the rest of :mod:`episode_bags` has no
rclpy import, so ``spacegnc bag info`` starts fast and needs no ROS environment).
"""

from __future__ import annotations

import importlib
from collections.abc import Sequence
from typing import Any

from rclpy.duration import Duration
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    QoSProfile,
    ReliabilityPolicy,
)
from rclpy.topic_endpoint_info import TopicEndpointInfo

#: History depth of the recorder's subscriptions and the replay's publishers: deep enough that
#: a burst (a lockstep episode publishes as fast as the nodes run) is queued, not dropped.
DEPTH = 1000


def qos_to_dict(qos: QoSProfile) -> dict[str, Any]:
    """``qos`` as rosbag2 metadata version 9 writes an offered QoS profile.

    Durations are ``{sec, nsec}``; rclpy's infinite (2**63 - 1 ns) becomes
    ``{sec: 9223372036, nsec: 854775807}``, as in bags of ``ros2 bag record``.
    """
    return {
        'history': qos.history.name.lower(),
        'depth': int(qos.depth),
        'reliability': qos.reliability.name.lower(),
        'durability': qos.durability.name.lower(),
        'deadline': _time(qos.deadline),
        'lifespan': _time(qos.lifespan),
        'liveliness': qos.liveliness.name.lower(),
        'liveliness_lease_duration': _time(qos.liveliness_lease_duration),
        'avoid_ros_namespace_conventions': bool(qos.avoid_ros_namespace_conventions),
    }


def recording_qos(publishers: Sequence[TopicEndpointInfo]) -> QoSProfile:
    """The subscription QoS that hears every one of ``publishers`` (rosbag2's adaptation).

    Reliable if they all offer reliable (a reliable subscription does not match a best-effort
    publisher), else best effort; transient local if they all are (so a late recorder still
    gets what they keep), else volatile; keep last :data:`DEPTH`.
    """
    offers = [p.qos_profile for p in publishers]
    reliable = bool(offers) and all(q.reliability == ReliabilityPolicy.RELIABLE for q in offers)
    latched = bool(offers) and all(
        q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in offers)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=DEPTH,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


def replay_qos(offered: Sequence[dict[str, Any]]) -> QoSProfile:
    """The publisher QoS for a recorded topic: reliable (it matches reliable and best-effort
    subscribers alike), transient local if every recorded publisher was, keep last
    :data:`DEPTH`."""
    latched = bool(offered) and all(p.get('durability') == 'transient_local' for p in offered)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=DEPTH, reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
        liveliness=LivelinessPolicy.AUTOMATIC)


def message_class(type_name: str) -> type:
    """The Python message class of ``pkg/msg/Type``.

    :raises ValueError: naming the type, if it is not a message type or is not installed.
    """
    parts = type_name.split('/')
    if len(parts) != 3 or parts[1] != 'msg':
        raise ValueError(f'{type_name!r} is not a message type (pkg/msg/Type)')
    try:
        return getattr(importlib.import_module(f'{parts[0]}.msg'), parts[2])
    except (ImportError, AttributeError):
        raise ValueError(f'message type {type_name} is not installed') from None


def _time(duration: Duration) -> dict[str, int]:
    sec, nsec = divmod(int(duration.nanoseconds), 1_000_000_000)
    return {'sec': sec, 'nsec': nsec}
