"""Step 0 of an episode waits for its recorder.

A recorder finds topics by polling the graph, and while the nodes start (each importing torch
and Pinocchio on two cores) its polls can come seconds late. A topic it joins mid-episode it
gets the transient-local history of, but that history comes over DDS's repair path: once a
tick's efforts stalled 2 s behind it, and once the history of a topic had not all arrived when
the episode ended. So the plant starts only when the recorder listens to every topic it will
record.
"""

from __future__ import annotations

from rclpy.node import Node

#: Topics a recorder never records (its ``exclude`` default).
NOT_RECORDED = frozenset({'/rosout', '/parameter_events'})


def recorder_listens(node: Node, recorder: str) -> bool:
    """Whether node ``recorder`` subscribes to every visible topic someone else publishes on
    (``True`` when ``recorder`` is ``''``: nothing to wait for)."""
    if not recorder:
        return True
    for topic, _ in node.get_topic_names_and_types():
        if topic in NOT_RECORDED or any(part.startswith('_') for part in topic.split('/')):
            continue
        if not any(p.node_name != recorder for p in node.get_publishers_info_by_topic(topic)):
            continue
        if not any(s.node_name == recorder for s in node.get_subscriptions_info_by_topic(topic)):
            return False
    return True
