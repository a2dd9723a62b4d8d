"""``metadata.yaml`` of a rosbag2 directory, in the version ROS 2 Jazzy's rosbag2 writes (9).

Version 9 stores each topic's ``offered_qos_profiles`` as a YAML list with lowercase policy
names (versions up to 8 stored a YAML string with enum numbers). ``ros2 bag`` uses the file to
find the storage files and to show ``ros2 bag info`` without opening them; rosbags requires it.

The layout is rosbags' (``rosbags.rosbag2.metadata.Metadata``, the mapping its writer dumps),
but rosbags builds that mapping inline in ``Writer.close``, once, from its own connections: it
has no function to call. Ours is rewritten after every chunk that reaches the disk, so that
after a SIGKILL it counts what the complete chunks hold (see :mod:`.writer`).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml
from spacegnc_util.core.dataclass_io import read_yaml

from .summary import BagInfo

if TYPE_CHECKING:
    from rosbags.rosbag2.metadata import Metadata

VERSION = 9
ROS_DISTRO = 'jazzy'


def bagfile_information(info: BagInfo) -> Metadata:
    """The ``rosbag2_bagfile_information`` mapping of ``info``."""
    start = info.start_ns if info.message_count else 0
    duration = info.duration_ns
    names = [f.name for f in info.files]
    return {
        'version': VERSION,
        'storage_identifier': 'mcap',
        'duration': {'nanoseconds': duration},
        'starting_time': {'nanoseconds_since_epoch': start},
        'message_count': info.message_count,
        'topics_with_message_count': [
            {
                'topic_metadata': {
                    'name': topic.name,
                    'type': topic.type,
                    'serialization_format': 'cdr',
                    'offered_qos_profiles': [dict(p) for p in topic.offered_qos_profiles],
                    'type_description_hash': topic.type_hash,
                },
                'message_count': topic.count,
            }
            for topic in info.topics
        ],
        # MCAP compresses chunk by chunk inside the file: to rosbag2 that is no compression.
        'compression_format': '',
        'compression_mode': '',
        'relative_file_paths': names,
        'files': [
            {
                'path': name,
                'starting_time': {'nanoseconds_since_epoch': start},
                'duration': {'nanoseconds': duration},
                'message_count': info.message_count,
            }
            for name in names
        ],
        'custom_data': None,
        'ros_distro': ROS_DISTRO,
    }


class _Dumper(yaml.SafeDumper):
    """Block-style YAML without anchors (the QoS dicts of a topic are often the same)."""

    def ignore_aliases(self, data: Any) -> bool:
        return True


def to_yaml(data: Any) -> str:
    """``data`` as block-style YAML, keys in insertion order."""
    return yaml.dump(data, Dumper=_Dumper, sort_keys=False, default_flow_style=False)


def dump(info: BagInfo) -> str:
    """``metadata.yaml`` text for ``info``."""
    return to_yaml({'rosbag2_bagfile_information': bagfile_information(info)})


def write(directory: Path, info: BagInfo) -> None:
    """Write ``directory/metadata.yaml`` atomically: a reader, or a SIGKILL, never sees half."""
    target = directory / 'metadata.yaml'
    tmp = target.with_name('.metadata.yaml.tmp')
    try:
        tmp.write_text(dump(info), encoding='utf-8')
    except OSError:                 # a full disk: the last whole metadata.yaml stays
        tmp.unlink(missing_ok=True)
        raise
    os.replace(tmp, target)


def read(directory: Path) -> dict[str, Any] | None:
    """``rosbag2_bagfile_information`` of ``directory/metadata.yaml``; ``None`` if there is no
    readable one (the bag's MCAP files are the truth; the metadata is a convenience)."""
    try:       # bounded: deep nesting and alias bombs refused, like every YAML file read
        data = read_yaml(directory / 'metadata.yaml', 'metadata.yaml')
    except ValueError:
        return None
    if not isinstance(data, dict) or not isinstance(
            data.get('rosbag2_bagfile_information'), dict):
        return None
    return data['rosbag2_bagfile_information']
