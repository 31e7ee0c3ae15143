"""rosbag2 bags (storage MCAP) written and read without rosbag2 or rclpy.

A bag is a directory ``<out_dir>/`` holding ``<basename>_0.mcap`` (basename = the directory's
name) and ``metadata.yaml``, laid out as ROS 2 Jazzy's rosbag2 with the MCAP storage plugin
writes them, for any rosbag2 reader (checked in the tests with rosbags and mcap_ros2):

- MCAP profile ``ros2``; one schema per message type, named ``pkg/msg/Name``, encoding
  ``ros2msg``, data = the complete message definition (:func:`message_definition`);
- one channel per topic, message encoding ``cdr``, channel metadata
  ``offered_qos_profiles`` (a YAML string) and ``topic_type_hash`` (RIHS01 hash, from the
  type's ``.json`` next to its ``.msg``; empty if absent);
- a ``rosbag2`` metadata record (``serialized_metadata``) and a ``metadata.yaml``
  (``rosbag2_bagfile_information``, version 9, ``ros_distro: jazzy``), written on close,
  the latter atomically. Chunks are uncompressed (rosbag2's default), with CRCs.

Topic contract of the project (header stamps are simulation time, in ns):

- ``/suspension/ride_height``, sensor_msgs/msg/JointState: name = damper names (m,);
  position = suspension deflection per damper (m); velocity = damper relative velocity v_d
  (m/s, extension positive); effort empty.
- ``/suspension/damping_cmd``, sensor_msgs/msg/JointState: name = damper names (m,);
  effort = commanded damping coefficient c (N s/m); position and velocity empty.
- ``/suspension/body_accel``, geometry_msgs/msg/AccelStamped: linear (m/s^2), angular
  (rad/s^2) of the body.
- ``/clock``, rosgraph_msgs/msg/Clock: the simulation clock.

A bag may hold other topics too (e.g. ``/suspension/body_motion``); :func:`read_series`
decodes the three suspension topics above. The log time of each message is the time it was
recorded (the simulation time for the inproc runner).

:class:`BagReader` reads the MCAP in non-seeking stream mode and so also reads a file whose
writer was killed (no summary, no footer, a truncated last chunk): every complete message
record, even inside the cut chunk, is recovered, and :attr:`BagReader.stats` reports how many
(a :class:`BagRecoveryWarning` is issued too). A killed writer loses only what was still in
memory: at most one chunk (``chunk_size`` bytes); :meth:`BagWriter.flush` bounds it.
"""

from __future__ import annotations

from array import array
import copy
import dataclasses
import json
import operator
import os
from pathlib import Path
import re
import struct
import sys
import tempfile
from types import MappingProxyType
from typing import Iterator, NamedTuple
import warnings
import zlib

from mcap.data_stream import ReadDataStream, RecordBuilder
from mcap.exceptions import EndOfFile, InvalidMagic, McapError, RecordLengthLimitExceeded
from mcap.opcode import Opcode
from mcap.records import (Channel, Chunk, ChunkIndex, DataEnd, Footer, Header, Message,
                          Metadata, MetadataIndex, Schema, Statistics, SummaryOffset)
from mcap.stream_reader import StreamReader
from mcap.writer import LIBRARY_IDENTIFIER
import numpy as np
import yaml

from damper_control.bag.cdr import decode_accel_stamped_batch, decode_joint_state_batch

__all__ = [
    'BagMessage', 'BagReader', 'BagRecoveryWarning', 'BagWriter', 'check_bag_dir',
    'JOINT_STATE', 'ACCEL_STAMPED', 'CLOCK', 'MessageDefinitionError', 'ReadStats',
    'TOPIC_BODY_ACCEL', 'TOPIC_CLOCK', 'TOPIC_DAMPING_CMD', 'TOPIC_RIDE_HEIGHT', 'TOPIC_TYPES',
    'message_definition', 'qos_profiles', 'read_messages', 'read_series', 'recover_bag',
    'type_description_hash',
]

JOINT_STATE = 'sensor_msgs/msg/JointState'
ACCEL_STAMPED = 'geometry_msgs/msg/AccelStamped'
CLOCK = 'rosgraph_msgs/msg/Clock'

TOPIC_RIDE_HEIGHT = '/suspension/ride_height'
TOPIC_DAMPING_CMD = '/suspension/damping_cmd'
TOPIC_BODY_ACCEL = '/suspension/body_accel'
TOPIC_CLOCK = '/clock'

