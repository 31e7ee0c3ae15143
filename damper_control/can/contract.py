"""The wire contract as data: a DBC and a signal map, loaded and checked (ROS-free).

A *signal map* (YAML, format in docs/can.md; the shipped one is ``config/can/damper_fd.yaml``
for ``config/can/damper_fd.dbc``) says which DBC message and signal feeds which topic field:

- ``dbc`` (relative to the map), ``bus`` (bitrate, data_bitrate for CAN FD, extended),
  ``rate`` (Hz, the sample rate), ``load_limit``, ``timeout_periods``;
- ``messages``: per message its ``period`` (``sample`` or seconds), ``direction`` (rx/tx)
  and ``e2e`` protection (``profile`` P05 / P11 / none, ``data_id``, ``offset`` bytes,
  ``max_delta``, ``nibble``; ``state_machine``: :class:`~damper_control.can.e2e.SmConfig`
  values), optionally ``secoc`` (``data_id``, ``window``: the message is authenticated,
  :mod:`damper_control.can.secoc`; CAN FD only);
- ``corners``: per corner (FL, FR, ... or any names) its fields ``position``, ``velocity``,
  ``fault``, ``current``, ``coefficient``, ``measured_current``, ``stage`` (the
  controller's fail-safe stage); and the vehicle-wide fields ``stamp``, ``setpoint_stamp``,
  ``body_accel`` (heave, roll, pitch), ``vehicle_speed``, ``mode``, ``ecu_state``, ``dtc``,
  ``controller_mode``, ``controller_faults``; the production split's ``road_class``,
  ``curve_version``, ``active_curve`` and ``curve_segment`` (the name of the 64-byte CAN
  FD message that carries a curve, :mod:`damper_control.can.curve_link`). A field is
  ``Message.Signal`` or ``{signal, scale, offset, invalid: [raw...], absent: raw, range:
  [lo, hi]}``: the SI value is the DBC physical value times ``scale`` plus ``offset``.

:func:`load` checks everything it can before anything runs, and raises
:class:`ContractError` (a ValueError) with one line naming the file, the map's key, the
message and the signal: a DBC that does not parse (cantools' strict mode: also overlapping
signals), a message or signal the DBC lacks, a signal over the E2E header, a signal that
cannot hold its field's range, a message too long for the bus, and a schedule over the
load limit or past a deadline (the response-time analysis of
:mod:`damper_control.can.timing`).
"""

from dataclasses import dataclass
import math
import os
from types import MappingProxyType
from typing import NoReturn, Optional

import cantools
import yaml

from damper_control.can import e2e, timing

CORNER_FIELDS = ('position', 'velocity', 'fault', 'current', 'coefficient',
                 'measured_current', 'stage')
GLOBAL_FIELDS = ('stamp', 'setpoint_stamp', 'vehicle_speed', 'mode', 'ecu_state', 'dtc',
                 'controller_mode', 'controller_faults', 'road_class', 'curve_version',
                 'active_curve')
BODY_FIELDS = ('heave', 'roll', 'pitch')
# The SI range a field must hold unless the map gives one (m, m/s, A, N s/m, m/s^2).
DEFAULT_RANGES = MappingProxyType({
    'position': (-0.1, 0.1), 'velocity': (-2.0, 2.0), 'current': (0.0, 2.0),
    'measured_current': (0.0, 2.0), 'coefficient': (0.0, 5000.0),
    'vehicle_speed': (0.0, 70.0), 'heave': (-20.0, 20.0), 'roll': (-20.0, 20.0),
    'pitch': (-20.0, 20.0)})
_TOP_KEYS = {'version', 'dbc', 'bus', 'rate', 'load_limit', 'timeout_periods', 'messages',
             'corners', 'body_accel', 'curve_segment'} | set(GLOBAL_FIELDS)


class ContractError(ValueError):
    """A DBC or signal map that cannot be used: the message names file, key and signal."""


@dataclass(frozen=True)
class SignalRef:
    """One field's signal: message, signal, SI scale and offset, invalid / absent raws."""

    key: str
    message: str
    signal: str
    scale: float = 1.0
    offset: float = 0.0
    invalid: tuple = ()
    absent: Optional[int] = None

    def to_si(self, phys):
        """Return the SI value of a DBC physical value."""
        return phys * self.scale + self.offset

    def to_phys(self, si):
        """Return the DBC physical value of an SI value."""
        return (si - self.offset) / self.scale


