"""Bag I/O of spacegnc: the one place that reads and writes bags (``mcap``, ``rosbags``).

A bag is a rosbag2 directory with MCAP storage, as ``ros2 bag record -s mcap`` writes it:
``metadata.yaml`` (rosbag2 version 9) and ``<name>_0.mcap`` (``ros2`` profile, CDR messages,
``ros2msg`` schemas), so ``ros2 bag``, Foxglove and rosbags read it.

- :class:`BagWriter`: add topics, write CDR bytes untouched; chunked, compressed, and crash-safe
  chunk by chunk (after a SIGKILL every complete chunk is readable).
- :func:`info`, :func:`read_messages`: a bag's topics, counts and span; its messages in log-time
  order as ``(topic, type, log_time_ns, data)``. Both work on a bag whose writer was killed.
- :func:`repair`: rewrite such a bag into a complete one (summary, footer, fresh metadata).

The recorder and replay nodes (:mod:`episode_bags.recorder_node`, :mod:`episode_bags.replay_node`)
and ``spacegnc bag info|play`` are built on these; nothing else imports a bag library.
"""

from .reader import bag_files, info, read_messages, repair
from .summary import BagError, BagInfo, BagMessage, TopicInfo
from .writer import BagWriter

__all__ = ['BagError', 'BagInfo', 'BagMessage', 'BagWriter', 'TopicInfo', 'bag_files', 'info',
           'read_messages', 'repair']
