"""Reading rosbag2 MCAP bags, finalized or cut short: :class:`BagReader`, :func:`read_series`."""

from __future__ import annotations

import dataclasses
import io
import os
from pathlib import Path
import struct
from typing import cast, IO, Iterator, NamedTuple
import warnings
import zlib

from mcap.data_stream import ReadDataStream
from mcap.exceptions import EndOfFile, InvalidMagic, McapError, RecordLengthLimitExceeded
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, Footer, Message, Metadata as McapMetadata, Schema
from mcap.stream_reader import StreamReader
import numpy as np
import yaml

from damper_control.bag.cdr import (decode_accel_stamped_batch, decode_diagnostic_array,
                                    decode_joint_state_batch)
from damper_control.bag.topics import (ACCEL_STAMPED, DIAGNOSTIC_ARRAY, JOINT_STATE,
                                       TOPIC_BODY_ACCEL, TOPIC_DAMPER_CURRENT,
                                       TOPIC_DAMPING_CMD, TOPIC_DIAGNOSTICS,
                                       TOPIC_RIDE_HEIGHT)
from damper_control.bag.format import (BagRecoveryWarning, MCAP_MAGIC, METADATA_FILE,
                                       METADATA_VERSION, ROS_DISTRO)

_OP_LEN = struct.Struct('<BQ')
_MSG_HEAD = struct.Struct('<HIQQ')
_CHUNK_HEAD = struct.Struct('<QQQII')
_U64 = struct.Struct('<Q')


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
        while 0 < len(data) < n:  # a decompressing stream may return less than asked
            more = self._f.read(n - len(data))
            if not more:
                break
            data += more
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
    rosbag2_metadata: str | None = None  # the 'rosbag2' metadata record (rosbag2 writes one)

    def stats(self) -> ReadStats:
        return ReadStats(str(self.path), self.file_size, self.messages, self.complete,
                         self.truncated_at, self.from_partial, self.unknown_channel)


def _parse_record(cls, body):
    try:
        return cls.read(ReadDataStream(io.BytesIO(body)))
    except (EndOfFile, struct.error, UnicodeDecodeError) as exc:
        raise ValueError(f'corrupt MCAP {cls.__name__} record: {exc!r}') from None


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


def _is_zstd_file(path: Path) -> bool:
    return path.suffix == '.zstd'


def _open_stream(path: Path, f):
    """Return the byte stream of an MCAP file: the file itself, or its decompression.

    rosbag2's ``--compression-mode file`` writes ``<name>.mcap.zstd``: the whole MCAP as
    one zstd stream.
    """
    if not _is_zstd_file(path):
        return f
    import zstandard  # a dependency of mcap
    return zstandard.ZstdDecompressor().stream_reader(f, read_across_frames=True)


def _scan_mcap(path: Path, state: _ScanState) -> Iterator[BagMessage]:
    """Stream every (wanted) message of one MCAP file, tolerating a cut end."""
    with open(path, 'rb') as raw:
        state.file_size = os.fstat(raw.fileno()).st_size
        f = _open_stream(path, raw)
        guard = _ExactReader(f)
        # No record is longer than the file, except in a decompressed stream.
        limit = max(state.file_size, 1) if f is raw else 1 << 32
        # cast: StreamReader only calls read(n), which _ExactReader provides.
        records = StreamReader(cast(IO[bytes], guard), emit_chunks=True,
                               record_size_limit=limit).records
        while True:
            start = guard.pos
            try:
                rec = next(records)
            except StopIteration:
                return
            except (_ShortRead, EndOfFile, RecordLengthLimitExceeded):
                state.truncated_at = start
                if start >= len(MCAP_MAGIC) and f is raw:
                    f.seek(start)
                    yield from _salvage(f.read(), state)
                return
            except _ZSTD_ERRORS as exc:
                state.truncated_at = start
                warnings.warn(f'{path}: the zstd stream breaks off after {start} bytes '
                              f'({exc})', BagRecoveryWarning, stacklevel=2)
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
            elif isinstance(rec, McapMetadata):
                if rec.name == 'rosbag2' and state.rosbag2_metadata is None:
                    state.rosbag2_metadata = rec.metadata.get('serialized_metadata')
            elif isinstance(rec, Footer):
                state.complete = True


def _zstd_errors():
    try:
        import zstandard
    except ImportError:  # pragma: no cover - a dependency of mcap
        return ()
    return (zstandard.ZstdError,)


_ZSTD_ERRORS = _zstd_errors()
# A zstd frame's magic number: CDR data starts with its encapsulation (00 01 00 00) instead.
ZSTD_MAGIC = b'\x28\xb5\x2f\xfd'