TOPIC_TYPES = MappingProxyType({
    TOPIC_RIDE_HEIGHT: JOINT_STATE,
    TOPIC_DAMPING_CMD: JOINT_STATE,
    TOPIC_BODY_ACCEL: ACCEL_STAMPED,
    TOPIC_CLOCK: CLOCK,
})

METADATA_VERSION = 9
ROS_DISTRO = 'jazzy'
DEFAULT_CHUNK_SIZE = 256 * 1024
METADATA_FILE = 'metadata.yaml'

_DELIMITER = '=' * 80 + '\n'
_MAX_DEPTH = 50
_PRIMITIVES = frozenset((
    'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16',
    'int32', 'uint32', 'int64', 'uint64', 'string', 'wstring'))
# Field types of a .msg, as rosbag2's LocalMessageDefinitionSource matches them.
_FIELD_TYPE = re.compile(r'(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+')
_ROS_NAME = r'[a-zA-Z][a-zA-Z0-9_]*'
_TYPE_2 = re.compile(rf'^({_ROS_NAME})/({_ROS_NAME})$')
_TYPE_3 = re.compile(rf'^({_ROS_NAME})/({_ROS_NAME})/({_ROS_NAME})$')
_TOPIC_NAME = re.compile(r'^/[A-Za-z0-9_~{}/]*$')

_MAGIC = b'\x89MCAP0\r\n'
_OP_LEN = struct.Struct('<BQ')
_MSG_HEAD = struct.Struct('<HIQQ')
_CHUNK_HEAD = struct.Struct('<QQQII')
_U64 = struct.Struct('<Q')
_U64_LIMIT = 1 << 64
_MSG_RECORD = struct.Struct('<BQHIQQ')  # opcode, length, channel, sequence, log, publish
_INDEX_HEAD = struct.Struct('<BQHI')  # opcode, length, channel, entries' byte length
_FOOTER_HEAD = struct.Struct('<BQQQ')


class MessageDefinitionError(LookupError):
    """A message type's .msg file (or one of its dependencies) cannot be found or read."""


class BagRecoveryWarning(RuntimeWarning):
    """An MCAP file was incomplete (writer killed): messages were recovered from what is there."""


# --------------------------------------------------------------------- message definitions

def _split_type(msg_type: str) -> tuple[str, str, str]:
    if not isinstance(msg_type, str):
        raise TypeError(f'message type must be a str, got {type(msg_type).__name__}')
    m = _TYPE_3.match(msg_type)
    if m:
        return m.group(1), m.group(2), m.group(3)
    m = _TYPE_2.match(msg_type)
    if m:
        return m.group(1), 'msg', m.group(2)
    raise ValueError(f'invalid message type {msg_type!r}: expected pkg/msg/Name or pkg/Name')


