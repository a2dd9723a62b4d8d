"""Subscriptions that look at a message's stamp before paying for its deserialisation.

Guidance needs one servicer state in 30, the monitor one in 10, of topics published every tick:
deserialising all of them is most of their CPU in a lockstep episode. The stamp is the first
field of every ``std_msgs/Header``-led message, so it is read straight from the CDR bytes.
"""

from __future__ import annotations

import struct
from collections.abc import Callable
from typing import Any

from rclpy.node import Node
from rclpy.serialization import deserialize_message

from .conversions import EPOCH_NS, NS
from .topics import Topic

_LITTLE, _BIG = struct.Struct('<iI'), struct.Struct('>iI')


def stamp_ns_from_cdr(data: bytes) -> int:
    """``header.stamp`` of a serialised Header-led message, in ns of episode time as
    :func:`~spacegnc_util.ros.conversions.ns_from_stamp` gives it (the stamp follows the 4-byte
    CDR encapsulation; byte 1 tells the endianness)."""
    sec, nanosec = (_LITTLE if data[1] & 1 else _BIG).unpack_from(data, 4)
    return sec * NS + nanosec - EPOCH_NS


def subscribe_by_stamp(node: Node, topic: Topic, wanted: Callable[[int], bool],
                       callback: Callable[[Any, int], None]) -> None:
    """Call ``callback(msg, stamp_ns)`` for the messages of ``topic`` whose stamp is
    ``wanted``."""
    msg_type = topic.type

    def on_raw(data: bytes) -> None:
        ns = stamp_ns_from_cdr(data)
        if wanted(ns):
            callback(deserialize_message(data, msg_type), ns)

    node.create_subscription(msg_type, topic.name, on_raw, topic.qos, raw=True)