def _decompress_message(data: bytes, topic: str) -> bytes:
    """Return the CDR bytes of a zstd-compressed message (rosbag2 message compression)."""
    import zstandard
    try:
        return zstandard.ZstdDecompressor().decompressobj().decompress(data)
    except zstandard.ZstdError as exc:
        raise ValueError(f'{topic}: a zstd-compressed message does not decompress ({exc})') \
            from None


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
        self._meta: dict | None = None
        self.metadata_source = 'scan'
        self.stats: tuple[ReadStats, ...] | None = None
        if p.is_file():
            if not (p.suffix == '.mcap' or p.name.endswith('.mcap.zstd')):
                raise ValueError(f'{p} is neither a bag directory nor an .mcap file')
            self.path = p.parent
            self.files: tuple[Path, ...] = (p,)
            return
        if not p.is_dir():
            raise FileNotFoundError(f'no bag at {p}')
        self.path = p
        meta_path = p / METADATA_FILE
        info = _read_metadata(meta_path) if meta_path.is_file() else None
        if info is not None:
            if info.get('storage_identifier') != 'mcap':
                raise ValueError(f'{p}: storage {info.get("storage_identifier")!r} is not '
                                 'supported (only mcap)')
            self._meta = info
            self.metadata_source = METADATA_FILE
            self.files = tuple(p / Path(r).name for r in info['relative_file_paths'])
            missing = [f.name for f in self.files if not f.is_file()]
            if len(missing) == len(self.files):
                raise FileNotFoundError(f'{p}: files listed in metadata.yaml are missing: '
                                        f'{", ".join(missing)}')
            if missing:
                # A split bag without some of its parts: read the others, and say so.
                warnings.warn(BagRecoveryWarning(
                    f'{p}: {len(missing)} of the {len(self.files)} files metadata.yaml lists '
                    f'are missing ({", ".join(missing)}): read without them'), stacklevel=2)
                self.files = tuple(f for f in self.files if f.is_file())
        else:
            files = sorted(list(p.glob('*.mcap')) + list(p.glob('*.mcap.zstd')),
                           key=_split_index)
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
            for msg in _scan_mcap(path, state):
                if msg.data[:4] == ZSTD_MAGIC:
                    msg = msg._replace(data=_decompress_message(msg.data, msg.topic))
                yield msg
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

    def message_counts(self) -> dict:
        """Topic -> message count as metadata.yaml records it ({} without one: no scan)."""
        if self.metadata_source != METADATA_FILE:
            return {}
        return {t['topic_metadata'].get('name'): t.get('message_count')
                for t in self.metadata.get('topics_with_message_count') or ()
                if isinstance(t, dict) and isinstance(t.get('topic_metadata'), dict)}

    @property
    def topics(self) -> dict[str, str]:
        """Topic name -> message type."""
        return {t['topic_metadata']['name']: t['topic_metadata']['type']
                for t in self.metadata['topics_with_message_count']}

    def _rebuild_metadata(self) -> dict:
        counts: dict[str, int] = {}
        custom = None
        t_min = t_max = 0
        any_message = False
        channels: dict[str, tuple] = {}
        files = []
        with warnings.catch_warnings():
            warnings.simplefilter('ignore', BagRecoveryWarning)
            for path in self.files:
                state = _ScanState(path, None)
                f_min = f_max = 0
                n = 0
                for msg in _scan_mcap(path, state):
                    counts[msg.topic] = counts.get(msg.topic, 0) + 1
                    t = msg.log_time_ns
                    f_min = t if not n or t < f_min else f_min
                    f_max = t if not n or t > f_max else f_max
                    n += 1
                for topic, msg_type, ch in state.channels.values():
                    channels.setdefault(topic, (msg_type, ch))
                if custom is None and state.rosbag2_metadata:
                    custom = _custom_data_of(state.rosbag2_metadata)
                files.append({'path': path.name,
                              'starting_time': {'nanoseconds_since_epoch': f_min or 0},
                              'duration': {'nanoseconds': (f_max - f_min) if n else 0},
                              'message_count': n})
                if n:
                    t_min = f_min if not any_message else min(t_min, f_min)
                    t_max = f_max if not any_message else max(t_max, f_max)
                    any_message = True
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
            'custom_data': custom,
            'ros_distro': ROS_DISTRO,
        }