def _share_dirs() -> list[Path]:
    """``<prefix>/share`` for each AMENT_PREFIX_PATH entry, then ``sys.prefix/share``."""
    prefixes = [p for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    prefixes.append(sys.prefix)
    seen, out = set(), []
    for p in prefixes:
        share = Path(p) / 'share'
        if share not in seen:
            seen.add(share)
            out.append(share)
    return out


def _interface_file(msg_type: str, suffix: str) -> Path | None:
    pkg, ns, name = _split_type(msg_type)
    for share in _share_dirs():
        path = share / pkg / ns / (name + suffix)
        if path.is_file():
            return path
    return None


def _load_msg(msg_type: str) -> tuple[str, list[str]]:
    """Return the raw .msg text of a type and its non-primitive field types (sorted)."""
    path = _interface_file(msg_type, '.msg')
    if path is None:
        pkg, ns, name = _split_type(msg_type)
        tried = ', '.join(str(s / pkg / ns / (name + '.msg')) for s in _share_dirs())
        raise MessageDefinitionError(
            f'no .msg definition for {msg_type!r} (set AMENT_PREFIX_PATH to the prefix that '
            f'holds share/{pkg}/{ns}/{name}.msg); tried: {tried}')
    try:
        text = path.read_bytes().decode('utf-8')
    except (OSError, UnicodeDecodeError) as exc:
        raise MessageDefinitionError(f'cannot read {path}: {exc}') from None
    pkg = _split_type(msg_type)[0]
    deps = set()
    for m in _FIELD_TYPE.finditer(text):
        field_type = m.group(1)
        if field_type in _PRIMITIVES:
            continue
        deps.add(field_type if '/' in field_type else f'{pkg}/{field_type}')
    return text, sorted(deps)


def message_definition(msg_type: str) -> str:
    """Return the complete ``ros2msg`` definition of ``msg_type`` as rosbag2 stores it.

    The type's .msg text, then for each dependency (depth first, in sorted order, each
    once) a line of 80 ``=``, a line ``MSG: pkg/Name`` and that type's .msg text; blocks are
    joined by a newline. Files come from ``<prefix>/share/<pkg>/msg/<Name>.msg`` for each
    AMENT_PREFIX_PATH prefix, then ``sys.prefix``. Raises :class:`MessageDefinitionError`.
    """
    seen: set[str] = set()

    def full_text(name: str, depth: int) -> str:
        if depth <= 0:
            raise MessageDefinitionError(
                f'dependency depth limit reached resolving {msg_type!r} (cyclic definitions?)')
        text, deps = _load_msg(name)
        parts = [text]
        for dep in deps:
            if dep not in seen:
                seen.add(dep)
                parts.append(f'\n{_DELIMITER}MSG: {dep}\n')
                parts.append(full_text(dep, depth - 1))
        return ''.join(parts)

    return full_text(msg_type, _MAX_DEPTH)


def type_description_hash(msg_type: str) -> str:
    """Return the RIHS01 type hash of ``msg_type`` (from its ``.json``), or ''."""
    path = _interface_file(msg_type, '.json')
    if path is None:
        return ''
    pkg, ns, name = _split_type(msg_type)
    full = f'{pkg}/{ns}/{name}'
    try:
        hashes = json.loads(path.read_text('utf-8')).get('type_hashes', [])
        return next((h['hash_string'] for h in hashes if h.get('type_name') == full), '')
    except (OSError, ValueError, AttributeError, KeyError, TypeError):
        return ''


# --------------------------------------------------------------------------------- QoS

_INFINITE = (9223372036, 854775807)  # RMW_DURATION_INFINITE as Jazzy records it
_QOS_KEYS = ('history', 'depth', 'reliability', 'durability', 'deadline', 'lifespan',
             'liveliness', 'liveliness_lease_duration', 'avoid_ros_namespace_conventions')
_QOS_ENUMS = MappingProxyType({
    'history': ('keep_last', 'keep_all', 'system_default', 'unknown'),
    'reliability': ('reliable', 'best_effort', 'system_default', 'best_available', 'unknown'),
    'durability': ('volatile', 'transient_local', 'system_default', 'best_available',
                   'unknown'),
    'liveliness': ('automatic', 'manual_by_topic', 'system_default', 'best_available',
                   'unknown'),
})


def _qos_profile(depth: int, reliability: str) -> dict:
    def inf():
        return {'sec': _INFINITE[0], 'nsec': _INFINITE[1]}
    return {'history': 'keep_last', 'depth': depth, 'reliability': reliability,
            'durability': 'volatile', 'deadline': inf(), 'lifespan': inf(),
            'liveliness': 'automatic', 'liveliness_lease_duration': inf(),
            'avoid_ros_namespace_conventions': False}


def qos_profiles(qos) -> list[dict]:
    """Offered QoS profiles (rosbag2 metadata v9 form) from a preset or YAML.

    ``qos``: ``'sensor'`` (keep_last 5, best_effort, volatile: rclpy's
    qos_profile_sensor_data), ``'reliable'`` (keep_last 10, reliable, volatile: the default
    profile), a YAML string of a list of profiles, or such a list. Returns fresh dicts.
    """
    if qos == 'sensor':
        return [_qos_profile(5, 'best_effort')]
    if qos == 'reliable':
        return [_qos_profile(10, 'reliable')]
    if isinstance(qos, str):
        try:
            qos = yaml.safe_load(qos)
        except yaml.YAMLError as exc:
            raise ValueError(
                f"qos is neither 'sensor', 'reliable' nor valid YAML: {exc}") from None
    if not isinstance(qos, list):
        raise ValueError("qos must be 'sensor', 'reliable' or a YAML list of QoS profiles")
    out = []
    for i, prof in enumerate(qos):
        if not isinstance(prof, dict):
            raise ValueError(f'qos profile {i} must be a mapping, got {type(prof).__name__}')
        missing = [k for k in _QOS_KEYS if k not in prof]
        if missing:
            raise ValueError(f'qos profile {i} lacks key(s) {", ".join(missing)}')
        for key, allowed in _QOS_ENUMS.items():
            if prof[key] not in allowed:
                raise ValueError(f'qos profile {i}: {key}={prof[key]!r} is not one of '
                                 f'{", ".join(allowed)}')
        for key in ('deadline', 'lifespan', 'liveliness_lease_duration'):
            d = prof[key]
            if not (isinstance(d, dict) and isinstance(d.get('sec'), int)
                    and isinstance(d.get('nsec'), int)):
                raise ValueError(f'qos profile {i}: {key} must be {{sec: int, nsec: int}}')
        if not isinstance(prof['depth'], int) or prof['depth'] < 0:
            raise ValueError(f'qos profile {i}: depth must be an int >= 0')
        if not isinstance(prof['avoid_ros_namespace_conventions'], bool):
            raise ValueError(f'qos profile {i}: avoid_ros_namespace_conventions must be a bool')
        out.append({k: (dict(prof[k]) if isinstance(prof[k], dict) else prof[k])
                    for k in _QOS_KEYS})
    return out


class _BlockDumper(yaml.SafeDumper):
    """Block-style YAML with indented sequences (as yaml-cpp writes metadata.yaml)."""

    def increase_indent(self, flow=False, indentless=False):
        return super().increase_indent(flow, False)


def _dump_yaml(obj) -> str:
    return yaml.dump(obj, Dumper=_BlockDumper, default_flow_style=False, sort_keys=False,
                     allow_unicode=True, width=1 << 16)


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
        self._t_min = None
        self._t_max = 0
        self._new_chunk()
        f.write(_MAGIC)
        self._write_record(Header(profile='ros2', library=library))

    def _new_chunk(self):
        self._buf = bytearray()
        self._index: dict[int, array] = {}
        self._chunk_t0 = None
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
        for record in offsets:
            record.write(rb)
        summary = rb.end()
        crc = zlib.crc32(summary)
        crc = zlib.crc32(_FOOTER_HEAD.pack(Opcode.FOOTER, 20, summary_start,
                                           summary_offset_start), crc)
        self._f.write(summary)
        self._write_record(Footer(summary_start=summary_start,
                                  summary_offset_start=summary_offset_start, summary_crc=crc))
        self._f.write(_MAGIC)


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
                f'bag directory {path} already exists and is not empty; pass overwrite=True '
                'to replace the bag in it')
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


