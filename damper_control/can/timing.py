"""CAN and CAN FD timing: frame bits with worst-case stuffing, bus load, response times.

Frame lengths (bits, worst-case bit stuffing):

- **Classic CAN** (ISO 11898-1, Davis et al. 2007, eq. 1): a frame of ``s`` data bytes has
  ``g + 8 s + 13`` bits and at most ``floor((g + 8 s - 1) / 4)`` stuff bits, with ``g = 34``
  (11-bit identifier) or ``54`` (29-bit) stuffed bits before the data and 13 unstuffed bits
  after the CRC (CRC delimiter, ACK slot and delimiter, 7 EOF, 3 intermission). For 11-bit
  identifiers that is ``55 + 10 s`` bits, for 29-bit ``80 + 10 s``: 135 and 160 for 8 bytes.
- **CAN FD** (ISO 11898-1:2015): the arbitration phase at the nominal bit rate is SOF, the
  identifier, RRS, IDE, FDF, res and BRS (17 bits for an 11-bit identifier, 36 with SRR and
  the 18-bit extension), and after the CRC delimiter ACK slot and delimiter, EOF and
  intermission (12 bits). The data phase at the data bit rate is ESI, DLC (5), the data
  (``8 n``, ``n`` rounded up to a valid FD length: 0-8, 12, 16, 20, 24, 32, 48, 64), the
  stuff count (4: 3-bit Gray code and parity), the CRC (17 bits up to 16 bytes, 21 above),
  its fixed stuff bits (one before the stuff count and one after every 4 bits: 6 with
  CRC-17, 7 with CRC-21) and the CRC delimiter (the bit rate switches back at its sample
  point; it is counted in the data phase). Dynamic stuffing runs from SOF to the end of the
  data: ``floor((L - 1) / 4)`` stuff bits at most over those ``L`` bits; of them
  ``floor((A - 1) / 4)`` (``A`` the arbitration bits) are counted at the nominal bit rate,
  the rest at the data rate. That puts at most one stuff bit that is really sent after BRS
  at the slower rate: a bound, never an underestimate.

Response times: the analysis of Davis, Burns, Bril and Lukkien (2007), "Controller Area
Network (CAN) schedulability analysis: refuted, revisited and revised", Real-Time Systems
35(3), eqs. 7-12: blocking ``B_m`` by the longest lower-priority frame, the level-m busy
period ``t_m``, and for each of its ``Q_m`` instances the queuing delay ``w_m(q)``;
``R_m = max_q (J_m + w_m(q) - q T_m + C_m)``. The identifier is the priority (lower wins).
"""

from dataclasses import dataclass
import math
from typing import Optional

FD_LENGTHS = (0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64)
# Bits after the CRC that are never stuffed: classic (CRC delimiter, ACK 2, EOF 7, IFS 3),
# and FD's nominal-rate tail (ACK slot and delimiter, EOF, IFS).
_CLASSIC_TAIL = 13
_FD_TAIL = 12
# Iterations of a fixed point before a set is declared unschedulable (the busy period
# diverges only above 100 % load, which is checked first; this bounds the loop anyway).
_MAX_ITER = 100_000


def fd_length(n):
    """Return the CAN FD payload length (bytes) that carries ``n`` bytes (the DLC's length)."""
    for length in FD_LENGTHS:
        if length >= n:
            return length
    raise ValueError(f'{n} bytes do not fit a CAN FD frame (at most 64)')


@dataclass(frozen=True)
class Bus:
    """A bus: nominal bit rate (bit/s), data bit rate (CAN FD; None: classic), ID width."""

    name: str
    bitrate: float
    data_bitrate: Optional[float] = None
    extended: bool = False

    def __post_init__(self):
        if not self.bitrate > 0:
            raise ValueError(f'bus {self.name!r}: bitrate must be > 0, got {self.bitrate!r}')
        if self.data_bitrate is not None and not self.data_bitrate >= self.bitrate:
            raise ValueError(f'bus {self.name!r}: data_bitrate must be >= bitrate, got '
                             f'{self.data_bitrate!r}')

    @property
    def fd(self):
        """True for CAN FD (a data bit rate is given)."""
        return self.data_bitrate is not None


# The buses of the analysis (docs/can.md).
CLASSIC_500K = Bus('classic CAN 500 kbit/s', 500e3)
FD_500K_2M = Bus('CAN FD 500 kbit/s / 2 Mbit/s', 500e3, 2e6)
J1939_250K = Bus('J1939 250 kbit/s, 29-bit', 250e3, extended=True)