def _read_metadata(meta_path: Path):
    """Return the ``rosbag2_bagfile_information`` of a metadata.yaml (None if unusable).

    An empty, unparsable or foreign file is a damaged part of the bag: a
    :class:`BagRecoveryWarning` says what is wrong (one line) and the bag is read without it.
    """
    try:
        doc = yaml.safe_load(meta_path.read_text('utf-8'))
        why = None
    except yaml.YAMLError as exc:
        mark = getattr(exc, 'problem_mark', None)
        where = f' (line {mark.line + 1}, column {mark.column + 1})' if mark else ''
        why = f'not valid YAML{where}'
    except (OSError, UnicodeDecodeError) as exc:
        why = f'unreadable ({exc})'
    if why is None:
        info = doc.get('rosbag2_bagfile_information') if isinstance(doc, dict) else None
        if doc is None:
            why = 'empty'
        elif not isinstance(info, dict):
            why = 'no rosbag2_bagfile_information mapping'
        elif not isinstance(info.get('relative_file_paths'), list) or not all(
                isinstance(r, str) for r in info['relative_file_paths']):
            why = 'no list of relative_file_paths'
        else:
            return info
    warnings.warn(f'{meta_path} is {why}: reading the .mcap files without it',
                  BagRecoveryWarning, stacklevel=3)
    return None


def _custom_data_of(serialized: str):
    """Return the custom_data (str -> str) of a rosbag2 metadata record (None: none)."""
    try:
        info = yaml.safe_load(serialized)
    except yaml.YAMLError:
        return None
    custom = info.get('custom_data') if isinstance(info, dict) else None
    if isinstance(custom, dict) and all(isinstance(k, str) and isinstance(v, str)
                                        for k, v in custom.items()):
        return dict(custom)
    return None


def _split_index(path: Path):
    stem = path.name.split('.', 1)[0]
    head, _, idx = stem.rpartition('_')
    return (int(idx), head) if idx.isdigit() else (-1, stem)


def read_messages(bag_dir, topics=None) -> Iterator[BagMessage]:
    """Yield ``(topic, msg_type, log_time_ns, data)`` of a bag (see :class:`BagReader`)."""
    yield from BagReader(bag_dir).messages(topics)


# ------------------------------------------------------------------------------ series

