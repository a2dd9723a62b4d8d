"""QoS of the episode graph.

Lockstep never drops: reliable, keep-last 1000, transient-local so a node that joins late (DDS
discovery takes a few hundred ms between processes) still gets what was already published. A
listener off the critical path (monitor, recorder) may lag: the plant never runs more than 0.5 s
(50 ticks) ahead of the monitor, and 1000 messages a topic are 10 s of slack for the recorder.
"""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

EPISODE_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL,
                         history=HistoryPolicy.KEEP_LAST, depth=1000)

#: Of what is published once and holds until replaced: ``robot_description`` and
#: ``/tf_static``, with the QoS ``robot_state_publisher`` and tf2's static broadcaster give them
#: (reliable, transient local, keep-last 1), so RViz2 and a late recorder get the latest.
LATCHED_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL,
                         history=HistoryPolicy.KEEP_LAST, depth=1)

#: How often each node writes ``episode/alive/<node>`` (wall seconds): the monitor names a node
#: lost when its messages stop (its ``alive_timeout``).
ALIVE_PERIOD = 1.0

#: Of ``episode/alive/<node>``: the latest message is all that matters.
ALIVE_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                       depth=1)
