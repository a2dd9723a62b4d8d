"""What a bag holds: its topics, counts and time span, and one message as the reader yields it."""

from __future__ import annotations

from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, NamedTuple


class BagError(ValueError):
    """A bag that cannot be read or written; the message names the path and the reason.

    A ``ValueError``, so that the ``spacegnc`` command reports it as bad input (exit 2).
    """


class BagMessage(NamedTuple):
    """One recorded message: topic, type (``pkg/msg/Type``), log time (ns) and its CDR bytes."""

    topic: str
    type: str
    log_time_ns: int
    data: bytes


@dataclass(frozen=True)
class TopicInfo:
    """One recorded topic.

    :param offered_qos_profiles: the publishers' QoS when recording started, as rosbag2 metadata
        version 9 writes them (dicts with lowercase policy names).
    :param definition: the schema, ``ros2msg`` text with its dependencies (``''`` if none).
    """

    name: str
    type: str
    count: int
    offered_qos_profiles: tuple[dict[str, Any], ...] = ()
    type_hash: str = ''
    definition: str = field(default='', repr=False)
    definition_encoding: str = 'ros2msg'


@dataclass(frozen=True)
class BagInfo:
    """Summary of a bag.

    :param complete: every file was closed by its writer (footer and summary present) and every
        chunk is intact (its CRC checks); ``False`` after the recorder was killed or with a
        damaged chunk, in which case counts and times cover the intact chunks, which is what the
        reader can still read (and what ``spacegnc bag repair`` keeps).
    :param problem: why an incomplete file stops where it does, or which of its chunks are
        damaged (``''`` when complete).
    """

    path: Path
    files: tuple[Path, ...]
    topics: tuple[TopicInfo, ...]
    start_ns: int
    end_ns: int
    complete: bool
    problem: str = ''

    @property
    def message_count(self) -> int:
        return sum(topic.count for topic in self.topics)

    @property
    def duration_ns(self) -> int:
        """Log time of the last message minus that of the first (0 without messages)."""
        return self.end_ns - self.start_ns if self.message_count else 0

    def topic(self, name: str) -> TopicInfo:
        """The topic called ``name``; ``KeyError`` if the bag has none."""
        for topic in self.topics:
            if topic.name == name:
                return topic
        raise KeyError(name)

    def describe(self) -> str:
        """Human-readable summary, like ``ros2 bag info``."""
        state = 'complete' if self.complete else (
            f'INCOMPLETE ({self.problem}); counts and times are those of the intact chunks '
            '(spacegnc bag repair keeps them in a complete bag)')
        size = sum(f.stat().st_size for f in self.files if f.is_file())
        lines = [
            f'Bag:         {self.path}',
            f'State:       {state}',
            f'Files:       {", ".join(f.name for f in self.files)} ({_size(size)})',
            f'Duration:    {self.duration_ns / 1e9:.3f} s',
        ]
        if self.message_count:
            lines += [f'Start:       {_stamp(self.start_ns)}',
                      f'End:         {_stamp(self.end_ns)}']
        lines.append(f'Messages:    {self.message_count}')
        lines.append(f'Topics:      {len(self.topics)}')
        width = max((len(t.name) for t in self.topics), default=0)
        type_width = max((len(t.type) for t in self.topics), default=0)
        for topic in sorted(self.topics, key=lambda t: t.name):
            lines.append(f'  {topic.name:<{width}}  {topic.type:<{type_width}}  '
                         f'{topic.count:>8} msgs')
        return '\n'.join(lines)


def _stamp(ns: int) -> str:
    # Bag times are whatever clock the recorder ran on: wall time since 1970, or simulated time.
    seconds = ns / 1e9
    if seconds > 1e8:
        return f'{datetime.fromtimestamp(seconds, UTC):%Y-%m-%d %H:%M:%S.%f} UTC ({seconds:.3f} s)'
    return f'{seconds:.3f} s'


def _size(size: int) -> str:
    for unit in ('B', 'KiB', 'MiB'):
        if size < 1024:
            return f'{size:.0f} {unit}' if unit == 'B' else f'{size:.1f} {unit}'
        size /= 1024
    return f'{size:.1f} GiB'
