"""Reading bags: ``info(bag)``, ``read_messages(bag)`` and ``repair(bag)``.

A bag is a rosbag2 directory with MCAP storage (or one ``.mcap`` file). The MCAP files are the
truth: ``metadata.yaml`` is only consulted for the order of the files, so a bag whose recorder
was killed (no footer, stale or missing metadata) reads from its MCAP alone.

A closed file (footer and summary written) is read through its summary and chunk indexes, and
every chunk's CRC is checked (``info`` too): a chunk damaged in the middle of a closed file makes
the bag not complete, its reason in :attr:`BagInfo.problem`, and the reader yields the intact
chunks around it. An unclosed one is scanned from the start, chunk by chunk, checking each
chunk's CRC, up to the first record that is cut off or corrupt: every complete chunk is read, and
the reason the scan stopped is reported. :func:`repair` (``spacegnc bag repair``) rewrites
either into a complete bag of what is intact.
"""

from __future__ import annotations

import heapq
import os
import re
import struct
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import IO, Any

import zstandard
from mcap.data_stream import ReadDataStream
from mcap.exceptions import EndOfFile, McapError
from mcap.opcode import Opcode
from mcap.reader import SeekingReader
from mcap.records import Channel, Chunk, ChunkIndex, Footer, Message, Schema, Statistics
from mcap.stream_reader import MAGIC_SIZE, StreamReader, breakup_chunk
from spacegnc_util.core.dataclass_io import parse_yaml

from . import metadata
from .summary import BagError, BagInfo, BagMessage, TopicInfo
from .writer import BagWriter

_MAGIC = b'\x89MCAP0\r\n'
_NO_FOOTER = 'no footer after the last complete record: never closed by its writer'
# What a cut-off or damaged MCAP raises while it is read: EndOfFile and friends (McapError),
# CRC mismatches and bad UTF-8 (ValueError), short reads in struct, and the decompressors'.
_DAMAGE = (McapError, ValueError, struct.error, EOFError, RuntimeError, zstandard.ZstdError)
# And for one chunk read through the index: a damaged size field asking for all of memory.
_CHUNK_DAMAGE = (*_DAMAGE, MemoryError, OverflowError)


def info(bag: str | Path) -> BagInfo:
    """Topics, types, counts and time span of ``bag`` (a rosbag2 directory or an ``.mcap``).

    :raises BagError: naming the path, if it is missing or not an MCAP bag.
    """
    path = Path(bag)
    scans = [_scan(file) for file in bag_files(path)]
    return _merge(path, scans)


def read_messages(bag: str | Path, topics: Iterable[str] | None = None) -> Iterator[BagMessage]:
    """Every message of ``bag`` (optionally only ``topics``), in log-time order.

    Closed files are merged by log time through their chunk indexes, skipping a damaged chunk
    (:func:`info` names it); an unclosed file is read chunk by chunk, each chunk in log-time
    order (a recorder writes in receive order, so this is the same order), up to its first
    damaged record. Files follow one another (rosbag2 splits are consecutive in time).

    :raises BagError: naming the file, if it is not an MCAP file.
    """
    wanted = None if topics is None else set(topics)
    for file in bag_files(Path(bag)):
        yield from _file_messages(file, wanted)


def bag_files(path: Path) -> list[Path]:
    """The MCAP files of ``path``: the file itself, or the directory's, in split order."""
    if path.is_file():
        return [path]
    if not path.is_dir():
        raise BagError(f'{path}: no such bag (neither a rosbag2 directory nor an .mcap file)')
    info_ = metadata.read(path)
    if info_ is not None:
        listed = [path / Path(str(name)).name for name in info_.get('relative_file_paths') or []]
        if info_.get('storage_identifier') not in (None, 'mcap'):
            raise BagError(f'{path}: storage {info_["storage_identifier"]!r} is not supported '
                           '(only mcap)')
        if listed and all(f.is_file() for f in listed):
            return listed
    files = sorted(path.glob('*.mcap'), key=_split_index)
    if not files:
        raise BagError(f'{path}: no .mcap file in this directory (not a rosbag2 MCAP bag)')
    return files


def repair(bag: str | Path) -> BagInfo:
    """Rewrite an incomplete bag (recorder killed, or a damaged chunk) into a complete one;
    return its summary (``spacegnc bag repair``).

    Every message of the intact chunks is copied, bytes untouched, with its topic's schema
    and QoS, into a new MCAP with summary and footer, and ``metadata.yaml`` is rebuilt, so
    that any reader (rosbags, ``ros2 bag``) opens it. The damaged file is kept beside it as
    ``<name>.orig``. A complete bag is left as it is.

    :raises BagError: for a bag of several files or one that cannot be read at all.
    """
    path = Path(bag)
    before = info(path)
    if before.complete:
        return before
    if not path.is_dir() or len(before.files) != 1:
        raise BagError(f'{path}: repair handles a rosbag2 directory of one MCAP file')
    (damaged,) = before.files
    work = path.parent / f'.{path.name}.repair'
    if work.exists():
        raise BagError(f'{work}: exists (an interrupted repair?); remove it and retry')
    writer = BagWriter(work, file_name=damaged.name)
    try:
        for topic in before.topics:
            writer.add_topic(topic.name, topic.type,
                             offered_qos_profiles=topic.offered_qos_profiles,
                             definition=topic.definition,
                             definition_encoding=topic.definition_encoding,
                             type_hash=topic.type_hash)
        for message in read_messages(damaged):
            writer.write(message.topic, message.data, message.log_time_ns)
        writer.close()
    except BaseException:
        writer.abort()
        raise
    os.replace(damaged, damaged.with_name(damaged.name + '.orig'))
    os.replace(work / damaged.name, damaged)
    os.replace(work / 'metadata.yaml', path / 'metadata.yaml')
    work.rmdir()
    return info(path)