@dataclass(frozen=True)
class SecocSpec:
    """A message's SecOC authentication (:mod:`damper_control.can.secoc`)."""

    data_id: int
    window: int = 16


@dataclass(frozen=True)
class MessageSpec:
    """One message of the schedule: identifier, length, period (s), protection.

    ``length``: the DBC message's bytes (the authentic PDU under SecOC); ``secoc``: its
    authentication or None; :attr:`wire_length`: the bytes on the bus.
    """

    name: str
    frame_id: int
    length: int
    period: float
    direction: str
    profile: e2e.Profile
    sm: e2e.SmConfig
    is_fd: bool
    extended: bool
    secoc: Optional[SecocSpec] = None

    @property
    def wire_length(self):
        """Return the frame's payload bytes: the PDU, plus FV and MAC under SecOC (FD)."""
        if self.secoc is None:
            return self.length
        from damper_control.can.secoc import OVERHEAD
        return timing.fd_length(self.length + OVERHEAD)


@dataclass(frozen=True)
class Contract:
    """A loaded DBC and signal map (see the module docstring)."""

    path: str
    dbc_path: str
    db: object
    bus: timing.Bus
    rate: float
    load_limit: float
    timeout_periods: float
    messages: MappingProxyType
    corners: MappingProxyType          # corner -> {field: SignalRef}
    fields: MappingProxyType           # global field / body_accel axis -> SignalRef
    by_id: MappingProxyType            # frame id -> MessageSpec
    curve_segment: Optional[str] = None  # the message of a curve's segments (the split)

    @property
    def period(self):
        """Return the sample period in s (1 / rate)."""
        return 1.0 / self.rate

    def frames(self, rate=None):
        """Return the schedule as :class:`~damper_control.can.timing.Frame` at ``rate`` (Hz).

        Messages with ``period: sample`` take the sample period, the others keep theirs.
        """
        rate = self.rate if rate is None else rate
        out = []
        for m in self.messages.values():
            period = 1.0 / rate if math.isnan(m.period) else m.period
            out.append(timing.Frame(m.name, m.frame_id, m.wire_length, period))
        return out

    def timing(self, rate=None):
        """Return the response-time analysis of the schedule at ``rate`` (Hz)."""
        return timing.response_times(self.bus, self.frames(rate))

    def max_rate(self, load_limit=None):
        """Return the highest sample rate (Hz) within the load limit and the deadlines."""
        limit = self.load_limit if load_limit is None else load_limit
        return timing.max_rate(self.bus, self.frames, limit)


def _fail(path, key, text) -> NoReturn:
    raise ContractError(f'{path}: {key}: {text}')


def _number(path, key, v, lo=None, hi=None, integer=False):
    ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
    if ok and integer:
        ok = float(v).is_integer()
    if not ok or (lo is not None and v < lo) or (hi is not None and v > hi):
        rng = f' in [{lo}, {hi}]' if lo is not None or hi is not None else ''
        _fail(path, key, f'expected a {"whole " if integer else ""}number{rng}, got {v!r}')
    return int(v) if integer else float(v)


def _load_dbc(map_path, dbc):
    if not isinstance(dbc, str) or not dbc:
        _fail(map_path, 'dbc', f'expected a file name, got {dbc!r}')
    path = os.path.join(os.path.dirname(os.path.abspath(map_path)), dbc)
    try:
        db = cantools.database.load_file(path, database_format='dbc', strict=True)
    except OSError as exc:
        _fail(map_path, 'dbc', f'cannot read {path}: {exc.strerror or exc}')
    except Exception as exc:  # cantools raises its own errors and others on a bad file
        text = ' '.join(str(exc).split())
        raise ContractError(f'{path}: cannot parse the DBC: {text}') from None
    return path, db


def _message(db, map_path, dbc_path, key, name):
    try:
        return db.get_message_by_name(name)
    except KeyError:
        _fail(map_path, key, f'message {name!r} is not in {dbc_path}')


def _profile(map_path, key, spec, msg):
    spec = {} if spec is None else spec
    if not isinstance(spec, dict):
        _fail(map_path, key, f'expected a mapping, got {spec!r}')
    unknown = set(spec) - {'profile', 'data_id', 'offset', 'max_delta', 'nibble',
                           'state_machine'}
    if unknown:
        _fail(map_path, key, f'unknown keys {sorted(unknown)}')
    name = spec.get('profile', 'none')
    try:
        profile = e2e.Profile(str(name), int(spec.get('data_id', 0)), int(spec.get('offset', 0)),
                              int(spec.get('max_delta', 2)), bool(spec.get('nibble', False)))
        sm = e2e.SmConfig(**(spec.get('state_machine') or {}))
    except (TypeError, ValueError) as exc:
        _fail(map_path, key, str(exc))
    if profile.offset + profile.header_bytes > msg.length:
        _fail(map_path, key, f'the {name} header does not fit message {msg.name!r} '
              f'({msg.length} bytes)')
    return profile, sm