def _prepare_dir(path: Path, overwrite: bool) -> None:
    for e in check_bag_dir(path, overwrite):
        e.unlink()
    path.mkdir(parents=True, exist_ok=True)


def _atomic_write_text(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix='.metadata.', suffix='.tmp')
    try:
        with os.fdopen(fd, 'w', encoding='utf-8') as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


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
        _prepare_dir(self.path, bool(overwrite))
        self.mcap_path = self.path / f'{self.path.name}_0.mcap'
        self._file = open(self.mcap_path, 'xb')
        try:
            self._writer = _McapWriter(self._file, chunk_size,
                                       f'damper_control.bag; {LIBRARY_IDENTIFIER}')
        except BaseException:
            self._file.close()
            raise
        self._topics: dict[str, _Topic] = {}
        self._schemas: dict[str, int] = {}
        self._count = 0
        self._t_min = None
        self._t_max = None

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

    def _check_open(self):
        if self._writer is None:
            raise ValueError(f'bag {self.path} is closed')

    def add_topic(self, name: str, msg_type: str, qos='sensor') -> None:
        """Declare a topic (and its message type's schema, once per type).

        ``name``: absolute topic name, e.g. ``/suspension/ride_height``; ``msg_type``:
        ``pkg/msg/Name``; ``qos``: 'sensor', 'reliable' or YAML (see :func:`qos_profiles`).
        """
        self._check_open()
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
            schema_id = self._writer.add_schema(full_type, 'ros2msg',
                                                definition.encode('utf-8'))
            self._schemas[full_type] = schema_id
        type_hash = type_description_hash(full_type)
        channel_id = self._writer.add_channel(
            name, 'cdr', schema_id,
            {'offered_qos_profiles': _dump_yaml(profiles).rstrip('\n'),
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
        self._check_open()
        self._writer.flush()

    def metadata(self) -> dict:
        """Return the ``rosbag2_bagfile_information`` mapping of what was written so far."""
        start = self._t_min or 0
        duration = (self._t_max - self._t_min) if self._count else 0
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
            writer.add_metadata('rosbag2', {'serialized_metadata': _dump_yaml(info)})
            writer.finish()
            self._file.flush()
            os.fsync(self._file.fileno())
        finally:
            self._file.close()
        _atomic_write_text(self.path / METADATA_FILE,
                           _dump_yaml({'rosbag2_bagfile_information': info}))


# ----------------------------------------------------------------------------- reading

class BagMessage(NamedTuple):
    """One message of a bag: ``(topic, msg_type, log_time_ns, data)``."""

    topic: str
    msg_type: str
    log_time_ns: int
    data: bytes


@dataclasses.dataclass(frozen=True)
class ReadStats:
    """What one pass over one MCAP file found.

    ``messages``: messages yielded; ``complete``: the footer was reached; ``truncated_at``:
    byte offset of the first incomplete record (None if complete); ``from_partial_chunk``:
    messages salvaged from a cut chunk; ``unknown_channel``: messages skipped for lack of a
    channel record.
    """

    path: str
    file_size: int
    messages: int
    complete: bool
    truncated_at: int | None
    from_partial_chunk: int
    unknown_channel: int


class _ShortRead(Exception):
    pass


class _ExactReader:
    """File wrapper for the mcap StreamReader: a short read means the file was cut."""

    def __init__(self, f):
        self._f = f
        self.pos = 0

    def read(self, n: int) -> bytes:
        data = self._f.read(n)
        self.pos += len(data)
        if len(data) < n:
            raise _ShortRead()
        return data


@dataclasses.dataclass
class _ScanState:
    path: Path
    topics: frozenset | None
    schemas: dict = dataclasses.field(default_factory=dict)
    channels: dict = dataclasses.field(default_factory=dict)
    messages: int = 0
    complete: bool = False
    truncated_at: int | None = None
    from_partial: int = 0
    unknown_channel: int = 0
    file_size: int = 0

    def stats(self) -> ReadStats:
        return ReadStats(str(self.path), self.file_size, self.messages, self.complete,
                         self.truncated_at, self.from_partial, self.unknown_channel)


def _parse_record(cls, body):
    try:
        return cls.read(ReadDataStream(_BytesReader(body)))
    except (EndOfFile, struct.error, UnicodeDecodeError) as exc:
        raise ValueError(f'corrupt MCAP {cls.__name__} record: {exc!r}') from None


class _BytesReader:
    def __init__(self, data):
        self._data = data
        self._pos = 0

    def read(self, n):
        out = self._data[self._pos:self._pos + n]
        self._pos += n
        return bytes(out)


def _iter_records(buf, off: int, end: int, state: _ScanState, partial: bool):
    """Yield BagMessages from the records in ``buf[off:end]`` (a chunk's record area).

    With ``partial`` the area was cut: stop quietly at the first incomplete record.
    """
    channels = state.channels
    wanted = state.topics
    while off + 9 <= end:
        op, length = _OP_LEN.unpack_from(buf, off)
        body = off + 9
        stop = body + length
        if stop > end:
            if partial:
                return
            raise ValueError(f'{state.path}: corrupt chunk (record overruns it)')
        if op == Opcode.MESSAGE:
            if length < 22:
                raise ValueError(f'{state.path}: corrupt message record ({length} bytes)')
            ch_id, _seq, log, _pub = _MSG_HEAD.unpack_from(buf, body)
            ch = channels.get(ch_id)
            if ch is None:
                state.unknown_channel += 1
            elif wanted is None or ch[0] in wanted:
                state.messages += 1
                if partial:
                    state.from_partial += 1
                yield BagMessage(ch[0], ch[1], log, bytes(buf[body + 22:stop]))
        elif op == Opcode.CHANNEL:
            _add_channel(state, _parse_record(Channel, buf[body:stop]))
        elif op == Opcode.SCHEMA:
            s = _parse_record(Schema, buf[body:stop])
            state.schemas[s.id] = s
        off = stop


def _add_channel(state: _ScanState, ch: Channel) -> None:
    schema = state.schemas.get(ch.schema_id)
    state.channels[ch.id] = (ch.topic, schema.name if schema else '', ch)


def _chunk_bytes(chunk: Chunk, path: Path, offset: int) -> bytes:
    if chunk.compression == '':
        data = chunk.data
    elif chunk.compression == 'zstd':
        try:
            import zstandard
        except ImportError:
            raise ValueError(f'{path}: zstd-compressed chunks need the zstandard package') \
                from None
        data = zstandard.decompress(chunk.data, chunk.uncompressed_size)
    elif chunk.compression == 'lz4':
        try:
            import lz4.frame
        except ImportError:
            raise ValueError(f'{path}: lz4-compressed chunks need the lz4 package') from None
        data = lz4.frame.decompress(chunk.data)
    else:
        raise ValueError(f'{path}: unsupported chunk compression {chunk.compression!r}')
    if chunk.uncompressed_crc and zlib.crc32(data) != chunk.uncompressed_crc:
        raise ValueError(f'{path}: the chunk at byte {offset} fails its CRC check '
                         '(corrupt file)')
    return data


def _salvage(tail: bytes, state: _ScanState):
    """Messages from a record cut short (``tail`` starts at its opcode)."""
    if len(tail) < 9 + _CHUNK_HEAD.size or tail[0] != Opcode.CHUNK:
        return
    _t0, _t1, _usize, _crc, clen = _CHUNK_HEAD.unpack_from(tail, 9)
    off = 9 + _CHUNK_HEAD.size
    if clen != 0:  # a compressed chunk cannot be read in part
        return
    if off + 8 > len(tail):
        return
    (records_len,) = _U64.unpack_from(tail, off)
    off += 8
    yield from _iter_records(tail, off, min(len(tail), off + records_len), state, True)


def _scan_mcap(path: Path, state: _ScanState) -> Iterator[BagMessage]:
    """Stream every (wanted) message of one MCAP file, tolerating a cut end."""
    with open(path, 'rb') as f:
        state.file_size = os.fstat(f.fileno()).st_size
        guard = _ExactReader(f)
        records = StreamReader(guard, emit_chunks=True,
                               record_size_limit=max(state.file_size, 1)).records
        while True:
            start = guard.pos
            try:
                rec = next(records)
            except StopIteration:
                return
            except (_ShortRead, EndOfFile, RecordLengthLimitExceeded):
                state.truncated_at = start
                if start >= len(_MAGIC):
                    f.seek(start)
                    yield from _salvage(f.read(), state)
                return
            except InvalidMagic:
                raise ValueError(f'{path} is not an MCAP file (bad magic)') from None
            except (McapError, struct.error, UnicodeDecodeError) as exc:
                raise ValueError(f'{path}: corrupt MCAP record at byte {start}: {exc!r}') \
                    from None
            if isinstance(rec, Chunk):
                data = _chunk_bytes(rec, path, start)
                yield from _iter_records(data, 0, len(data), state, False)
            elif isinstance(rec, Schema):
                state.schemas.setdefault(rec.id, rec)
            elif isinstance(rec, Channel):
                if rec.id not in state.channels:
                    _add_channel(state, rec)
            elif isinstance(rec, Message):  # an unchunked file
                ch = state.channels.get(rec.channel_id)
                if ch is None:
                    state.unknown_channel += 1
                elif state.topics is None or ch[0] in state.topics:
                    state.messages += 1
                    yield BagMessage(ch[0], ch[1], rec.log_time, rec.data)
            elif isinstance(rec, Footer):
                state.complete = True


def _parse_qos_string(text: str):
    if not text:
        return []
    try:
        return yaml.safe_load(text) or []
    except yaml.YAMLError:
        return text


class BagReader:
    """Read a rosbag2 MCAP bag: a bag directory, or a single ``.mcap`` file.

    ``metadata``: the ``rosbag2_bagfile_information`` mapping of metadata.yaml, or, when that
    file is missing (writer killed), one rebuilt by scanning the MCAP
    (``metadata_source == 'scan'``). ``stats``: per-file :class:`ReadStats` of the last
    complete pass; ``recovered``: the number of messages it yielded.
    """

    def __init__(self, bag_dir):
        p = Path(bag_dir)
        self._meta = None
        self.metadata_source = 'scan'
        self.stats: tuple[ReadStats, ...] | None = None
        if p.is_file():
            if p.suffix != '.mcap':
                raise ValueError(f'{p} is neither a bag directory nor an .mcap file')
            self.path = p.parent
            self.files = (p,)
            return
        if not p.is_dir():
            raise FileNotFoundError(f'no bag at {p}')
        self.path = p
        meta_path = p / METADATA_FILE
        if meta_path.is_file():
            try:
                doc = yaml.safe_load(meta_path.read_text('utf-8'))
                info = doc['rosbag2_bagfile_information']
                rel = info['relative_file_paths']
            except (yaml.YAMLError, TypeError, KeyError) as exc:
                raise ValueError(f'{meta_path} is not rosbag2 metadata: {exc!r}') from None
            if info.get('storage_identifier') != 'mcap':
                raise ValueError(f'{p}: storage {info.get("storage_identifier")!r} is not '
                                 'supported (only mcap)')
            self._meta = info
            self.metadata_source = METADATA_FILE
            self.files = tuple(p / Path(r).name for r in rel)
            missing = [str(f) for f in self.files if not f.is_file()]
            if missing:
                raise FileNotFoundError(f'{p}: files listed in metadata.yaml are missing: '
                                        f'{", ".join(missing)}')
        else:
            files = sorted(p.glob('*.mcap'), key=_split_index)
            if not files:
                raise FileNotFoundError(f'{p} holds neither metadata.yaml nor .mcap files')
            self.files = tuple(files)

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        return None

    def __iter__(self) -> Iterator[BagMessage]:
        return self.messages()

    @property
    def recovered(self) -> int | None:
        """Messages yielded by the last complete pass (None before one)."""
        return None if self.stats is None else sum(s.messages for s in self.stats)

    def messages(self, topics=None) -> Iterator[BagMessage]:
        """Yield :class:`BagMessage` in file order, optionally only of ``topics``."""
        wanted = None if topics is None else frozenset(
            [topics] if isinstance(topics, str) else topics)
        stats = []
        for path in self.files:
            state = _ScanState(path, wanted)
            yield from _scan_mcap(path, state)
            stats.append(state.stats())
            if not state.complete:
                warnings.warn(
                    f'{path}: MCAP file is incomplete (truncated at byte {state.truncated_at} '
                    f'of {state.file_size}; writer killed?): recovered {state.messages} '
                    'messages', BagRecoveryWarning, stacklevel=2)
        self.stats = tuple(stats)

    @property
    def metadata(self) -> dict:
        """The bag's ``rosbag2_bagfile_information`` (rebuilt by a scan if missing)."""
        if self._meta is None:
            self._meta = self._rebuild_metadata()
        return self._meta

    @property
    def topics(self) -> dict[str, str]:
        """Topic name -> message type."""
        return {t['topic_metadata']['name']: t['topic_metadata']['type']
                for t in self.metadata['topics_with_message_count']}

    def _rebuild_metadata(self) -> dict:
        counts: dict[str, int] = {}
        t_min = t_max = None
        channels = {}
        files = []
        with warnings.catch_warnings():
            warnings.simplefilter('ignore', BagRecoveryWarning)
            for path in self.files:
                state = _ScanState(path, None)
                f_min = f_max = None
                n = 0
                for msg in _scan_mcap(path, state):
                    counts[msg.topic] = counts.get(msg.topic, 0) + 1
                    n += 1
                    t = msg.log_time_ns
                    f_min = t if f_min is None or t < f_min else f_min
                    f_max = t if f_max is None or t > f_max else f_max
                for topic, msg_type, ch in state.channels.values():
                    channels.setdefault(topic, (msg_type, ch))
                files.append({'path': path.name,
                              'starting_time': {'nanoseconds_since_epoch': f_min or 0},
                              'duration': {'nanoseconds': (f_max - f_min) if n else 0},
                              'message_count': n})
                if n:
                    t_min = f_min if t_min is None else min(t_min, f_min)
                    t_max = f_max if t_max is None else max(t_max, f_max)
        total = sum(counts.values())
        return {
            'version': METADATA_VERSION,
            'storage_identifier': 'mcap',
            'duration': {'nanoseconds': (t_max - t_min) if total else 0},
            'starting_time': {'nanoseconds_since_epoch': t_min or 0},
            'message_count': total,
            'topics_with_message_count': [
                {'topic_metadata': {
                    'name': topic, 'type': msg_type,
                    'serialization_format': ch.message_encoding,
                    'offered_qos_profiles': _parse_qos_string(
                        ch.metadata.get('offered_qos_profiles', '')),
                    'type_description_hash': ch.metadata.get('topic_type_hash', '')},
                 'message_count': counts.get(topic, 0)}
                for topic, (msg_type, ch) in channels.items()],
            'compression_format': '',
            'compression_mode': '',
            'relative_file_paths': [p.name for p in self.files],
            'files': files,
            'custom_data': None,
            'ros_distro': ROS_DISTRO,
        }


def _split_index(path: Path):
    stem = path.stem
    head, _, idx = stem.rpartition('_')
    return (int(idx), head) if idx.isdigit() else (-1, stem)


def read_messages(bag_dir, topics=None) -> Iterator[BagMessage]:
    """Yield ``(topic, msg_type, log_time_ns, data)`` of a bag (see :class:`BagReader`)."""
    yield from BagReader(bag_dir).messages(topics)


# ------------------------------------------------------------------------------ series

def read_series(bag_dir) -> dict:
    """Decode the project topics of a bag into arrays (n samples, m dampers).

    Returns ``t`` ``(n,)`` s and ``t_ns`` ``(n,)`` int64 (ride_height header stamps),
    ``names`` (m-tuple), ``position``, ``velocity`` ``(n, m)``; ``command`` ``(n_c, m)``
    (damping_cmd effort, columns in ``names`` order), ``cmd_stamp_ns`` ``(n_c,)`` int64,
    ``cmd_t`` ``(n_c,)`` s; ``accel_linear``, ``accel_angular`` ``(k, 3)``, ``accel_t``
    ``(k,)`` s, ``accel_stamp_ns`` ``(k,)`` int64; ``complete`` (bool: no file was cut).
    A field that is empty in every message comes out ``(n, 0)``.
    """
    reader = BagReader(bag_dir)
    expected = {TOPIC_RIDE_HEIGHT: JOINT_STATE, TOPIC_DAMPING_CMD: JOINT_STATE,
                TOPIC_BODY_ACCEL: ACCEL_STAMPED}
    raw = {topic: [] for topic in expected}
    for topic, msg_type, _log, data in reader.messages(tuple(expected)):
        if msg_type != expected[topic]:
            raise ValueError(f'{topic} has type {msg_type}, expected {expected[topic]}')
        raw[topic].append(data)

    def batch(topic, decode):
        try:
            return decode(raw[topic])
        except ValueError as exc:
            raise ValueError(f'{topic}: {exc}') from None

    ride = batch(TOPIC_RIDE_HEIGHT, decode_joint_state_batch)
    cmd = batch(TOPIC_DAMPING_CMD, decode_joint_state_batch)
    acc = batch(TOPIC_BODY_ACCEL, decode_accel_stamped_batch)
    names = ride.names if raw[TOPIC_RIDE_HEIGHT] else cmd.names
    m = len(names)
    for what, arr in (('position', ride.position), ('velocity', ride.velocity)):
        if arr.shape[1] not in (0, m):
            raise ValueError(f'{TOPIC_RIDE_HEIGHT}: {what} has {arr.shape[1]} values per '
                             f'message, expected {m} (one per name)')
    command = cmd.effort
    if raw[TOPIC_DAMPING_CMD]:
        if sorted(cmd.names) != sorted(names):
            raise ValueError(f'{TOPIC_DAMPING_CMD} names {cmd.names} do not match '
                             f'{TOPIC_RIDE_HEIGHT} names {names}')
        if command.shape[1] not in (0, m):
            raise ValueError(f'{TOPIC_DAMPING_CMD}: effort has {command.shape[1]} values per '
                             f'message, expected {m} (one per name)')
        if command.shape[1] and cmd.names != names:
            command = command[:, [cmd.names.index(n) for n in names]]
    else:
        command = np.empty((0, m))
    empty_m = np.empty((0, m))
    has_ride = bool(raw[TOPIC_RIDE_HEIGHT])
    return {
        't': ride.stamp_ns / 1e9, 't_ns': ride.stamp_ns, 'names': names,
        'position': ride.position if has_ride else empty_m,
        'velocity': ride.velocity if has_ride else empty_m,
        'command': command, 'cmd_stamp_ns': cmd.stamp_ns, 'cmd_t': cmd.stamp_ns / 1e9,
        'accel_linear': acc.linear, 'accel_angular': acc.angular,
        'accel_t': acc.stamp_ns / 1e9, 'accel_stamp_ns': acc.stamp_ns,
        'complete': all(s.complete for s in reader.stats),
    }


def recover_bag(src, dst, *, overwrite=False) -> int:
    """Rewrite a bag, finalized or not (writer killed), whole into ``dst``; returns the count.

    Every message the stream reader recovers from ``src`` is written, in file order, to a new
    bag with a full summary, index and metadata.yaml; topics, types, QoS and custom data
    are kept where ``src`` still has them.
    """
    reader = BagReader(src)
    meta = reader.metadata
    if Path(dst).resolve() == reader.path.resolve():
        raise ValueError('recover_bag: the destination must differ from the source')
    n = 0
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', BagRecoveryWarning)
        with BagWriter(dst, overwrite=overwrite, custom_data=meta.get('custom_data')) as out:
            for entry in meta['topics_with_message_count']:
                tm = entry['topic_metadata']
                out.add_topic(tm['name'], tm['type'], tm.get('offered_qos_profiles') or
                              'reliable')
            for msg in reader.messages():
                out.write(msg.topic, msg.log_time_ns, msg.data)
                n += 1
    return n
