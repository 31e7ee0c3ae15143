"""CDR codecs for the project's ROS 2 messages, in pure Python (struct + numpy, no rclpy).

The bytes are exactly what ``rclpy.serialization.serialize_message`` puts on the wire and
rosbag2 stores: XCDR1 little endian (plain CDR), i.e.

- a 4-byte encapsulation header ``00 01 00 00`` (CDR_LE, options 0);
- every primitive aligned to its own size (uint32/int32: 4, float64: 8) *relative to the end
  of that header* (so absolute offset 4 is the origin);
- ``string``: uint32 length including the terminating NUL, the UTF-8 bytes, the NUL;
- ``T[]``: uint32 element count, then the elements; an empty sequence of float64 adds no
  alignment padding after its count (checked against rclpy / Fast CDR);
- ``builtin_interfaces/Time``: int32 ``sec`` + uint32 ``nanosec``.

Here a stamp is one int ``stamp_ns`` (nanoseconds); it is split as
``sec = stamp_ns // 10**9`` (floor, so negative stamps get ``nanosec`` in [0, 1e9) as ROS
requires) and ``sec`` must fit int32.

Padding bytes are written as zeros; rclpy leaves garbage there, so compare decoded fields,
never whole buffers. Decoders accept trailing bytes (rclpy pads the end) and raise
``ValueError`` naming the field for a malformed or truncated buffer.

Messages (shapes are numpy shapes):

- ``sensor_msgs/msg/JointState``: :func:`encode_joint_state`, :func:`decode_joint_state`
  -> :class:`JointStateData` (``position``/``velocity``/``effort``: ``(k,)`` float64, each
  possibly empty, lengths independent as in ROS). For a fixed frame and joint set,
  :class:`JointStateEncoder` precompiles the layout and is the fastest per-sample path.
- ``geometry_msgs/msg/AccelStamped``: :func:`encode_accel_stamped`,
  :func:`decode_accel_stamped` -> :class:`AccelStampedData` (``linear``, ``angular``:
  ``(3,)`` float64).
- ``rosgraph_msgs/msg/Clock``: :func:`encode_clock`, :func:`decode_clock` -> ``stamp_ns``.
- ``diagnostic_msgs/msg/DiagnosticArray``: :func:`decode_diagnostic_array` ->
  ``(stamp_ns, [DiagnosticStatusData])`` (decoding only: the nodes publish them with rclpy).

For analysis, :func:`decode_joint_state_batch` and :func:`decode_accel_stamped_batch` turn n
buffers into ``(n, k)`` arrays in one vectorized pass.

Decoded arrays are fresh, aligned, read-only float64 arrays (the dataclasses are frozen).
"""

from __future__ import annotations

import dataclasses
import operator
import struct

import numpy as np

from damper_control.bag.topics import FRAME_ID, NS_PER_S

__all__ = [
    'AccelStampedBatch', 'AccelStampedData', 'DiagnosticStatusData', 'JointStateBatch',
    'JointStateData', 'decode_diagnostic_array',
    'JointStateEncoder', 'decode_accel_stamped', 'decode_accel_stamped_batch', 'decode_clock',
    'decode_joint_state', 'decode_joint_state_batch', 'encode_accel_stamped', 'encode_clock',
    'encode_joint_state', 'JointLayout', 'read_joint_state', 'split_stamp',
]

CDR_LE_HEADER = b'\x00\x01\x00\x00'

_INT32_MIN = -(2 ** 31)
_INT32_MAX = 2 ** 31 - 1
_ZEROS = bytes(8)
_U32 = struct.Struct('<I')
_TIME = struct.Struct('<iI')
_CLOCK = struct.Struct('<4siI')
_SIX_F8 = struct.Struct('<6d')
_F8 = np.dtype('<f8')
_EMPTY_F8 = np.empty(0, dtype=_F8)
_EMPTY_F8.flags.writeable = False  # shared, immutable


@dataclasses.dataclass(frozen=True, eq=False)
class JointStateData:
    """A decoded ``sensor_msgs/msg/JointState``.

    ``names``: ``(m,)`` joint names; ``position``, ``velocity``, ``effort``: float64 arrays
    ``(k_p,)``, ``(k_v,)``, ``(k_e,)``, each either of length m or empty (ROS convention; not
    enforced on the wire). ``stamp_ns``: header stamp in ns.
    """

    stamp_ns: int
    frame_id: str
    names: tuple[str, ...]
    position: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray


@dataclasses.dataclass(frozen=True, eq=False)
class AccelStampedData:
    """A decoded ``geometry_msgs/msg/AccelStamped``.

    ``linear`` (m/s^2), ``angular`` (rad/s^2): ``(3,)`` float64 (x, y, z); ``stamp_ns``:
    header stamp in ns.
    """

    stamp_ns: int
    frame_id: str
    linear: np.ndarray
    angular: np.ndarray


def split_stamp(stamp_ns) -> tuple[int, int]:
    """Split an int nanosecond stamp into ``(sec, nanosec)`` of builtin_interfaces/Time.

    ``sec`` is the floor of ``stamp_ns / 1e9`` and must fit int32; ``nanosec`` is in
    [0, 1e9). Raises ``TypeError`` for a non-integer stamp (a float would lose ns).
    """
    try:
        ns = operator.index(stamp_ns)
    except TypeError:
        raise TypeError(
            f'stamp_ns must be an int number of nanoseconds, got {type(stamp_ns).__name__}'
        ) from None
    sec, nsec = divmod(ns, NS_PER_S)
    if not _INT32_MIN <= sec <= _INT32_MAX:
        raise ValueError(f'stamp_ns={ns} is outside the int32 seconds range of '
                         'builtin_interfaces/Time')
    return sec, nsec


# ------------------------------------------------------------------------------- encoding

def _string_bytes(value, what: str) -> bytes:
    if not isinstance(value, str):
        raise TypeError(f'{what} must be a str, got {type(value).__name__}')
    if '\x00' in value:
        raise ValueError(f'{what} contains a NUL character, which CDR strings cannot carry')
    try:
        return value.encode('utf-8')
    except UnicodeEncodeError as exc:
        raise ValueError(f'{what} is not encodable as UTF-8: {exc}') from None


def _put_string(buf: bytearray, raw: bytes) -> None:
    """Append a CDR string (4-aligned length incl. NUL, bytes, NUL) to ``buf``."""
    buf += _ZEROS[:(-len(buf)) % 4]  # the origin (offset 4) is 4-aligned itself
    buf += _U32.pack(len(raw) + 1)
    buf += raw
    buf += b'\x00'


def _f8_payload(values, what: str) -> tuple[int, bytes]:
    """``(k,)`` floats -> (k, little-endian float64 bytes)."""
    if type(values) is np.ndarray and values.dtype == _F8 and values.ndim == 1:
        return values.size, values.tobytes()
    try:
        arr = np.asarray(values, dtype=_F8)
    except (TypeError, ValueError) as exc:
        raise ValueError(f'{what} must be a 1-D sequence of floats: {exc}') from None
    if arr.ndim != 1:
        raise ValueError(f'{what} must be 1-D, got shape {arr.shape}')
    return arr.size, arr.tobytes()


def _names_tuple(names) -> tuple:
    if isinstance(names, (str, bytes)):
        raise TypeError('names must be a sequence of str, not a single string')
    return tuple(names)


def _string_block(frame_id: str, names: tuple) -> bytearray:
    """Header-less bytes from offset 8 (after the stamp) through the last name."""
    buf = bytearray(12)  # stands in for encapsulation header + stamp: keeps offsets true
    _put_string(buf, _string_bytes(frame_id, 'frame_id'))
    buf += _ZEROS[:(-len(buf)) % 4]
    buf += _U32.pack(len(names))
    for i, name in enumerate(names):
        _put_string(buf, _string_bytes(name, f'names[{i}]'))
    return buf


def encode_joint_state(stamp_ns, frame_id, names, position=(), velocity=(), effort=()) -> bytes:
    """Serialize a ``sensor_msgs/msg/JointState`` to CDR bytes.

    ``names``: ``(m,)`` str; ``position``, ``velocity``, ``effort``: ``(k,)`` floats each
    (any length, usually m or 0). Returns the wire bytes including the encapsulation header.
    """
    sec, nsec = split_stamp(stamp_ns)
    buf = _string_block(frame_id, _names_tuple(names))
    buf[0:12] = _CLOCK.pack(CDR_LE_HEADER, sec, nsec)
    for what, values in (('position', position), ('velocity', velocity), ('effort', effort)):
        n, raw = _f8_payload(values, what)
        buf += _ZEROS[:(-len(buf)) & 3]
        buf += _U32.pack(n)
        if n:
            buf += _ZEROS[:(4 - len(buf)) & 7]  # 8-aligned relative to the origin 4
            buf += raw
    return bytes(buf)