def _signal_bits(sig):
    """Return the set of payload bit positions (byte * 8 + bit, LSB 0) a signal takes."""
    bits = set()
    if sig.byte_order == 'little_endian':
        for k in range(sig.length):
            bits.add(sig.start + k)
    else:  # big endian (Motorola): walk from the MSB at start down
        pos = sig.start
        for _ in range(sig.length):
            bits.add(pos)
            pos = pos - 1 if pos % 8 else pos + 15
    return bits


def _raw_range(sig):
    if sig.is_float:
        return -math.inf, math.inf
    if sig.is_signed:
        return -(1 << (sig.length - 1)), (1 << (sig.length - 1)) - 1
    return 0, (1 << sig.length) - 1


def _signal_ref(ctx, key, spec, kind):
    map_path, db, dbc_path, messages = ctx
    if isinstance(spec, str):
        spec = {'signal': spec}
    if not isinstance(spec, dict) or 'signal' not in spec:
        _fail(map_path, key, f"expected 'Message.Signal' or a mapping with 'signal', got "
              f'{spec!r}')
    unknown = set(spec) - {'signal', 'scale', 'offset', 'invalid', 'absent', 'range'}
    if unknown:
        _fail(map_path, key, f'unknown keys {sorted(unknown)}')
    ref = spec['signal']
    if not isinstance(ref, str) or ref.count('.') != 1:
        _fail(map_path, key, f"expected 'Message.Signal', got {ref!r}")
    mname, sname = ref.split('.')
    if mname not in messages:
        _fail(map_path, key, f'message {mname!r} has no entry under messages')
    msg = _message(db, map_path, dbc_path, key, mname)
    try:
        sig = msg.get_signal_by_name(sname)
    except KeyError:
        _fail(map_path, key, f'signal {sname!r} is not in message {mname!r} of {dbc_path}')
    scale = _number(map_path, key + '.scale', spec.get('scale', 1.0))
    if scale == 0:
        _fail(map_path, key + '.scale', 'must not be 0')
    offset = _number(map_path, key + '.offset', spec.get('offset', 0.0))
    invalid = spec.get('invalid', ())
    if isinstance(invalid, int):
        invalid = (invalid,)
    raw_lo, raw_hi = _raw_range(sig)
    special = list(invalid) + ([spec['absent']] if spec.get('absent') is not None else [])
    for v in special:
        if not isinstance(v, int) or isinstance(v, bool) or not raw_lo <= v <= raw_hi:
            _fail(map_path, key, f'invalid/absent raw value {v!r} of {mname}.{sname} is not '
                  f'a raw value of its {sig.length} bits')
    profile = messages[mname].profile
    if profile.header_bits() & _signal_bits(sig):
        _fail(map_path, key, f'signal {mname}.{sname} overlaps the {profile.name} header')
    rng = spec.get('range', DEFAULT_RANGES.get(kind))
    if rng is not None and not sig.is_float:
        if (not isinstance(rng, (list, tuple)) or len(rng) != 2
                or not all(isinstance(v, (int, float)) for v in rng) or not rng[0] <= rng[1]):
            _fail(map_path, key + '.range', f'expected [lo, hi], got {rng!r}')
        # what the raw values that are neither invalid nor absent can carry, in SI
        lo_raw, hi_raw = raw_lo, raw_hi
        while lo_raw in special and lo_raw < hi_raw:  # bounded by the special values
            lo_raw += 1
        while hi_raw in special and hi_raw > lo_raw:
            hi_raw -= 1
        ends = [(r * sig.scale + sig.offset) * scale + offset for r in (lo_raw, hi_raw)]
        lo_si, hi_si = min(ends), max(ends)
        step = abs(sig.scale * scale)
        if rng[0] < lo_si - 0.5 * step or rng[1] > hi_si + 0.5 * step:
            _fail(map_path, key, f'signal {mname}.{sname} ({sig.length} bits, scale '
                  f'{sig.scale:g}) holds [{lo_si:.6g}, {hi_si:.6g}], not the range '
                  f'[{rng[0]:g}, {rng[1]:g}]')
    return SignalRef(key, mname, sname, scale, offset, tuple(int(v) for v in invalid),
                     None if spec.get('absent') is None else int(spec['absent']))


