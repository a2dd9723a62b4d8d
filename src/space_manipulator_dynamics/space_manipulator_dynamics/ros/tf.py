"""Frame transforms (:mod:`..core.frames`) -> ``tf2_msgs/TFMessage``, as tf2 broadcasters
write them."""

from __future__ import annotations

from collections.abc import Iterable

from geometry_msgs.msg import TransformStamped
from spacegnc_util.ros.conversions import stamp_from_ns
from tf2_msgs.msg import TFMessage

from ..core.frames import FrameTransform


def tf_message(ns: int, transforms: Iterable[FrameTransform]) -> TFMessage:
    """One ``TFMessage`` of ``transforms``, every one stamped ``ns`` (sim time)."""
    stamp = stamp_from_ns(ns)
    out = []
    for transform in transforms:
        msg = TransformStamped()
        msg.header.stamp = stamp
        msg.header.frame_id = transform.parent
        msg.child_frame_id = transform.child
        t, r = msg.transform.translation, msg.transform.rotation
        t.x, t.y, t.z = transform.translation.tolist()
        r.x, r.y, r.z, r.w = transform.quaternion.tolist()
        out.append(msg)
    return TFMessage(transforms=out)