# --- one file ------------------------------------------------------------------------------

@dataclass
class _Scan:
    """What one MCAP file holds."""

    file: Path
    complete: bool
    problem: str = ''
    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    counts: dict[int, int] = field(default_factory=dict)
    start_ns: int | None = None
    end_ns: int = 0

    def saw(self, message: Message) -> None:
        self.counts[message.channel_id] = self.counts.get(message.channel_id, 0) + 1
        if self.start_ns is None or message.log_time < self.start_ns:
            self.start_ns = message.log_time
        self.end_ns = max(self.end_ns, message.log_time)


def _scan(file: Path) -> _Scan:
    with _open(file) as stream:
        summary = _summary(file, stream)
        if summary is not None and summary.chunk_indexes:
            scan = _Scan(file, True, '', dict(summary.schemas), dict(summary.channels))
            damaged = []
            for index in sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset):
                try:
                    records = _indexed_chunk(stream, index)
                except _CHUNK_DAMAGE as exc:
                    damaged.append(f'the chunk at byte {index.chunk_start_offset} is damaged '
                                   f'({_reason(exc)})')
                    continue
                for record in records:
                    if isinstance(record, Message):
                        scan.saw(record)
            if damaged:
                scan.complete = False
                scan.problem = (f'{"; ".join(damaged[:3])}'
                                + (f' and {len(damaged) - 3} more' if len(damaged) > 3 else '')
                                + f' ({len(summary.chunk_indexes) - len(damaged)} of '
                                f'{len(summary.chunk_indexes)} chunks intact)')
            return scan
        if summary is not None and summary.statistics is not None:
            stats: Statistics = summary.statistics
            return _Scan(file, True, '', dict(summary.schemas), dict(summary.channels),
                         dict(stats.channel_message_counts),
                         stats.message_start_time if stats.message_count else None,
                         stats.message_end_time)
        scan = _Scan(file, complete=False)
        for record in _records(file, stream, scan):
            if isinstance(record, Message):
                scan.saw(record)
        return scan


def _file_messages(file: Path, wanted: set[str] | None) -> Iterator[BagMessage]:
    with _open(file) as stream:
        summary = _summary(file, stream)
        if summary is not None and summary.chunk_indexes:
            for message in _indexed_messages(stream, summary.chunk_indexes):
                channel = summary.channels.get(message.channel_id)
                if channel is None or (wanted is not None and channel.topic not in wanted):
                    continue
                schema = summary.schemas.get(channel.schema_id)
                yield BagMessage(channel.topic, schema.name if schema else '', message.log_time,
                                 message.data)
            return
        scan = _Scan(file, complete=False)
        for record in _records(file, stream, scan):
            if not isinstance(record, Message):
                continue
            channel = scan.channels[record.channel_id]
            if wanted is None or channel.topic in wanted:
                schema = scan.schemas.get(channel.schema_id)
                yield BagMessage(channel.topic, schema.name if schema else '', record.log_time,
                                 record.data)


def _indexed_chunk(stream: IO[bytes], index: ChunkIndex) -> list[Any]:
    """The records of the chunk ``index`` points at, its CRC checked; one of
    :data:`_CHUNK_DAMAGE` when the bytes there are not that chunk, intact."""
    stream.seek(index.chunk_start_offset)
    head = stream.read(9)
    if len(head) < 9:
        raise EndOfFile()
    opcode, length = head[0], struct.unpack('<Q', head[1:])[0]
    if opcode != Opcode.CHUNK or length != index.chunk_length - 9:
        raise ValueError(f'no chunk record of {index.chunk_length} bytes at its offset')
    chunk = Chunk.read(ReadDataStream(stream))
    if (chunk.uncompressed_size != index.uncompressed_size
            or len(chunk.data) != index.compressed_size):
        raise ValueError('its sizes differ from its index entry')
    return breakup_chunk(chunk, validate_crc=True)