def _message_spec(path, db, dbc_path, bus, name, spec):
    """Return the checked :class:`MessageSpec` of one ``messages`` entry of a map."""
    key = f'messages.{name}'
    if not isinstance(spec, dict):
        _fail(path, key, f'expected a mapping, got {spec!r}')
    msg = _message(db, path, dbc_path, key, name)
    if msg.is_fd and not bus.fd:
        _fail(path, key, f'message {name!r} is a CAN FD frame, the bus is classic')
    if msg.length > (64 if bus.fd else 8):
        _fail(path, key, f'message {name!r} has {msg.length} bytes: too long for the bus')
    if bool(msg.is_extended_frame) != bus.extended:
        _fail(path, key, f'message {name!r} has a {"29" if msg.is_extended_frame else "11"}'
              f'-bit identifier, the bus is {"29" if bus.extended else "11"}-bit')
    period = spec.get('period', 'sample')
    period = math.nan if period == 'sample' else _number(path, key + '.period', period,
                                                         1e-5, 3600.0)
    direction = spec.get('direction', 'rx')
    if direction not in ('rx', 'tx'):
        _fail(path, key + '.direction', f"expected 'rx' or 'tx', got {direction!r}")
    profile, sm = _profile(path, key + '.e2e', spec.get('e2e'), msg)
    sec = _secoc(path, key + '.secoc', spec.get('secoc'), msg, bus)
    return MessageSpec(name, msg.frame_id, msg.length, period, direction,
                       profile, sm, bool(msg.is_fd), bool(msg.is_extended_frame), sec)


def _secoc(path, key, spec, msg, bus):
    """Return the checked SecOC spec of a message (None: not authenticated)."""
    if spec is None:
        return None
    from damper_control.can.secoc import OVERHEAD
    if not isinstance(spec, dict) or set(spec) - {'data_id', 'window'} or 'data_id' not in spec:
        _fail(path, key, f'expected a mapping of data_id (and window), got {spec!r}')
    if not (bus.fd and msg.is_fd):
        _fail(path, key, f'message {msg.name!r}: SecOC adds {OVERHEAD} bytes: CAN FD only')
    if msg.length + OVERHEAD > 64:
        _fail(path, key, f'message {msg.name!r} ({msg.length} bytes) has no room for the '
              f'{OVERHEAD} bytes of SecOC in 64')
    return SecocSpec(_number(path, key + '.data_id', spec['data_id'], 0, 0xFFFF, True),
                     _number(path, key + '.window', spec.get('window', 16), 1, 255, True))


def _corner(ctx, corner, fields):
    """Return the checked signal references of one ``corners`` entry (field -> SignalRef)."""
    path = ctx[0]
    if not isinstance(fields, dict) or 'position' not in fields:
        _fail(path, f'corners.{corner}', 'expected a mapping with at least position')
    unknown = set(fields) - set(CORNER_FIELDS)
    if unknown:
        _fail(path, f'corners.{corner}', f'unknown fields {sorted(unknown)}')
    return MappingProxyType({
        f: _signal_ref(ctx, f'corners.{corner}.{f}', s, f) for f, s in fields.items()})


