"""Writing a rosbag2 bag (MCAP storage) without rosbag2: :class:`BagWriter`."""

from __future__ import annotations

from array import array
import contextlib
import copy
import dataclasses
import operator
import os
from pathlib import Path
import re
import struct
import sys
import tempfile
import zlib

from mcap.data_stream import RecordBuilder
from mcap.opcode import Opcode
from mcap.records import (Channel, Chunk, ChunkIndex, DataEnd, Footer, Header, Metadata,
                          MetadataIndex, Schema, Statistics, SummaryOffset)
from mcap.writer import LIBRARY_IDENTIFIER

from damper_control.bag.format import (DEFAULT_CHUNK_SIZE, dump_yaml, MCAP_MAGIC,
                                       METADATA_FILE, METADATA_VERSION, qos_profiles,
                                       ROS_DISTRO)
from damper_control.bag.msgdefs import (_split_type, message_definition,
                                        type_description_hash)
from damper_control.core.fileio import atomic_write_text

_TOPIC_NAME = re.compile(r'^/[A-Za-z0-9_~{}/]*$')
_U64_LIMIT = 1 << 64
_MSG_RECORD = struct.Struct('<BQHIQQ')  # opcode, length, channel, sequence, log, publish
_INDEX_HEAD = struct.Struct('<BQHI')  # opcode, length, channel, entries' byte length
_FOOTER_HEAD = struct.Struct('<BQQQ')


# ----------------------------------------------------------------------------- writing

