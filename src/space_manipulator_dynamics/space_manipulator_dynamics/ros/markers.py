"""Scene shapes -> ``visualization_msgs/MarkerArray`` (what Foxglove draws from a bag)."""

from __future__ import annotations

from collections.abc import Sequence

from spacegnc_util.ros.conversions import pose_msg, stamp_from_ns
from visualization_msgs.msg import Marker, MarkerArray

from ..core.visuals import Shape

_KINDS = {'box': Marker.CUBE, 'cylinder': Marker.CYLINDER}


def marker_array(ns: int, frame_id: str, namespace: str, shapes: Sequence[Shape],
                 rgba: tuple[float, float, float, float]) -> MarkerArray:
    """One marker per shape, ids stable across calls so viewers update them in place."""
    stamp = stamp_from_ns(ns)
    markers = []
    for marker_id, shape in enumerate(shapes):
        marker = Marker()
        marker.header.stamp = stamp
        marker.header.frame_id = frame_id
        marker.ns = namespace
        marker.id = marker_id
        marker.type = _KINDS[shape.kind]
        marker.action = Marker.ADD
        marker.pose = pose_msg(shape.placement)
        marker.scale.x, marker.scale.y, marker.scale.z = shape.size
        marker.color.r, marker.color.g, marker.color.b, marker.color.a = rgba
        marker.frame_locked = False
        markers.append(marker)
    return MarkerArray(markers=markers)