def load(path, rate=None):
    """Load and check a signal map and its DBC; return a :class:`Contract`.

    ``rate`` (Hz) overrides the map's sample rate (the schedule is checked at it).
    Raises :class:`ContractError` with one line naming what is wrong.
    """
    path = os.fspath(path)
    try:
        with open(path, encoding='utf-8') as fh:
            doc = yaml.safe_load(fh)
    except OSError as exc:
        raise ContractError(f'{path}: cannot read: {exc.strerror or exc}') from None
    except yaml.YAMLError as exc:
        raise ContractError(f'{path}: not YAML: {" ".join(str(exc).split())}') from None
    if not isinstance(doc, dict):
        raise ContractError(f'{path}: expected a mapping at the top, got {type(doc).__name__}')
    unknown = set(doc) - _TOP_KEYS
    if unknown:
        _fail(path, 'top level', f'unknown keys {sorted(unknown)}')
    if doc.get('version', 1) != 1:
        _fail(path, 'version', f'expected 1, got {doc.get("version")!r}')
    dbc_path, db = _load_dbc(path, doc.get('dbc'))
    bus_doc = doc.get('bus') or {}
    if not isinstance(bus_doc, dict) or set(bus_doc) - {'bitrate', 'data_bitrate', 'extended'}:
        _fail(path, 'bus', f'expected a mapping of bitrate, data_bitrate, extended, got '
              f'{bus_doc!r}')
    bitrate = _number(path, 'bus.bitrate', bus_doc.get('bitrate', 500000), 1e3, 1e6)
    data_bitrate = bus_doc.get('data_bitrate')
    if data_bitrate is not None:
        data_bitrate = _number(path, 'bus.data_bitrate', data_bitrate, bitrate, 12e6)
    bus = timing.Bus(os.path.basename(path), bitrate, data_bitrate,
                     bool(bus_doc.get('extended', False)))
    rate = _number(path, 'rate', doc.get('rate', 500) if rate is None else rate, 1.0, 10000.0)
    load_limit = _number(path, 'load_limit', doc.get('load_limit', 0.5), 0.01, 1.0)
    timeout = _number(path, 'timeout_periods', doc.get('timeout_periods', 10), 1.0, 1000.0)
    mdoc = doc.get('messages')
    if not isinstance(mdoc, dict) or not mdoc:
        _fail(path, 'messages', f'expected a mapping of message names, got {mdoc!r}')
    messages = {name: _message_spec(path, db, dbc_path, bus, name, spec)
                for name, spec in mdoc.items()}
    ctx = (path, db, dbc_path, messages)
    cdoc = doc.get('corners')
    if not isinstance(cdoc, dict) or not cdoc:
        _fail(path, 'corners', f'expected a mapping of corner names, got {cdoc!r}')
    corners = {str(corner): _corner(ctx, corner, fields) for corner, fields in cdoc.items()}
    globals_ = {}
    for f in GLOBAL_FIELDS:
        if doc.get(f) is not None:
            globals_[f] = _signal_ref(ctx, f, doc[f], f)
    body = doc.get('body_accel') or {}
    if not isinstance(body, dict) or set(body) - set(BODY_FIELDS):
        _fail(path, 'body_accel', f'expected a mapping of {list(BODY_FIELDS)}, got {body!r}')
    for axis, s in body.items():
        globals_[axis] = _signal_ref(ctx, f'body_accel.{axis}', s, axis)
    segment = _curve_segment(path, doc.get('curve_segment'), messages)
    contract = Contract(path, dbc_path, db, bus, rate, load_limit, timeout,
                        MappingProxyType(messages), MappingProxyType(corners),
                        MappingProxyType(globals_),
                        MappingProxyType({m.frame_id: m for m in messages.values()}), segment)
    check_schedule(contract)
    return contract


def _curve_segment(path, name, messages):
    """Return the checked ``curve_segment`` message name (None: the map carries no curve)."""
    if name is None:
        return None
    from damper_control.can.curve_link import FRAME_BYTES
    spec = messages.get(name) if isinstance(name, str) else None
    if spec is None:
        _fail(path, 'curve_segment', f'message {name!r} has no entry under messages')
    if spec.length != FRAME_BYTES or not spec.is_fd:
        _fail(path, 'curve_segment', f'message {name!r}: a curve segment is a {FRAME_BYTES}-'
              f'byte CAN FD frame, got {spec.length} bytes{"" if spec.is_fd else " classic"}')
    if spec.direction != 'tx':
        _fail(path, 'curve_segment', f'message {name!r}: expected direction tx (to the ECU)')
    if spec.profile.offset + spec.profile.header_bytes > 3:  # bytes 3-11: the segment's
        _fail(path, 'curve_segment', f'message {name!r}: its E2E header must fit bytes 0-2')
    return name


def check_schedule(contract, rate=None):
    """Raise ContractError when the schedule at ``rate`` exceeds the load limit or a deadline."""
    rate = contract.rate if rate is None else rate
    frames = contract.frames(rate)
    load = timing.bus_load(contract.bus, frames)
    if load > contract.load_limit:
        _fail(contract.path, 'rate', f'the schedule at {rate:g} Hz loads the bus to '
              f'{100 * load:.1f} %, over the limit of {100 * contract.load_limit:.0f} % '
              f'(the highest rate within it: {contract.max_rate()} Hz)')
    for r in timing.response_times(contract.bus, frames):
        if not r.schedulable:
            _fail(contract.path, f'messages.{r.name}', f'worst-case response time '
                  f'{1e6 * r.R:.0f} us exceeds its period {1e6 * r.period:.0f} us')
