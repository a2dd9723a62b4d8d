"""BagWriter: a rosbag2 directory (``metadata.yaml`` + ``<name>_0.mcap``) written with ``mcap``.

The MCAP file follows the ``ros2`` profile as rosbag2's MCAP storage writes it: ``cdr`` channels,
one ``ros2msg`` schema per type (the complete definition, from rosbags: :mod:`.msgdefs`),
each channel's ``offered_qos_profiles`` (YAML) and ``topic_type_hash`` in its metadata, and at
close a ``rosbag2`` metadata record holding the serialised bag metadata. Messages are the CDR
bytes as received, written untouched.

Crash safety: messages are grouped in chunks (compressed with zstd or lz4); each complete chunk
and its message indexes go to the operating system in one unbuffered write as soon as the chunk
is full, and ``metadata.yaml`` is rewritten (atomically) to count them. After a SIGKILL, every
complete chunk can still be read (see :mod:`.reader`), and ``metadata.yaml`` counts at most what
they hold. Only the chunk in progress is lost: at most ``chunk_size`` bytes of messages.

A write that fails (the disk full, a file size limit) stops the bag for good: the MCAP is cut
back to its last complete chunk, closed without a footer, and the :class:`BagError` raised says
how many messages are safe in it; ``metadata.yaml`` counts them (or, if it could not be
rewritten either, what an earlier chunk held). Every complete chunk stays readable, and
``spacegnc bag repair`` makes it a closed bag where there is room.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from dataclasses import dataclass, replace
from importlib.metadata import version
from pathlib import Path
from types import TracebackType
from typing import Any, NoReturn

from mcap.writer import CompressionType
from mcap.writer import Writer as McapWriter

from . import metadata, msgdefs
from .summary import BagError, BagInfo, TopicInfo

COMPRESSIONS = {'zstd': CompressionType.ZSTD, 'lz4': CompressionType.LZ4,
                'none': CompressionType.NONE}
DEFAULT_CHUNK_SIZE = 1 << 20
LIBRARY = f'spacegnc episode_bags (mcap-python {version("mcap")})'


class _UnbufferedFile:
    """The stream the MCAP writer writes to: straight to the OS, counting the bytes.

    Not a ``RawIOBase``, so that ``mcap.writer.Writer`` does not wrap it in a buffer: the MCAP
    writer keeps the chunk in progress in memory and writes a finished chunk and its indexes in
    a few calls, which then reach the kernel at once (and survive the process being killed).
    """

    def __init__(self, path: Path) -> None:
        self._file = io.FileIO(path, 'xb')
        self.position = 0

    def truncate(self, size: int) -> None:
        """Cut the file to ``size`` bytes (the end of its last complete chunk)."""
        self._file.truncate(size)
        self.position = size

    def write(self, data: bytes | bytearray | memoryview) -> int:
        view = memoryview(data)
        while view:
            written = self._file.write(view)
            view = view[written:]
        self.position += len(data)
        return len(data)

    def tell(self) -> int:
        return self.position

    def flush(self) -> None:
        pass

    def close(self) -> None:
        self._file.close()


@dataclass
class _Topic:
    name: str
    type: str
    channel_id: int
    offered_qos_profiles: tuple[dict[str, Any], ...]
    type_hash: str
    definition: str
    definition_encoding: str
    count: int = 0                    # written
    committed: int = 0                # in complete chunks, on disk


class BagWriter:
    """Writes one rosbag2 directory with MCAP storage.

    :param path: the bag directory; created, and it must not exist or be empty.
    :param chunk_size: uncompressed bytes of messages per chunk (what a crash may lose).
    :param compression: ``zstd``, ``lz4`` or ``none``, per chunk.
    :param file_name: the MCAP file's name (default ``<directory name>_0.mcap``, as rosbag2).
    :raises BagError: for an existing non-empty directory or a bad option.
    """

    def __init__(self, path: str | Path, *, chunk_size: int = DEFAULT_CHUNK_SIZE,
                 compression: str = 'zstd', file_name: str | None = None) -> None:
        self.path = Path(path)
        if compression not in COMPRESSIONS:
            raise BagError(f'compression: must be one of {", ".join(COMPRESSIONS)}, '
                           f'got {compression!r}')
        if chunk_size < 1:
            raise BagError(f'chunk_size: must be >= 1 byte, got {chunk_size}')
        if self.path.exists() and (not self.path.is_dir() or any(self.path.iterdir())):
            raise BagError(f'{self.path}: already exists and is not an empty directory '
                           '(a bag is never overwritten)')
        try:
            self.path.mkdir(parents=True, exist_ok=True)
            self.file = self.path / (file_name or f'{self.path.name}_0.mcap')
            self._stream = _UnbufferedFile(self.file)
        except OSError as exc:
            raise BagError(f'{self.path}: cannot create the bag: {exc.strerror}') from None
        self.failed = ''                  # why writing stopped ('' while it goes on)
        self._mcap = McapWriter(self._stream, chunk_size=chunk_size,
                                compression=COMPRESSIONS[compression])
        self._mcap.start(profile='ros2', library=LIBRARY)
        self._on_disk = self._stream.position
        self._topics: dict[str, _Topic] = {}
        self._schemas: dict[tuple[str, str, str], int] = {}
        self._start_ns: int | None = None
        self._end_ns = 0
        self._committed_span: tuple[int | None, int] = (None, 0)
        self._closed = False
        self._write_metadata(committed=True)

    # --- writing ---------------------------------------------------------------------------

    def add_topic(self, topic: str, type_name: str, *,
                  offered_qos_profiles: Sequence[dict[str, Any]] = (),
                  definition: str | None = None, definition_encoding: str = 'ros2msg',
                  type_hash: str | None = None) -> None:
        """Register ``topic`` of ``type_name`` (``pkg/msg/Type``) before writing to it.

        :param offered_qos_profiles: the publishers' QoS (rosbag2 v9 dicts, see :mod:`.ros`).
        :param definition: the schema text; default: rosbags' (:mod:`.msgdefs`; a type defined
            nowhere gets no schema: readers then need the type from elsewhere).
        :param type_hash: the RIHS01 hash; default: rosbags'.
        :raises BagError: if ``topic`` is already registered.
        """
        self._check_open()
        if topic in self._topics:
            raise BagError(f'{self.path}: topic {topic} is already in the bag '
                           f'(as {self._topics[topic].type})')
        if definition is None:
            try:
                definition, definition_encoding = msgdefs.message_definition(type_name), 'ros2msg'
            except msgdefs.DefinitionNotFoundError:
                definition, definition_encoding = '', ''
        if type_hash is None:
            type_hash = msgdefs.type_hash(type_name)
        profiles = tuple(dict(p) for p in offered_qos_profiles)
        schema_key = (type_name, definition_encoding, definition)
        schema_id = self._schemas.get(schema_key)
        if schema_id is None:
            schema_id = 0 if not definition_encoding else self._mcap.register_schema(
                type_name, definition_encoding, definition.encode())
            self._schemas[schema_key] = schema_id
        channel_metadata = {
            'offered_qos_profiles': metadata.to_yaml(list(profiles)).strip() if profiles else '',
            'topic_type_hash': type_hash,
        }
        try:
            channel_id = self._mcap.register_channel(topic, 'cdr', schema_id, channel_metadata)
        except OSError as exc:
            self._fail(exc)
        self._topics[topic] = _Topic(topic, type_name, channel_id, profiles, type_hash,
                                     definition, definition_encoding)
        self._after_write()
        self._write_metadata(committed=True)

    def write(self, topic: str, data: bytes, log_time_ns: int,
              publish_time_ns: int | None = None) -> None:
        """Append one message: ``data`` are its CDR bytes, written as they are.

        :param log_time_ns: when it was received (the recorder's clock), ns.
        :param publish_time_ns: when it was sent, ns (default: ``log_time_ns``).
        """
        self._check_open()
        try:
            entry = self._topics[topic]
        except KeyError:
            raise BagError(f'{self.path}: topic {topic} was not added') from None
        try:
            self._mcap.add_message(entry.channel_id, log_time_ns, data,
                                   log_time_ns if publish_time_ns is None else publish_time_ns)
        except OSError as exc:
            self._fail(exc)
        entry.count += 1
        if self._start_ns is None or log_time_ns < self._start_ns:
            self._start_ns = log_time_ns
        self._end_ns = max(self._end_ns, log_time_ns)
        if self._stream.position != self._on_disk:
            self._after_write()

    def flush(self) -> None:
        """End the chunk in progress now (it is then on disk and counted in metadata.yaml)."""
        self._check_open()
        try:
            self._mcap.flush()
        except OSError as exc:
            self._fail(exc)
        self._after_write()

    def close(self) -> BagInfo:
        """Write the last chunk, the summary and footer, and the final ``metadata.yaml``.

        Idempotent: a second call returns the same summary (a failed bag's, complete chunks
        only).
        """
        if self._closed:
            return self._final
        try:
            self._mcap.flush()
            self._after_write()
            info = self.info()
            self._mcap.add_metadata('rosbag2', {
                'serialized_metadata': metadata.to_yaml(metadata.bagfile_information(info)),
                'ROS_DISTRO': metadata.ROS_DISTRO})
            self._mcap.finish()
        except OSError as exc:
            self._fail(exc)
        self._stream.close()
        self._closed = True
        self._final = replace(info, complete=True)
        try:
            metadata.write(self.path, self._final)
        except OSError as exc:
            raise BagError(f'{self.path}: closed, but metadata.yaml could not be rewritten '
                           f'({exc.strerror or exc}); the MCAP file is complete') from None
        return self._final

    def abort(self) -> None:
        """Close the file without a footer (what a crash leaves): complete chunks stay readable."""
        if not self._closed:
            self._stream.close()
            self._closed = True
            self._final = self.info()

    # --- state -----------------------------------------------------------------------------

    @property
    def counts(self) -> dict[str, int]:
        """Messages written per topic."""
        return {name: topic.count for name, topic in self._topics.items()}

    def info(self) -> BagInfo:
        """Summary of what was written so far (``complete`` once closed)."""
        return self._summary(committed=False)

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 traceback: TracebackType | None) -> None:
        self.close()

    # --- internals -------------------------------------------------------------------------

    def _check_open(self) -> None:
        if self._closed:
            raise BagError(self.failed or f'{self.path}: the bag is closed')

    def _fail(self, exc: OSError) -> NoReturn:
        """A write failed: cut the file back to its last complete chunk, close it, keep
        ``metadata.yaml`` counting what is safe, and raise the one error that says so."""
        if not self.failed:
            self._closed = True
            try:
                self._stream.truncate(self._on_disk)
            except OSError:
                pass
            self._stream.close()
            self._final = self._summary(committed=True)
            try:
                metadata.write(self.path, self._final)
            except OSError:
                pass
            self.failed = (f'{self.path}: cannot write ({exc.strerror or exc}): recording '
                           f'stopped; the {self._final.message_count} messages of its complete '
                           'chunks are on disk and readable')
        raise BagError(self.failed) from None

    def _after_write(self) -> None:
        """A chunk reached the disk: what was written so far is now safe; say so on disk."""
        if self._stream.position == self._on_disk:
            return
        self._on_disk = self._stream.position
        for topic in self._topics.values():
            topic.committed = topic.count
        self._committed_span = (self._start_ns, self._end_ns)
        self._write_metadata(committed=True)

    def _summary(self, committed: bool) -> BagInfo:
        if committed:
            start, end = self._committed_span
        else:
            start, end = self._start_ns, self._end_ns
        topics = tuple(
            TopicInfo(t.name, t.type, t.committed if committed else t.count,
                      t.offered_qos_profiles, t.type_hash, t.definition, t.definition_encoding)
            for t in self._topics.values())
        return BagInfo(self.path, (self.file,), topics, start or 0, end,
                       complete=self._closed)

    def _write_metadata(self, committed: bool) -> None:
        try:
            metadata.write(self.path, self._summary(committed))
        except OSError as exc:
            if self._topics:          # recording: a full disk stops the bag, as for a chunk
                self._fail(exc)
            raise BagError(f'{self.path}: cannot write metadata.yaml: {exc.strerror}') from None