class _McapWriter:
    """A lean chunked MCAP writer (uncompressed chunks with CRC, message indexes, summary).

    Records other than messages are serialized by the ``mcap`` package's record classes;
    message records are packed here, with one ``struct`` call each, which is what makes
    150 000 messages take a fraction of a second. Schema and channel records go to the data
    section at once (not into a chunk), so a stream reader of a cut file knows them.
    """

    def __init__(self, f, chunk_size: int, library: str):
        if sys.byteorder != 'little':  # message index arrays are dumped as native uint64
            raise RuntimeError('BagWriter needs a little-endian machine')
        self._f = f
        self._chunk_size = chunk_size
        self._schemas: list[Schema] = []
        self._channels: list[Channel] = []
        self._channel_counts: dict[int, int] = {}
        self._chunk_indexes: list[ChunkIndex] = []
        self._metadata_indexes: list[MetadataIndex] = []
        self._message_count = 0
        self._t_min: int | None = None
        self._t_max = 0
        self._new_chunk()
        f.write(MCAP_MAGIC)
        self._write_record(Header(profile='ros2', library=library))

    def _new_chunk(self):
        self._buf = bytearray()
        self._index: dict[int, array] = {}
        self._chunk_t0: int | None = None
        self._chunk_t1 = 0

    def _write_record(self, record) -> tuple[int, int]:
        rb = RecordBuilder()
        record.write(rb)
        data = rb.end()
        offset = self._f.tell()
        self._f.write(data)
        return offset, len(data)

    def add_schema(self, name: str, encoding: str, data: bytes) -> int:
        schema = Schema(id=len(self._schemas) + 1, data=data, encoding=encoding, name=name)
        self._schemas.append(schema)
        self._write_record(schema)
        return schema.id

    def add_channel(self, topic: str, message_encoding: str, schema_id: int,
                    metadata: dict) -> int:
        channel = Channel(id=len(self._channels) + 1, topic=topic,
                          message_encoding=message_encoding, metadata=metadata,
                          schema_id=schema_id)
        self._channels.append(channel)
        self._channel_counts[channel.id] = 0
        self._write_record(channel)
        return channel.id

    def add_message(self, channel_id: int, log_time: int, publish_time: int, sequence: int,
                    data) -> None:
        buf = self._buf
        index = self._index.get(channel_id)
        if index is None:
            index = self._index[channel_id] = array('Q')
        index.append(log_time)
        index.append(len(buf))
        buf += _MSG_RECORD.pack(Opcode.MESSAGE, 22 + len(data), channel_id, sequence,
                                log_time, publish_time)
        buf += data
        self._channel_counts[channel_id] += 1
        if self._chunk_t0 is None or log_time < self._chunk_t0:
            self._chunk_t0 = log_time
        if log_time > self._chunk_t1:
            self._chunk_t1 = log_time
        if len(buf) >= self._chunk_size:
            self.finish_chunk()

    def finish_chunk(self) -> None:
        """Write the open chunk (if it holds messages) and its message indexes."""
        if not self._buf:
            return
        records = bytes(self._buf)
        t0, t1 = self._chunk_t0, self._chunk_t1
        assert t0 is not None  # a chunk with bytes holds a message, so has a start time
        index = self._index
        self._new_chunk()
        offset, length = self._write_record(Chunk(
            compression='', data=records, message_start_time=t0, message_end_time=t1,
            uncompressed_crc=zlib.crc32(records), uncompressed_size=len(records)))
        pos = start = offset + length
        offsets, parts = {}, []
        for channel_id, entries in index.items():
            size = 8 * len(entries)
            offsets[channel_id] = pos
            parts.append(_INDEX_HEAD.pack(Opcode.MESSAGE_INDEX, 6 + size, channel_id, size))
            parts.append(entries.tobytes())
            pos += 15 + size
        self._f.write(b''.join(parts))
        self._chunk_indexes.append(ChunkIndex(
            message_start_time=t0, message_end_time=t1, chunk_start_offset=offset,
            chunk_length=length, message_index_offsets=offsets, message_index_length=pos - start,
            compression='', compressed_size=len(records), uncompressed_size=len(records)))
        self._message_count += sum(len(e) // 2 for e in index.values())
        self._t_min = t0 if self._t_min is None else min(self._t_min, t0)
        self._t_max = max(self._t_max, t1)

    def add_metadata(self, name: str, data: dict) -> None:
        offset, length = self._write_record(Metadata(name=name, metadata=data))
        self._metadata_indexes.append(MetadataIndex(offset=offset, length=length, name=name))

    def flush(self) -> None:
        self.finish_chunk()
        self._f.flush()

    def finish(self) -> None:
        """Write the last chunk, the data end, the summary, the footer and the magic."""
        self.finish_chunk()
        self._write_record(DataEnd(data_section_crc=0))
        summary_start = self._f.tell()
        rb = RecordBuilder()
        stats = Statistics(
            attachment_count=0, channel_count=len(self._channels),
            channel_message_counts=dict(self._channel_counts),
            chunk_count=len(self._chunk_indexes), message_count=self._message_count,
            message_end_time=self._t_max, message_start_time=self._t_min or 0,
            metadata_count=len(self._metadata_indexes), schema_count=len(self._schemas))
        offsets = []
        for opcode, group in ((Opcode.SCHEMA, self._schemas), (Opcode.CHANNEL, self._channels),
                              (Opcode.STATISTICS, [stats]),
                              (Opcode.CHUNK_INDEX, self._chunk_indexes),
                              (Opcode.METADATA_INDEX, self._metadata_indexes)):
            if not group:
                continue
            group_start = rb.count
            for record in group:
                record.write(rb)
            offsets.append(SummaryOffset(group_opcode=opcode,
                                         group_start=summary_start + group_start,
                                         group_length=rb.count - group_start))
        summary_offset_start = summary_start + rb.count
        for offset in offsets:
            offset.write(rb)
        summary = rb.end()
        crc = zlib.crc32(summary)
        crc = zlib.crc32(_FOOTER_HEAD.pack(Opcode.FOOTER, 20, summary_start,
                                           summary_offset_start), crc)
        self._f.write(summary)
        self._write_record(Footer(summary_start=summary_start,
                                  summary_offset_start=summary_offset_start, summary_crc=crc))
        self._f.write(MCAP_MAGIC)


@dataclasses.dataclass
class _Topic:
    name: str
    msg_type: str
    channel_id: int
    qos: list
    type_hash: str
    count: int = 0


def _custom_data(custom_data) -> dict:
    if custom_data is None:
        return {}
    if not isinstance(custom_data, dict):
        raise TypeError('custom_data must be a dict of str to str')
    for k, v in custom_data.items():
        if not isinstance(k, str) or not isinstance(v, str):
            raise TypeError(f'custom_data must map str to str; bad entry {k!r}: {v!r}')
    return dict(custom_data)


def _is_bag_file(p: Path) -> bool:
    return p.is_file() and (p.name == METADATA_FILE or p.suffix == '.mcap'
                            or (p.name.startswith('.metadata.') and p.suffix == '.tmp'))


def check_bag_dir(path, overwrite=False) -> list:
    """Check, before any work, that :class:`BagWriter` can write a bag to ``path``.

    Returns the entries an overwrite would remove. Raises FileExistsError (a file; a
    directory that is not empty, without ``overwrite``; one holding files that are not part
    of a bag, which are never deleted), NotADirectoryError (a parent is a file) or
    PermissionError (the directory, or the one it would be created in, is not writable).
    """
    path = Path(path).absolute()
    if path.exists() and not path.is_dir():
        raise FileExistsError(f'bag path {path} exists and is not a directory')
    entries = []
    probe = path
    if path.is_dir():
        entries = list(path.iterdir())
        if entries and not overwrite:
            raise FileExistsError(
                f'bag directory {path} already exists and is not empty')
        others = [e.name for e in entries if not _is_bag_file(e)]
        if others:
            raise FileExistsError(
                f'refusing to overwrite {path}: it holds files that are not part of a bag '
                f'({", ".join(sorted(others)[:5])})')
    else:
        while not probe.exists():
            probe = probe.parent
        if not probe.is_dir():
            raise NotADirectoryError(f'bag path {path}: {probe} is not a directory')
    try:  # a real probe: access() says yes to root on a read-only mount or in /proc
        os.rmdir(tempfile.mkdtemp(prefix='.bag-probe-', dir=probe))
    except OSError as exc:
        raise PermissionError(f'bag path {path}: cannot write in {probe} '
                              f'({exc.strerror})') from None
    return entries


def _prepare_dir(path: Path, overwrite: bool) -> list[Path]:
    """Check and empty (overwrite) or make ``path``; ``-> the directories made``, deepest first."""
    for e in check_bag_dir(path, overwrite):
        e.unlink()
    made = []
    p = path
    while not p.exists():
        made.append(p)
        p = p.parent
    path.mkdir(parents=True, exist_ok=True)
    return made


class BagWriter:
    """Write a rosbag2 bag (storage MCAP) to the directory ``out_dir``.

    ``out_dir`` must not exist or be empty; with ``overwrite=True`` an existing bag in it is
    replaced (a directory holding anything else is never deleted). ``custom_data``: str ->
    str, stored in metadata.yaml. ``chunk_size``: bytes per MCAP chunk, i.e. at most what a
    killed writer loses. Use as a context manager, or call :meth:`close`.
    """

    def __init__(self, out_dir, *, overwrite=False, custom_data=None,
                 chunk_size=DEFAULT_CHUNK_SIZE):
        self.path = Path(out_dir).absolute()
        self._custom = _custom_data(custom_data)
        chunk_size = operator.index(chunk_size)
        if chunk_size <= 0:
            raise ValueError(f'chunk_size must be > 0, got {chunk_size}')
        self._made = _prepare_dir(self.path, bool(overwrite))
        self.mcap_path = self.path / f'{self.path.name}_0.mcap'
        self._file = open(self.mcap_path, 'xb')
        try:
            self._writer: _McapWriter | None = _McapWriter(
                self._file, chunk_size, f'damper_control.bag; {LIBRARY_IDENTIFIER}')
        except BaseException:
            self._file.close()
            raise
        self._topics: dict[str, _Topic] = {}
        self._schemas: dict[str, int] = {}
        self._count = 0
        self._t_min: int | None = None
        self._t_max = 0

    # context manager
    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        self.close()

    @property
    def closed(self) -> bool:
        """Whether :meth:`close` has run."""
        return self._writer is None

    @property
    def message_count(self) -> int:
        """Messages written so far."""
        return self._count

    def _check_open(self) -> _McapWriter:
        """Return the MCAP writer; ValueError once the bag is closed."""
        if self._writer is None:
            raise ValueError(f'bag {self.path} is closed')
        return self._writer

    def add_topic(self, name: str, msg_type: str, qos='sensor') -> None:
        """Declare a topic (and its message type's schema, once per type).

        ``name``: absolute topic name, e.g. ``/suspension/ride_height``; ``msg_type``:
        ``pkg/msg/Name``; ``qos``: 'sensor', 'reliable' or YAML (see :func:`qos_profiles`).
        """
        writer = self._check_open()
        if not isinstance(name, str) or not _TOPIC_NAME.match(name):
            raise ValueError(f'invalid topic name {name!r}: must be absolute, e.g. /a/b')
        if name in self._topics:
            raise ValueError(f'topic {name} was already added '
                             f'(as {self._topics[name].msg_type})')
        pkg, ns, type_name = _split_type(msg_type)
        full_type = f'{pkg}/{ns}/{type_name}'
        profiles = qos_profiles(qos)
        schema_id = self._schemas.get(full_type)
        if schema_id is None:
            definition = message_definition(full_type)
            schema_id = writer.add_schema(full_type, 'ros2msg',
                                          definition.encode('utf-8'))
            self._schemas[full_type] = schema_id
        type_hash = type_description_hash(full_type)
        channel_id = writer.add_channel(
            name, 'cdr', schema_id,
            {'offered_qos_profiles': dump_yaml(profiles).rstrip('\n'),
             'topic_type_hash': type_hash})
        self._topics[name] = _Topic(name, full_type, channel_id, profiles, type_hash)

    def write(self, topic: str, log_time_ns, data, publish_time_ns=None) -> None:
        """Append one serialized (CDR) message; times are int ns >= 0."""
        t = self._topics.get(topic)
        if t is None or self._writer is None:
            self._check_open()
            raise ValueError(f'unknown topic {topic!r}: call add_topic first')
        log = operator.index(log_time_ns)
        pub = log if publish_time_ns is None else operator.index(publish_time_ns)
        if not (0 <= log < _U64_LIMIT and 0 <= pub < _U64_LIMIT):
            raise ValueError(f'{topic}: message times must be in [0, 2**64) ns, got log={log} '
                             f'pub={pub}')
        if not isinstance(data, (bytes, bytearray, memoryview)):
            raise TypeError(f'{topic}: data must be bytes (serialized CDR), '
                            f'got {type(data).__name__}')
        t.count += 1
        self._writer.add_message(t.channel_id, log, pub, t.count & 0xFFFFFFFF, data)
        self._count += 1
        if self._t_min is None:
            self._t_min = self._t_max = log
        elif log < self._t_min:
            self._t_min = log
        elif log > self._t_max:
            self._t_max = log

    def update_custom_data(self, custom_data) -> None:
        """Add or replace ``custom_data`` entries (str -> str) before the bag is closed.

        For figures that exist only at the end of a run (a recorder's counts); they reach
        metadata.yaml when the bag is closed. TypeError on a non-str entry, nothing changed.
        """
        self._check_open()
        self._custom.update(_custom_data(custom_data))

    def flush(self) -> None:
        """Close the current chunk and hand everything written so far to the OS."""
        self._check_open().flush()

    def metadata(self) -> dict:
        """Return the ``rosbag2_bagfile_information`` mapping of what was written so far."""
        start = self._t_min or 0
        duration = (self._t_max - start) if self._count else 0
        rel = self.mcap_path.name
        return {
            'version': METADATA_VERSION,
            'storage_identifier': 'mcap',
            'duration': {'nanoseconds': duration},
            'starting_time': {'nanoseconds_since_epoch': start},
            'message_count': self._count,
            'topics_with_message_count': [
                {'topic_metadata': {'name': t.name, 'type': t.msg_type,
                                    'serialization_format': 'cdr',
                                    'offered_qos_profiles': copy.deepcopy(t.qos),
                                    'type_description_hash': t.type_hash},
                 'message_count': t.count}
                for t in self._topics.values()],
            'compression_format': '',
            'compression_mode': '',
            'relative_file_paths': [rel],
            'files': [{'path': rel, 'starting_time': {'nanoseconds_since_epoch': start},
                       'duration': {'nanoseconds': duration}, 'message_count': self._count}],
            'custom_data': dict(self._custom) or None,
            'ros_distro': ROS_DISTRO,
        }

    def close(self) -> None:
        """Finish the MCAP (summary, footer), then write metadata.yaml atomically."""
        if self._writer is None:
            return
        writer, self._writer = self._writer, None
        info = self.metadata()
        try:
            writer.add_metadata('rosbag2', {'serialized_metadata': dump_yaml(info)})
            writer.finish()
            self._file.flush()
            os.fsync(self._file.fileno())
        finally:
            self._file.close()
        atomic_write_text(self.path / METADATA_FILE,
                          dump_yaml({'rosbag2_bagfile_information': info}), prefix='.metadata.')

    def discard(self) -> None:
        """Close without finishing and remove what this writer made: no half bag stays.

        Its MCAP file, its metadata.yaml if :meth:`close` wrote one, and the directories it
        created (while empty). A directory that was there before stays, and so does anything
        in it the writer did not write (an overwritten bag was removed when it opened).
        """
        if self._writer is not None:
            self._writer = None
            self._file.close()
        for f in (self.mcap_path, self.path / METADATA_FILE):
            f.unlink(missing_ok=True)
        for d in self._made:
            try:
                d.rmdir()
            except OSError:  # not empty: files that are not ours
                break


@contextlib.contextmanager
def whole_or_nothing(writer: BagWriter):
    """Use ``writer`` for a bag written whole or not at all (``with ... as bag``).

    Closed at the end of the block; on any exception (Ctrl-C too) discarded instead
    (:meth:`BagWriter.discard`) and the exception goes on.
    """
    try:
        yield writer
        writer.close()
    except BaseException:
        writer.discard()
        raise
