"""The topic contract of the episode graph: every topic's name, message type, QoS and publisher.

Each topic is written once, here; nodes, the recorder, the tests and the benchmarks take its
name, type and QoS from its :class:`Topic`, and :func:`publisher` / :func:`subscription` make
the endpoint. Names are relative (resolved in the node's namespace, ``-r __ns:=...``) except
``/clock``, which is global as ROS's sim time wants it. The docking graph's own topics are in
``multi_agent_docking.ros.topics``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.qos import QoSProfile
from rclpy.subscription import Subscription
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Empty, String
from tf2_msgs.msg import TFMessage
from trajectory_msgs.msg import JointTrajectory
from visualization_msgs.msg import MarkerArray

from .qos import ALIVE_QOS, EPISODE_QOS, LATCHED_QOS

#: :attr:`Topic.publisher` of a topic every node of the graph publishes on.
EVERY_NODE = '*'


@dataclass(frozen=True)
class Topic:
    """One topic of the graph: ``name`` (relative, or global with a leading ``/``), message
    ``type``, ``qos`` (a profile of :mod:`.qos`) and the node that publishes it."""

    name: str
    type: type
    qos: QoSProfile
    publisher: str

    def resolved(self, namespace: str = '') -> str:
        """The full name in ``namespace`` (the root one by default), as a bag records it."""
        if self.name.startswith('/'):
            return self.name
        return f'{namespace.rstrip("/")}/{self.name}'


# --- the true states (plant_sim, target_sim) ------------------------------------------------
CLOCK = Topic('/clock', Clock, EPISODE_QOS, 'plant_sim')
JOINT_STATES = Topic('servicer/joint_states', JointState, EPISODE_QOS, 'plant_sim')
BASE_ODOM = Topic('servicer/base/odom', Odometry, EPISODE_QOS, 'plant_sim')
EE_POSE = Topic('servicer/ee/pose', PoseStamped, EPISODE_QOS, 'plant_sim')
#: A ball-jointed payload's joint state (paper 001): its pose in the ee frame (zero position,
#: the joint's quaternion) and its rate; only from a plant with a ball joint.
PAYLOAD_ODOM = Topic('servicer/payload/odom', Odometry, EPISODE_QOS, 'plant_sim')
SERVICER_MARKERS = Topic('servicer/markers', MarkerArray, EPISODE_QOS, 'plant_sim')
#: Each arm joint ok or locked (paper 002), every tick (:mod:`.joint_health`).
JOINT_HEALTH = Topic('servicer/joint_health', DiagnosticArray, EPISODE_QOS, 'plant_sim')
TARGET_ODOM = Topic('target/odom', Odometry, EPISODE_QOS, 'target_sim')
GRASP_POSE = Topic('target/grasp/pose', PoseStamped, EPISODE_QOS, 'target_sim')
TARGET_MARKERS = Topic('target/markers', MarkerArray, EPISODE_QOS, 'target_sim')

# --- what RViz2 and Foxglove show (state_publisher, as robot_state_publisher does) ------------
#: ``/tf`` and ``/tf_static`` are global, as tf2 listeners expect (one episode per domain: a
#: shared domain would mix the episodes' trees); ``robot_description`` is relative, as
#: ``robot_state_publisher`` publishes it.
TF = Topic('/tf', TFMessage, EPISODE_QOS, 'state_publisher')
TF_STATIC = Topic('/tf_static', TFMessage, LATCHED_QOS, 'state_publisher')
ROBOT_DESCRIPTION = Topic('robot_description', String, LATCHED_QOS, 'state_publisher')


# --- what navigation measures of them (nav_noise) -------------------------------------------
def measured(topic: Topic) -> Topic:
    """``nav/<name>``: nav_noise's measurement of a true-state topic, same type and QoS."""
    return Topic(f'nav/{topic.name}', topic.type, topic.qos, 'nav_noise')


NAV_JOINT_STATES = measured(JOINT_STATES)
NAV_BASE_ODOM = measured(BASE_ODOM)
NAV_TARGET_ODOM = measured(TARGET_ODOM)
NAV_GRASP_POSE = measured(GRASP_POSE)

# --- guidance, control, the episode ---------------------------------------------------------
SETPOINT = Topic('guidance/setpoint', JointTrajectory, EPISODE_QOS, 'guidance')
JOINT_EFFORT = Topic('control/joint_effort', JointState, EPISODE_QOS, 'ctc_controller')
BASE_WRENCH = Topic('control/base_wrench', WrenchStamped, EPISODE_QOS, 'ctc_controller')
#: Rejection counts of every node (:mod:`.rejections`), the monitor's errors and its verdict.
STATUS = Topic('episode/status', DiagnosticArray, EPISODE_QOS, EVERY_NODE)


def alive(node: str) -> Topic:
    """``episode/alive/<node>``: the node writes an empty message on it every second, and one to
    each subscriber as it is matched (``node_main.announce_alive``)."""
    return Topic(f'episode/alive/{node}', Empty, ALIVE_QOS, node)


#: Every topic of one episode but the ``alive`` ones, by name (``PAYLOAD_ODOM``: paper 001's).
EPISODE_TOPICS = {topic.name: topic for topic in (
    CLOCK, JOINT_STATES, BASE_ODOM, EE_POSE, SERVICER_MARKERS, JOINT_HEALTH, TARGET_ODOM,
    GRASP_POSE, TARGET_MARKERS, TF, TF_STATIC, ROBOT_DESCRIPTION, NAV_JOINT_STATES,
    NAV_BASE_ODOM, NAV_TARGET_ODOM, NAV_GRASP_POSE, SETPOINT, JOINT_EFFORT, BASE_WRENCH, STATUS,
    PAYLOAD_ODOM)}


def publisher(node: Node, topic: Topic, **kwargs: Any) -> Publisher:
    """``node``'s publisher of ``topic`` with its type and QoS (``kwargs``: rclpy's)."""
    return node.create_publisher(topic.type, topic.name, topic.qos, **kwargs)


def subscription(node: Node, topic: Topic, callback: Callable[[Any], None],
                 **kwargs: Any) -> Subscription:
    """``node``'s subscription to ``topic`` with its type and QoS (``kwargs``: rclpy's)."""
    return node.create_subscription(topic.type, topic.name, callback, topic.qos, **kwargs)
