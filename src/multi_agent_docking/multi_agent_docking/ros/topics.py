"""The topic contract of the docking graph: each topic's name, type, QoS and publisher.

Chaser ``i``'s true state and the target's (``docking_plant``), what chaser ``receiver``
hears of chaser ``sender`` (``comm_link``) and chaser ``i``'s command (``docking_guidance_<i>``);
``/clock`` and ``episode/status`` are the episode graph's (:mod:`spacegnc_util.ros.topics`),
``/clock`` published here by ``docking_plant``.
"""

from __future__ import annotations

from dataclasses import replace

from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from spacegnc_util.ros import topics as episode_topics
from spacegnc_util.ros.qos import EPISODE_QOS
from spacegnc_util.ros.topics import Topic

CLOCK = replace(episode_topics.CLOCK, publisher='docking_plant')
STATUS = episode_topics.STATUS
TARGET = Topic('docking/target/odom', Odometry, EPISODE_QOS, 'docking_plant')


def _chaser(i: int) -> str:
    """The namespace of chaser ``i``'s topics."""
    return f'docking/chaser_{i}'


def chaser_state(i: int) -> Topic:
    """Chaser ``i``'s true planar state, at every sub-step."""
    return Topic(f'{_chaser(i)}/odom', Odometry, EPISODE_QOS, 'docking_plant')


def command(i: int) -> Topic:
    """Chaser ``i``'s force and torque, at every control step."""
    return Topic(f'{_chaser(i)}/command', WrenchStamped, EPISODE_QOS, f'docking_guidance_{i}')


def heard(receiver: int, sender: int) -> Topic:
    """What chaser ``receiver`` holds of chaser ``sender`` through its link, at control steps."""
    return Topic(f'{_chaser(receiver)}/heard/chaser_{sender}', Odometry, EPISODE_QOS,
                 'comm_link')