def _indexed_messages(stream: IO[bytes], indexes: Iterable[ChunkIndex]) -> Iterator[Message]:
    """The messages of the intact chunks, in log-time order (ties: file order), as mcap's
    seeking reader merges them; a damaged chunk is skipped."""
    queue: list[tuple[int, int, int, int, Any]] = [
        (index.message_start_time, 0, index.chunk_start_offset, 0, index) for index in indexes]
    heapq.heapify(queue)
    while queue:
        _, kind, offset, _, item = heapq.heappop(queue)
        if kind == 1:
            yield item
            continue
        try:
            records = _indexed_chunk(stream, item)
        except _CHUNK_DAMAGE:
            continue
        for number, record in enumerate(records):
            if isinstance(record, Message):
                heapq.heappush(queue, (record.log_time, 1, offset, number, record))


def _open(file: Path) -> IO[bytes]:
    try:
        stream = file.open('rb')
    except OSError as exc:
        raise BagError(f'{file}: cannot open: {exc.strerror}') from None
    head = stream.read(MAGIC_SIZE)
    if head != _MAGIC:
        stream.close()
        what = 'an empty file' if not head else 'not an MCAP file (no MCAP magic at the start)'
        raise BagError(f'{file}: {what}')
    stream.seek(0)
    return stream


def _summary(file: Path, stream: IO[bytes]) -> Any:
    """The file's summary section, or ``None`` if it has none (or no footer: incomplete)."""
    try:
        return SeekingReader(stream, validate_crcs=True,
                             record_size_limit=file.stat().st_size).get_summary()
    except (*_DAMAGE, OSError):     # OSError: a file shorter than a footer
        return None
    finally:
        stream.seek(0)


def _records(file: Path, stream: IO[bytes], scan: _Scan) -> Iterator[Any]:
    """Records of ``file`` from the start, each chunk's in log-time order, registering
    schemas and channels in ``scan``; stops at the footer or at the first damaged record."""
    size = file.stat().st_size
    reader = StreamReader(stream, emit_chunks=True, validate_crcs=True, record_size_limit=size)
    records = reader.records
    first = True
    while True:
        offset = stream.tell()
        try:
            record = next(records)
            batch = _chunk_records(record) if isinstance(record, Chunk) else [record]
        except StopIteration:
            scan.problem = scan.problem or _NO_FOOTER
            return
        except _DAMAGE as exc:
            if first:
                raise BagError(f'{file}: not a readable MCAP file: {_reason(exc)}') from None
            if isinstance(exc, EndOfFile) and offset == size:
                scan.problem = _NO_FOOTER
            else:
                scan.problem = (f'the record at byte {offset} is cut off or damaged '
                                f'({_reason(exc)})')
            return
        first = False
        for item in batch:
            if isinstance(item, Schema):
                scan.schemas[item.id] = item
            elif isinstance(item, Channel):
                scan.channels[item.id] = item
            elif isinstance(item, Message) and item.channel_id not in scan.channels:
                scan.problem = f'message on unknown channel {item.channel_id}'
                return
            elif isinstance(item, Footer):
                scan.complete = True
                scan.problem = ''
                return
            yield item


def _chunk_records(chunk: Chunk) -> list[Any]:
    records = breakup_chunk(chunk, validate_crc=True)
    messages = sorted((r for r in records if isinstance(r, Message)), key=lambda m: m.log_time)
    return [r for r in records if not isinstance(r, Message)] + messages


def _merge(path: Path, scans: list[_Scan]) -> BagInfo:
    topics: dict[str, TopicInfo] = {}
    for scan in scans:
        for channel_id, channel in scan.channels.items():
            schema = scan.schemas.get(channel.schema_id)
            count = scan.counts.get(channel_id, 0)
            if channel.topic in topics:
                topics[channel.topic] = replace(topics[channel.topic],
                                                count=topics[channel.topic].count + count)
                continue
            topics[channel.topic] = TopicInfo(
                name=channel.topic,
                type=schema.name if schema else '',
                count=count,
                offered_qos_profiles=_qos(channel.metadata.get('offered_qos_profiles', '')),
                type_hash=channel.metadata.get('topic_type_hash', ''),
                definition=schema.data.decode(errors='replace') if schema else '',
                definition_encoding=schema.encoding if schema else '')
    starts = [s.start_ns for s in scans if s.start_ns is not None]
    problems = [f'{s.file.name}: {s.problem}' for s in scans if not s.complete]
    return BagInfo(path, tuple(s.file for s in scans), tuple(topics.values()),
                   min(starts, default=0), max((s.end_ns for s in scans), default=0),
                   complete=all(s.complete for s in scans), problem='; '.join(problems))


def _qos(text: str) -> tuple[dict[str, Any], ...]:
    try:
        profiles = parse_yaml(text, 'offered_qos_profiles') if text else []
    except ValueError:
        return ()
    return tuple(p for p in profiles if isinstance(p, dict)) if isinstance(profiles,
                                                                            list) else ()


def _reason(exc: BaseException) -> str:
    if isinstance(exc, (EndOfFile, struct.error, EOFError)):
        return 'truncated'
    return f'{type(exc).__name__}: {exc}' if str(exc) else type(exc).__name__


def _split_index(file: Path) -> tuple[int, str]:
    match = re.search(r'_(\d+)\.mcap$', file.name)
    return (int(match[1]) if match else 0, file.name)