def joint_state_struct(block_end, sizes, unpack=False):
    """Return the ``struct.Struct`` of a fixed JointState layout.

    ``block_end``: offset where the header, frame id and names end; ``sizes``: the lengths
    of position, velocity and effort. Packing takes (encapsulation, sec, nanosec, the name
    block bytes, then each count and its values); with ``unpack`` the encapsulation and the
    name block are skipped and unpacking yields (sec, nanosec, counts and values).
    """
    fmt = ['<4xiI' if unpack else '<4siI', f'{block_end - 12}{"x" if unpack else "s"}']
    length = block_end
    for n in sizes:
        pad = (-length) % 4
        fmt.append(f'{pad}xI')
        length += pad + 4
        if n:
            pad = (4 - length) % 8  # 8-aligned relative to the CDR origin at offset 4
            fmt.append(f'{pad}x{n}d')
            length += pad + 8 * n
    return struct.Struct(''.join(fmt))


@dataclasses.dataclass(frozen=True)
class JointStateEncoder:
    """A precompiled JointState layout for a fixed frame, joint set and array lengths.

    Built once (e.g. per node), then ``encode(stamp_ns, position, velocity, effort)`` packs
    one message with a single ``struct`` call. ``n_position``, ``n_velocity``, ``n_effort``
    are the array lengths the encoder accepts (``(n_position,)`` etc.); default m for
    position and velocity, 0 for effort. Produces the same bytes as
    :func:`encode_joint_state`.
    """

    frame_id: str
    names: tuple[str, ...]
    n_position: int = -1
    n_velocity: int = -1
    n_effort: int = 0
    _struct: struct.Struct = dataclasses.field(init=False, repr=False, compare=False)
    _block: bytes = dataclasses.field(init=False, repr=False, compare=False)

    def __post_init__(self):
        names = _names_tuple(self.names)
        object.__setattr__(self, 'names', names)
        sizes = []
        for field in ('n_position', 'n_velocity', 'n_effort'):
            n = operator.index(getattr(self, field))
            n = len(names) if n == -1 else n
            if n < 0:
                raise ValueError(f'{field} must be >= 0 (or -1 for len(names)), got {n}')
            object.__setattr__(self, field, n)
            sizes.append(n)
        block = _string_block(self.frame_id, names)
        object.__setattr__(self, '_struct', joint_state_struct(len(block), sizes))
        object.__setattr__(self, '_block', bytes(block[12:]))

    def encode(self, stamp_ns, position=(), velocity=(), effort=()) -> bytes:
        """Serialize one message; arrays must have the lengths given at construction."""
        sec, nsec = split_stamp(stamp_ns)
        args = [CDR_LE_HEADER, sec, nsec, self._block]
        for what, values, n in (('position', position, self.n_position),
                                ('velocity', velocity, self.n_velocity),
                                ('effort', effort, self.n_effort)):
            if len(values) != n:
                raise ValueError(f'{what} has length {len(values)}, this encoder expects {n}')
            args.append(n)
            if n:
                args.extend(values.tolist() if isinstance(values, np.ndarray) else values)
        try:
            return self._struct.pack(*args)
        except struct.error as exc:
            raise ValueError(f'JointState arrays must hold floats: {exc}') from None


def encode_accel_stamped(stamp_ns, frame_id, linear, angular) -> bytes:
    """Serialize a ``geometry_msgs/msg/AccelStamped``; ``linear``, ``angular``: ``(3,)``."""
    sec, nsec = split_stamp(stamp_ns)
    raw = _string_bytes(frame_id, 'frame_id')
    buf = bytearray(_CLOCK.pack(CDR_LE_HEADER, sec, nsec))
    buf += _U32.pack(len(raw) + 1)
    buf += raw
    buf += b'\x00'
    buf += _ZEROS[:(4 - len(buf)) % 8]
    try:
        lx, ly, lz = linear
        ax, ay, az = angular
        buf += _SIX_F8.pack(lx, ly, lz, ax, ay, az)
    except (TypeError, ValueError, struct.error) as exc:
        raise ValueError(f'linear and angular must be 3 floats each: {exc}') from None
    return bytes(buf)