def frame_bits(n_bytes, *, fd=False, extended=False, stuffing=True):
    """Return the bits of one frame as ``(nominal, data)``: at the nominal and the data rate.

    Parameters
    ----------
    n_bytes : int
        Data bytes (classic 0-8; FD 0-64, rounded up to the FD length the DLC gives).
    fd : bool
        CAN FD frame (with bit-rate switch) instead of classic.
    extended : bool
        29-bit identifier instead of 11-bit.
    stuffing : bool
        Add the worst-case number of stuff bits (False: the frame without any).
    """
    n = int(n_bytes)
    if n != n_bytes or n < 0:
        raise ValueError(f'n_bytes must be a non-negative integer, got {n_bytes!r}')
    if not fd:
        if n > 8:
            raise ValueError(f'{n} bytes do not fit a classic CAN frame (at most 8)')
        g = 54 if extended else 34
        stuffed = g + 8 * n
        return stuffed + _CLASSIC_TAIL + (stuffed - 1) // 4 * stuffing, 0
    n = fd_length(n)
    arb = 36 if extended else 17
    dynamic = arb + 5 + 8 * n
    crc = 17 if n <= 16 else 21
    fixed = 6 if crc == 17 else 7
    stuff_total = (dynamic - 1) // 4 * stuffing
    stuff_arb = (arb - 1) // 4 * stuffing
    nominal = arb + stuff_arb + _FD_TAIL
    data = 5 + 8 * n + (stuff_total - stuff_arb) + 4 + crc + fixed + 1
    return nominal, data


def frame_time(bus, n_bytes, stuffing=True):
    """Return the transmission time (s) of one frame of ``n_bytes`` on ``bus``."""
    nominal, data = frame_bits(n_bytes, fd=bus.fd, extended=bus.extended, stuffing=stuffing)
    return nominal / bus.bitrate + (data / bus.data_bitrate if data else 0.0)


@dataclass(frozen=True)
class Frame:
    """One periodic frame of a schedule: name, identifier (priority), bytes, period (s)."""

    name: str
    can_id: int
    n_bytes: int
    period: float
    jitter: float = 0.0

    def __post_init__(self):
        if not self.period > 0:
            raise ValueError(f'frame {self.name!r}: period must be > 0, got {self.period!r}')
        if not self.jitter >= 0:
            raise ValueError(f'frame {self.name!r}: jitter must be >= 0, got {self.jitter!r}')


@dataclass(frozen=True)
class FrameTiming:
    """The analysis of one frame: transmission time C, its load C/T, response time R (s)."""

    name: str
    can_id: int
    C: float
    period: float
    load: float
    R: float

    @property
    def schedulable(self):
        """True when the worst-case response time is within the period (deadline = T)."""
        return self.R <= self.period


def bus_load(bus, frames):
    """Return the bus load sum(C/T) of ``frames`` on ``bus`` (1.0 = 100 %)."""
    return sum(frame_time(bus, f.n_bytes) / f.period for f in frames)


def _fixed_point(f, start, limit):
    w = start
    for _ in range(_MAX_ITER):
        nxt = f(w)
        if nxt == w:
            return w
        if nxt > limit:
            return math.inf
        w = nxt
    return math.inf


def response_times(bus, frames):
    """Return the worst-case response time of every frame, highest priority first.

    Davis et al. (2007), eqs. 7-12, with deadlines equal to periods: a response time beyond
    ``limit`` (100 periods of the frame) or a load over 100 % gives ``inf``.

    Parameters
    ----------
    bus : Bus
    frames : sequence of Frame
        Distinct identifiers; the lower identifier has the higher priority.

    Returns
    -------
    list of FrameTiming
    """
    ids = [f.can_id for f in frames]
    if len(set(ids)) != len(ids):
        raise ValueError(f'identifiers must be distinct, got {sorted(ids)}')
    order = sorted(frames, key=lambda f: f.can_id)
    C = [frame_time(bus, f.n_bytes) for f in order]
    tau = 1.0 / bus.bitrate
    load = bus_load(bus, order)
    out = []
    for m, fm in enumerate(order):
        hp = list(range(m))
        B = max(C[m + 1:], default=0.0)
        limit = 100 * fm.period
        if load > 1.0:
            out.append(FrameTiming(fm.name, fm.can_id, C[m], fm.period, C[m] / fm.period,
                                   math.inf))
            continue
        # the level-m busy period (eq. 12), started by the blocking frame
        t = _fixed_point(lambda t: B + sum(math.ceil((t + order[k].jitter) / order[k].period)
                                           * C[k] for k in hp + [m]), C[m], limit)
        R = math.inf
        if t < math.inf:
            Q = math.ceil((t + fm.jitter) / fm.period)
            R = 0.0
            for q in range(Q):
                w = _fixed_point(lambda w: B + q * C[m] + sum(
                    math.ceil((w + order[k].jitter + tau) / order[k].period) * C[k]
                    for k in hp), B + q * C[m], limit)
                R = max(R, fm.jitter + w - q * fm.period + C[m])
        out.append(FrameTiming(fm.name, fm.can_id, C[m], fm.period, C[m] / fm.period, R))
    return out


def max_rate(bus, frames_at, load_limit=0.5, top=10000):
    """Return the highest integer rate (Hz, 1..``top``) within ``load_limit`` and deadlines.

    ``frames_at(rate)`` builds the schedule at a sample rate (Hz). The load grows with the
    rate, so the answer is found by bisection (at most log2(top) analyses); None when even
    1 Hz does not fit.
    """
    def ok(rate):
        frames = frames_at(rate)
        if bus_load(bus, frames) > load_limit:
            return False
        return all(r.schedulable for r in response_times(bus, frames))

    if not ok(1):
        return None
    if ok(top):
        return top
    lo, hi = 1, top
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if ok(mid):
            lo = mid
        else:
            hi = mid
    return lo