class _Batches:
    """Decode one topic's messages in batches as they stream by (bounded raw memory).

    ``add(data)`` keeps at most ``size`` raw messages before decoding them into arrays,
    which go straight into result arrays of ``expected`` rows (metadata's count; grown by
    half when more come); ``result()`` trims them. Every batch must share frame, names and
    layout with the first.
    """

    def __init__(self, topic, decode, expected=None, size=8192):
        self.topic = topic
        self._decode = decode
        self._size = size
        self._raw = []
        self._first = None
        self._out: dict[str, np.ndarray] = {}  # field -> result array
        self._n = 0  # rows filled
        self._expected = max(int(expected or 0), size)
        self.count = 0

    def add(self, data):
        self._raw.append(data)
        self.count += 1
        if len(self._raw) >= self._size:
            self._flush()

    def _flush(self):
        try:
            batch = self._decode(self._raw)
        except ValueError as exc:
            raise ValueError(f'{self.topic}: {exc}') from None
        self._raw = []
        fields = [f.name for f in dataclasses.fields(batch)]
        arrays = [f for f in fields if isinstance(getattr(batch, f), np.ndarray)]
        if self._first is None:
            self._first = batch
            self._out = {f: np.empty((self._expected,) + getattr(batch, f).shape[1:],
                                     dtype=getattr(batch, f).dtype) for f in arrays}
        first = self._first
        if any(getattr(batch, f) != getattr(first, f) for f in fields if f not in arrays) or \
                any(getattr(batch, f).shape[1:] != self._out[f].shape[1:] for f in arrays):
            raise ValueError(f'{self.topic}: the messages from number {self._n} on differ '
                             'from the first in frame_id, names or array lengths')
        k = getattr(batch, arrays[0]).shape[0]
        for f in arrays:
            out = self._out[f]
            if self._n + k > out.shape[0]:
                out = self._out[f] = np.resize(out, (max(self._n + k, out.shape[0] * 3 // 2),)
                                               + out.shape[1:])
            out[self._n:self._n + k] = getattr(batch, f)
        self._n += k

    def result(self):
        if self._raw or self._first is None:
            self._flush()
        assert self._first is not None  # _flush decoded a first batch (empty if no message)
        return dataclasses.replace(self._first, **{
            f: a[:self._n] for f, a in self._out.items()})


def read_series(bag_dir) -> dict:
    """Decode the project topics of a bag into arrays (n samples, m dampers).

    Returns ``t`` ``(n,)`` s and ``t_ns`` ``(n,)`` int64 (ride_height header stamps),
    ``names`` (m-tuple), ``position``, ``velocity`` ``(n, m)``; ``command`` ``(n_c, m)``
    (damping_cmd effort, columns in ``names`` order), ``cmd_stamp_ns`` ``(n_c,)`` int64,
    ``cmd_t`` ``(n_c,)`` s; ``accel_linear``, ``accel_angular`` ``(k, 3)``, ``accel_t``
    ``(k,)`` s, ``accel_stamp_ns`` ``(k,)`` int64; ``complete`` (bool: no file was cut).
    A field that is empty in every message comes out ``(n, 0)``. A bag with valve currents
    (``/suspension/damper_current``, a damper map) also gives ``current`` ``(n_i, m)`` (A,
    columns in ``names`` order); other bags have no such key.
    """
    reader = bag_dir if isinstance(bag_dir, BagReader) else BagReader(bag_dir)
    expected = {TOPIC_RIDE_HEIGHT: JOINT_STATE, TOPIC_DAMPING_CMD: JOINT_STATE,
                TOPIC_BODY_ACCEL: ACCEL_STAMPED}
    if TOPIC_DAMPER_CURRENT in reader.topics:
        expected[TOPIC_DAMPER_CURRENT] = JOINT_STATE
    counts = reader.message_counts()
    decoders = {topic: _Batches(topic, decode, counts.get(topic)) for topic, decode in (
        (TOPIC_RIDE_HEIGHT, decode_joint_state_batch),
        (TOPIC_DAMPING_CMD, decode_joint_state_batch),
        (TOPIC_BODY_ACCEL, decode_accel_stamped_batch),
        (TOPIC_DAMPER_CURRENT, decode_joint_state_batch)) if topic in expected}
    for topic, msg_type, _log, data in reader.messages(tuple(expected)):
        if msg_type != expected[topic]:
            raise ValueError(f'{topic} has type {msg_type}, expected {expected[topic]}')
        decoders[topic].add(data)
    raw = {topic: d.count for topic, d in decoders.items()}
    ride = decoders[TOPIC_RIDE_HEIGHT].result()
    cmd = decoders[TOPIC_DAMPING_CMD].result()
    acc = decoders[TOPIC_BODY_ACCEL].result()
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
    extra = {}
    if TOPIC_DAMPER_CURRENT in decoders:
        cur = decoders[TOPIC_DAMPER_CURRENT].result()
        current = cur.effort if (cur.effort.shape[1] == m and sorted(cur.names)
                                 == sorted(names)) else np.empty((0, m))
        if current.size and cur.names != names:
            current = current[:, [cur.names.index(n) for n in names]]
        extra['current'] = current
    assert reader.stats is not None  # the messages() pass above ran to its end
    return {
        **extra,
        't': ride.stamp_ns / 1e9, 't_ns': ride.stamp_ns, 'names': names,
        'position': ride.position if has_ride else empty_m,
        'velocity': ride.velocity if has_ride else empty_m,
        'command': command, 'cmd_stamp_ns': cmd.stamp_ns, 'cmd_t': cmd.stamp_ns / 1e9,
        'accel_linear': acc.linear, 'accel_angular': acc.angular,
        'accel_t': acc.stamp_ns / 1e9, 'accel_stamp_ns': acc.stamp_ns,
        'complete': all(s.complete for s in reader.stats),
    }


def read_joint_topic(bag_dir, topic):
    """Decode every JointState message of one topic, streaming: ``-> JointStateBatch``.

    None when the bag has no such topic; a topic of another type is a ValueError.
    """
    reader = bag_dir if isinstance(bag_dir, BagReader) else BagReader(bag_dir)
    if topic not in reader.topics:
        return None
    if reader.topics[topic] != JOINT_STATE:
        raise ValueError(f'{topic} has type {reader.topics[topic]}, expected {JOINT_STATE}')
    batches = _Batches(topic, decode_joint_state_batch, reader.message_counts().get(topic))
    for msg in reader.messages((topic,)):
        batches.add(msg.data)
    return batches.result()


def read_diagnostics(bag_dir):
    """Decode the bag's /diagnostics: ``-> (reports, undecodable)``.

    ``reports``: ``[(log_time_ns, stamp_ns, [DiagnosticStatusData])]`` in bag order (empty
    without the topic); ``undecodable``: the count of messages skipped as malformed.
    """
    reader = bag_dir if isinstance(bag_dir, BagReader) else BagReader(bag_dir)
    if reader.topics.get(TOPIC_DIAGNOSTICS) != DIAGNOSTIC_ARRAY:
        return [], 0
    out, bad = [], 0
    for msg in reader.messages((TOPIC_DIAGNOSTICS,)):
        try:
            stamp, statuses = decode_diagnostic_array(msg.data)
        except ValueError:
            bad += 1
            continue
        out.append((msg.log_time_ns, stamp, statuses))
    return out, bad