def encode_clock(stamp_ns) -> bytes:
    """Serialize a ``rosgraph_msgs/msg/Clock`` (12 bytes)."""
    sec, nsec = split_stamp(stamp_ns)
    return _CLOCK.pack(CDR_LE_HEADER, sec, nsec)


def encode_diagnostic_array(stamp_ns, statuses, frame_id='') -> bytes:
    """Serialize a ``diagnostic_msgs/msg/DiagnosticArray`` (as decode_diagnostic_array reads).

    ``statuses``: ``[(level, name, message, hardware_id, [(key, value)])]``, level 0 OK ..
    3 STALE.
    """
    sec, nsec = split_stamp(stamp_ns)
    buf = bytearray(CDR_LE_HEADER) + _TIME.pack(sec, nsec)
    _put_string(buf, _string_bytes(frame_id, 'frame_id'))
    buf += _ZEROS[:(-len(buf)) % 4]
    buf += _U32.pack(len(statuses))
    for i, (level, name, message, hardware_id, values) in enumerate(statuses):
        buf.append(int(level) & 0xFF)
        for field, text in (('name', name), ('message', message),
                            ('hardware_id', hardware_id)):
            _put_string(buf, _string_bytes(text, f'status[{i}].{field}'))
        buf += _ZEROS[:(-len(buf)) % 4]
        buf += _U32.pack(len(values))
        for key, value in values:
            _put_string(buf, _string_bytes(key, f'status[{i}] key'))
            _put_string(buf, _string_bytes(value, f'status[{i}] value'))
    return bytes(buf)


# ------------------------------------------------------------------------------- decoding
# The decoders check every bound explicitly (error text is only built on the error path), so a
# short or corrupt buffer gives a ValueError naming the field instead of struct.error/IndexError.

def _check_header(data, what: str) -> int:
    """Validate the encapsulation header; returns ``len(data)``."""
    end = len(data)
    if end < 4:
        raise ValueError(f'{what}: buffer of {end} bytes is shorter than the CDR header')
    if data[0] != 0 or data[1] != 1:
        kind = 'big-endian CDR' if data[1] == 0 and data[0] == 0 else 'this encapsulation'
        raise ValueError(f'{what}: {kind} ({bytes(data[:4]).hex(" ")}) is not supported; '
                         'expected little-endian XCDR1 (00 01 00 00)')
    return end


def _truncated(msg: str, field: str, off: int, size: int, end: int) -> ValueError:
    return ValueError(f'{msg}: truncated CDR buffer: {field} needs {size} bytes at offset '
                      f'{off}, the buffer has {end}')


def _read_string(data, off: int, end: int, msg: str, field: str) -> tuple[str, int]:
    """Read a CDR string whose (4-aligned) length field is at ``off``."""
    if off + 4 > end:
        raise _truncated(msg, field + ' length', off, 4, end)
    n = _U32.unpack_from(data, off)[0]
    off += 4
    if n == 0:  # not written by ROS, but harmless: an empty string without its NUL
        return '', off
    stop = off + n
    if stop > end:
        raise _truncated(msg, field, off, n, end)
    if data[stop - 1] != 0:
        raise ValueError(f'{msg}: {field} is not a NUL-terminated CDR string')
    try:
        return str(data[off:stop - 1], 'utf-8'), stop
    except UnicodeDecodeError as exc:
        raise ValueError(f'{msg}: {field} is not valid UTF-8 ({exc})') from None


def _read_f8_seq(data, off: int, end: int, field: str) -> tuple[np.ndarray, int]:
    off += (-off) & 3
    if off + 4 > end:
        raise _truncated('JointState', field + ' count', off, 4, end)
    n = _U32.unpack_from(data, off)[0]
    if n == 0:
        return _EMPTY_F8, off + 4
    off += 4
    off += (4 - off) & 7
    if off + 8 * n > end:
        raise _truncated('JointState', f'{field} ({n} float64)', off, 8 * n, end)
    arr = np.frombuffer(data, dtype=_F8, count=n, offset=off).copy()
    arr.flags.writeable = False
    return arr, off + 8 * n


def _as_bytes_view(data):
    if isinstance(data, (bytes, bytearray)):
        return data
    try:
        view = memoryview(data)
    except TypeError:
        raise TypeError(f'expected a bytes-like object, got {type(data).__name__}') from None
    return view if view.format == 'B' and view.ndim == 1 else view.cast('B')


def decode_joint_state(data) -> JointStateData:
    """Deserialize CDR bytes of a ``sensor_msgs/msg/JointState``."""
    data = _as_bytes_view(data)
    end = _check_header(data, 'JointState')
    unpack_u32 = _U32.unpack_from
    try:
        if end < 16:
            raise _truncated('JointState', 'header.stamp', 4, 8, end)
        sec, nsec = _TIME.unpack_from(data, 4)
        frame_id, off = _read_string(data, 12, end, 'JointState', 'header.frame_id')
        off += (-off) & 3
        if off + 4 > end:
            raise _truncated('JointState', 'name count', off, 4, end)
        n_names = unpack_u32(data, off)[0]
        off += 4
        if 4 * n_names > end - off:
            raise _truncated('JointState', f'{n_names} names', off, 4 * n_names, end)
        names = []
        for i in range(n_names):  # _read_string, inlined: this loop is the hot part
            off += (-off) & 3
            if off + 4 > end:
                raise _truncated('JointState', f'name[{i}] length', off, 4, end)
            n = unpack_u32(data, off)[0]
            off += 4
            if n == 0:
                names.append('')
                continue
            stop = off + n
            if stop > end:
                raise _truncated('JointState', f'name[{i}]', off, n, end)
            if data[stop - 1] != 0:
                raise ValueError(f'JointState: name[{i}] is not a NUL-terminated CDR string')
            try:
                names.append(str(data[off:stop - 1], 'utf-8'))
            except UnicodeDecodeError as exc:
                raise ValueError(f'JointState: name[{i}] is not valid UTF-8 ({exc})') from None
            off = stop
        spans: list[tuple[int, int] | None] = []
        for field in ('position', 'velocity', 'effort'):
            off += (-off) & 3
            if off + 4 > end:
                raise _truncated('JointState', field + ' count', off, 4, end)
            n = unpack_u32(data, off)[0]
            off += 4
            if n:
                off += (4 - off) & 7
                if 8 * n > end - off:
                    raise _truncated('JointState', f'{field} ({n} float64)', off, 8 * n, end)
                spans.append((off, n))
                off += 8 * n
            else:
                spans.append(None)
        # Every float64 array starts on the same 8-byte grid (origin 4): copy the grid once.
        first = next((sp[0] for sp in spans if sp), None)
        if first is None:
            position = velocity = effort = _EMPTY_F8
        else:
            grid = np.frombuffer(data, dtype=_F8, count=(off - first) // 8, offset=first).copy()
            grid.flags.writeable = False
            position, velocity, effort = (
                grid[(sp[0] - first) // 8:(sp[0] - first) // 8 + sp[1]] if sp else _EMPTY_F8
                for sp in spans)
    except (struct.error, IndexError) as exc:  # not expected: bounds are checked above
        raise ValueError(f'malformed JointState CDR buffer: {exc}') from None
    return JointStateData(sec * NS_PER_S + nsec, frame_id, tuple(names),
                          position, velocity, effort)


def decode_accel_stamped(data) -> AccelStampedData:
    """Deserialize CDR bytes of a ``geometry_msgs/msg/AccelStamped``."""
    data = _as_bytes_view(data)
    end = _check_header(data, 'AccelStamped')
    try:
        if end < 16:
            raise _truncated('AccelStamped', 'header.stamp', 4, 8, end)
        sec, nsec = _TIME.unpack_from(data, 4)
        frame_id, off = _read_string(data, 12, end, 'AccelStamped', 'header.frame_id')
        off += (4 - off) & 7
        if off + 48 > end:
            raise _truncated('AccelStamped', 'accel (6 float64)', off, 48, end)
        both = np.frombuffer(data, dtype=_F8, count=6, offset=off).copy()
    except (struct.error, IndexError) as exc:  # not expected: bounds are checked above
        raise ValueError(f'malformed AccelStamped CDR buffer: {exc}') from None
    both.flags.writeable = False
    return AccelStampedData(sec * NS_PER_S + nsec, frame_id, both[:3], both[3:])


def decode_clock(data) -> int:
    """Deserialize CDR bytes of a ``rosgraph_msgs/msg/Clock``; returns ``stamp_ns``."""
    data = _as_bytes_view(data)
    end = _check_header(data, 'Clock')
    if end < 12:
        raise _truncated('Clock', 'clock', 4, 8, end)
    sec, nsec = _TIME.unpack_from(data, 4)
    return sec * NS_PER_S + nsec


@dataclasses.dataclass(frozen=True)
class DiagnosticStatusData:
    """One ``diagnostic_msgs/msg/DiagnosticStatus``: level (0 OK .. 3 STALE), texts, values.

    ``values``: the KeyValue pairs as a tuple of ``(key, value)`` strings, in order.
    """

    level: int
    name: str
    message: str
    hardware_id: str
    values: tuple

    def value(self, key, default=None):
        """Return the value of ``key`` (the last one if repeated), else ``default``."""
        for k, v in reversed(self.values):
            if k == key:
                return v
        return default


def decode_diagnostic_array(data) -> tuple[int, list]:
    """Deserialize a ``diagnostic_msgs/msg/DiagnosticArray``: ``-> (stamp_ns, [status])``.

    Layout: Header (stamp, frame_id), then ``DiagnosticStatus[]``, each ``byte level``,
    strings ``name``, ``message``, ``hardware_id`` and ``KeyValue[] values`` (strings
    ``key``, ``value``).
    """
    data = _as_bytes_view(data)
    end = _check_header(data, 'DiagnosticArray')
    what = 'DiagnosticArray'
    try:
        if end < 16:
            raise _truncated(what, 'header.stamp', 4, 8, end)
        sec, nsec = _TIME.unpack_from(data, 4)
        _, off = _read_string(data, 12, end, what, 'header.frame_id')

        def count(off, field, least):
            off += (-off) & 3
            if off + 4 > end:
                raise _truncated(what, field + ' count', off, 4, end)
            n = _U32.unpack_from(data, off)[0]
            if least * n > end - off - 4:  # each element takes at least ``least`` bytes
                raise _truncated(what, f'{n} {field}', off + 4, least * n, end)
            return n, off + 4

        def string(off, field):
            off += (-off) & 3
            return _read_string(data, off, end, what, field)
        n_status, off = count(off, 'status', 17)
        out = []
        for i in range(n_status):
            if off >= end:
                raise _truncated(what, f'status[{i}].level', off, 1, end)
            level = data[off]
            off += 1
            name, off = string(off, f'status[{i}].name')
            message, off = string(off, f'status[{i}].message')
            hardware_id, off = string(off, f'status[{i}].hardware_id')
            n_kv, off = count(off, f'status[{i}].values', 8)
            pairs = []
            for j in range(n_kv):
                key, off = string(off, f'status[{i}].values[{j}].key')
                val, off = string(off, f'status[{i}].values[{j}].value')
                pairs.append((key, val))
            out.append(DiagnosticStatusData(int(level), name, message, hardware_id, tuple(pairs)))
    except (struct.error, IndexError) as exc:  # not expected: bounds are checked above
        raise ValueError(f'malformed DiagnosticArray CDR buffer: {exc}') from None
    return sec * NS_PER_S + nsec, out


# -------------------------------------------------------------------------- batch decoding

@dataclasses.dataclass(frozen=True, eq=False)
class JointStateBatch:
    """n JointState messages sharing frame, names and array lengths, as arrays.

    ``stamp_ns``: ``(n,)`` int64; ``names``: m-tuple; ``position``: ``(n, k_p)``,
    ``velocity``: ``(n, k_v)``, ``effort``: ``(n, k_e)`` float64 (k = m or 0).
    """

    stamp_ns: np.ndarray
    frame_id: str
    names: tuple[str, ...]
    position: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray


@dataclasses.dataclass(frozen=True, eq=False)
class AccelStampedBatch:
    """n AccelStamped messages as arrays.

    ``stamp_ns``: ``(n,)`` int64; ``linear``, ``angular``: ``(n, 3)`` float64; ``frame_id``
    of the first message ('' if n = 0).
    """

    stamp_ns: np.ndarray
    frame_id: str
    linear: np.ndarray
    angular: np.ndarray


def _rows(datas, length: int):
    """``(n, length)`` uint8 view of equal-length buffers, or None if lengths differ."""
    if any(len(d) != length for d in datas):
        return None
    return np.frombuffer(b''.join(datas), dtype=np.uint8).reshape(len(datas), length)


def _stamps(rows: np.ndarray) -> np.ndarray:
    sec = rows[:, 4:8].copy().view('<i4')[:, 0].astype(np.int64)
    nsec = rows[:, 8:12].copy().view('<u4')[:, 0].astype(np.int64)
    return sec * NS_PER_S + nsec


def _fixed_rows(datas, template: bytes, float_spans):
    """Rows of ``datas`` if each equals ``template`` outside the stamp and float spans."""
    rows = _rows(datas, len(template))
    if rows is None:
        return None
    mask = np.ones(len(template), dtype=bool)
    mask[4:12] = False
    for off, k in float_spans:
        mask[off:off + 8 * k] = False
    tpl = np.frombuffer(template, dtype=np.uint8)
    return rows if np.array_equal(rows[:, mask], np.broadcast_to(tpl[mask], rows[:, mask].shape)) \
        else None


def _float_block(rows: np.ndarray, off: int, k: int) -> np.ndarray:
    return rows[:, off:off + 8 * k].copy().view(_F8)


def decode_joint_state_batch(datas) -> JointStateBatch:
    """Decode many JointState buffers at once: ``n`` buffers -> arrays ``(n, k)``.

    All messages must share frame_id, names and array lengths (ValueError naming the first
    one that differs). Buffers laid out exactly as this module encodes them are decoded in
    one vectorized pass; others (e.g. rclpy's, with garbage padding) one by one.
    """
    datas = [_as_bytes_view(d) for d in datas]
    if not datas:
        empty = np.empty((0, 0))
        return JointStateBatch(np.empty(0, dtype=np.int64), '', (), empty, empty, empty)
    first = decode_joint_state(datas[0])
    sizes = (first.position.size, first.velocity.size, first.effort.size)
    template = encode_joint_state(0, first.frame_id, first.names, *(np.zeros(k) for k in sizes))
    spans, length = [], len(_string_block(first.frame_id, first.names))
    for k in sizes:
        length += (-length) & 3
        length += 4
        if k:
            length += (4 - length) & 7
        spans.append((length, k))
        length += 8 * k
    rows = _fixed_rows(datas, template, spans)
    if rows is not None:
        pos, vel, eff = (_float_block(rows, off, k) for off, k in spans)
        stamps = _stamps(rows)
    else:
        msgs = [first] + [decode_joint_state(d) for d in datas[1:]]
        for i, m in enumerate(msgs):
            if (m.frame_id, m.names) != (first.frame_id, first.names) or \
                    (m.position.size, m.velocity.size, m.effort.size) != sizes:
                raise ValueError(
                    f'JointState message {i} differs from message 0 in frame_id, names or '
                    f'array lengths ({m.frame_id!r}, {m.names}, {m.position.size}/'
                    f'{m.velocity.size}/{m.effort.size} vs {first.frame_id!r}, {first.names}, '
                    f'{sizes[0]}/{sizes[1]}/{sizes[2]})')
        pos, vel, eff = (np.array([getattr(m, f) for m in msgs]).reshape(len(msgs), k)
                         for f, k in zip(('position', 'velocity', 'effort'), sizes))
        stamps = np.array([m.stamp_ns for m in msgs], dtype=np.int64)
    return JointStateBatch(stamps, first.frame_id, first.names, pos, vel, eff)


def decode_accel_stamped_batch(datas) -> AccelStampedBatch:
    """Decode many AccelStamped buffers: ``n`` buffers -> ``(n, 3)`` linear and angular."""
    datas = [_as_bytes_view(d) for d in datas]
    if not datas:
        return AccelStampedBatch(np.empty(0, dtype=np.int64), '', np.empty((0, 3)),
                                 np.empty((0, 3)))
    first = decode_accel_stamped(datas[0])
    template = encode_accel_stamped(0, first.frame_id, (0, 0, 0), (0, 0, 0))
    rows = _fixed_rows(datas, template, [(len(template) - 48, 6)])
    if rows is not None:
        both = _float_block(rows, len(template) - 48, 6)
        stamps = _stamps(rows)
    else:
        msgs = [first] + [decode_accel_stamped(d) for d in datas[1:]]
        both = np.array([np.concatenate((m.linear, m.angular)) for m in msgs])
        stamps = np.array([m.stamp_ns for m in msgs], dtype=np.int64)
    return AccelStampedBatch(stamps, first.frame_id, both[:, :3].copy(), both[:, 3:].copy())


# -------------------------------------------------------------------- raw JointState

class JointLayout:
    """One fixed serialized JointState layout: frame, names and the three array lengths.

    ``encode(stamp_ns, position, velocity, effort)`` -> bytes; ``unpack(data)`` -> a tuple
    ``(stamp_ns, floats)`` with the position, velocity and effort values concatenated
    (``(n_position + n_velocity + n_effort,)``), or None when ``data`` is not this layout
    (other names, frame or lengths: use :func:`read_joint_state`). ``n_* = -1`` means m.
    """

    __slots__ = ('names', 'frame_id', 'n_position', 'n_velocity', 'n_effort', 'size',
                 '_encoder', '_struct', '_block', '_segments', '_counts')

    def __init__(self, names, n_position=-1, n_velocity=-1, n_effort=0, frame_id=FRAME_ID):
        self._encoder = JointStateEncoder(frame_id, tuple(names), n_position, n_velocity,
                                          n_effort)
        enc = self._encoder
        self.names = enc.names
        self.frame_id = frame_id
        self.n_position, self.n_velocity, self.n_effort = (enc.n_position, enc.n_velocity,
                                                           enc.n_effort)
        sizes = (self.n_position, self.n_velocity, self.n_effort)
        # The names block as the codec writes it: serialize once, then cut at the first count.
        probe = encode_joint_state(0, frame_id, self.names)
        block_end = _names_block_end(frame_id, self.names)
        self._block = probe[12:block_end]
        # The same block without its alignment padding, which other writers need not zero
        # (rclpy's serializer leaves bytes there): tried when the whole block differs.
        self._segments = tuple((off, probe[off:end])
                               for off, end in _names_segments(frame_id, self.names))
        self._struct = joint_state_struct(block_end, sizes, unpack=True)
        self.size = self._struct.size
        self._counts = sizes

    def encode(self, stamp, position=(), velocity=(), effort=()):
        """Serialize one message (arrays of the layout's lengths) to CDR bytes."""
        return self._encoder.encode(stamp, position, velocity, effort)

    def unpack(self, data):
        """``bytes -> (stamp_ns, values tuple)`` or None if the layout differs."""
        if len(data) < self.size:
            return None
        if not data.startswith(self._block, 12):
            for off, seg in self._segments:
                if not data.startswith(seg, off):
                    return None
        vals = self._struct.unpack_from(data)
        np_, nv, ne = self._counts
        if vals[2] != np_ or vals[3 + np_] != nv or vals[4 + np_ + nv] != ne:
            return None
        return (vals[0] * NS_PER_S + vals[1],
                vals[3:3 + np_] + vals[4 + np_:4 + np_ + nv] + vals[5 + np_ + nv:])


def _names_segments(frame_id, names):
    """Return the ``(start, end)`` byte spans of the frame id, name count and names.

    CDR rules, after the 4-byte header and the 8-byte stamp: each string is a uint32 length
    (4-aligned), its bytes and a NUL; the name count is a 4-aligned uint32. The gaps
    between the spans are alignment padding.
    """
    spans = []
    end = 12
    for s in (frame_id, None) + tuple(names):
        end += (-end) % 4
        start = end
        end += 4 if s is None else 4 + len(s.encode('utf-8')) + 1
        spans.append((start, end))
    return spans


def _names_block_end(frame_id, names):
    """Return the offset where a JointState's frame id and name strings end (CDR rules)."""
    return _names_segments(frame_id, names)[-1][1]


def read_joint_state(data, names):
    """General decoder: serialized JointState -> ``(stamp_ns, position, velocity, effort)``.

    Each array is ``(m,)`` in the order of ``names`` (m,), or None when the message leaves it
    empty. Raises ValueError naming the problem (a name missing, a length mismatch, bad CDR).
    """
    msg = decode_joint_state(data)
    index = {n: i for i, n in enumerate(msg.names)}
    try:
        order = [index[n] for n in names]
    except KeyError as exc:
        raise ValueError(f'JointState lacks joint {exc.args[0]!r} (has {list(msg.names)})') \
            from None
    out: list[np.ndarray | None] = []
    for field in ('position', 'velocity', 'effort'):
        arr = getattr(msg, field)
        if arr.size == 0:
            out.append(None)
        elif arr.size != len(msg.names):
            raise ValueError(f'JointState {field} has {arr.size} values for '
                             f'{len(msg.names)} names')
        else:
            out.append(arr[order])
    return (msg.stamp_ns, *out)
