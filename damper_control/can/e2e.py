"""AUTOSAR E2E protection: the profiles of the package's frames and the receiver's checks.

The CRCs and the header layout come from a library (``autosar-e2e``, the ``e2e`` module,
which implements the profiles of AUTOSAR PRS E2E Protocol): Profile 11 (classic CAN: CRC-8
SAE J1850 over the Data ID and the data, a 4-bit counter in the low nibble of byte 1) and
Profile 5 (CAN FD: CRC-16 CCITT-FALSE over the data and the Data ID, an 8-bit counter in
byte 2, the CRC little-endian in bytes 0-1). Written here, because no library does it:

- the counter check of each profile (``MaxDeltaCounter``): :class:`Status` OK, OKSOMELOST,
  REPEATED, WRONGSEQUENCE, ERROR (CRC or length), NONEWDATA (nothing received in a cycle);
- the E2E state machine (``E2E_SM``, PRS_E2E_00345 ff.): NODATA -> INIT -> VALID /
  INVALID, over a window of the last profile statuses with the minimum OK and maximum ERROR
  counts of each state (:class:`SmConfig`).

A payload is *accepted* when its own check says OK or OKSOMELOST and the state machine is
VALID after it; the reason of a refusal is one of :data:`CAUSES`.
"""

from collections import deque
from dataclasses import dataclass
import enum

import e2e.p05
import e2e.p11

# What a refused or missing frame is reported as (diagnostics; the bridge adds 'timeout',
# 'stale' and 'invalid' for a signal's invalid value).
CAUSES = ('crc', 'length', 'counter', 'state')


class Status(enum.Enum):
    """Result of one profile check (E2E_PCheckStatusType, with OKSOMELOST kept apart)."""

    OK = 'ok'
    OKSOMELOST = 'oksomelost'
    REPEATED = 'repeated'
    WRONGSEQUENCE = 'wrongsequence'
    ERROR = 'error'
    NONEWDATA = 'nonewdata'


class SmState(enum.Enum):
    """States of the E2E state machine."""

    NODATA = 'nodata'
    INIT = 'init'
    VALID = 'valid'
    INVALID = 'invalid'


@dataclass(frozen=True)
class Profile:
    """One frame's protection: ``name`` ('P05', 'P11' or 'none'), Data ID, header offset.

    ``offset`` is the header's byte offset; ``max_delta`` the largest counter step still
    accepted (MaxDeltaCounter: 1 means no frame may be lost); ``nibble`` selects Profile
    11's DataIDMode NIBBLE (the Data ID's high nibble sent in byte 1) instead of BOTH.
    """

    name: str
    data_id: int = 0
    offset: int = 0
    max_delta: int = 2
    nibble: bool = False

    def __post_init__(self):
        if self.name not in ('P05', 'P11', 'none'):
            raise ValueError(f"E2E profile {self.name!r}: expected 'P05', 'P11' or 'none'")
        if not 0 <= int(self.data_id) <= 0xFFFF:
            raise ValueError(f'E2E data_id {self.data_id!r}: expected 0..0xFFFF')
        if self.name == 'P11' and self.nibble and not self.data_id >> 12 == 0:
            raise ValueError(f'E2E P11 nibble mode: data_id {self.data_id:#x} has more than '
                             '12 bits')
        if not 1 <= self.max_delta <= self.counter_modulo - 1:
            raise ValueError(f'E2E max_delta {self.max_delta!r}: expected 1..'
                             f'{self.counter_modulo - 1}')

    @property
    def header_bytes(self):
        """Bytes the header takes (CRC and counter): 3 for P05, 2 for P11, 0 for none."""
        return {'P05': 3, 'P11': 2, 'none': 0}[self.name]

    def header_bits(self):
        """Return the payload bits (byte * 8 + bit) of the header: CRC, counter, nibble."""
        o = 8 * self.offset
        if self.name == 'P05':
            return frozenset(range(o, o + 24))
        if self.name == 'P11':  # CRC byte, the counter nibble, in NIBBLE mode the ID nibble
            return frozenset(range(o, o + (16 if self.nibble else 12)))
        return frozenset()

    @property
    def counter_modulo(self):
        """Counter values: 256 (P05), 15 (P11: 0..14; 0xF is not a counter value)."""
        return {'P05': 256, 'P11': 15, 'none': 256}[self.name]

    def _mode(self):
        return e2e.p11.E2E_P11_DATAID_NIBBLE if self.nibble else e2e.p11.E2E_P11_DATAID_BOTH

    def protect(self, data, counter):
        """Write ``counter`` and the CRC into ``data`` (a bytearray, changed in place)."""
        o = self.offset
        if self.name == 'P05':
            data[o + 2] = counter & 0xFF
            e2e.p05.e2e_p05_protect(data, self.data_id, offset=o, increment_counter=False)
        elif self.name == 'P11':
            data[o + 1] = (data[o + 1] & 0xF0) | (counter % 15)
            e2e.p11.e2e_p11_protect(data, self.data_id, data_id_mode=self._mode(), offset=o,
                                    increment_counter=False)

    def counter(self, data):
        """Return the counter of a payload (None for 'none')."""
        if self.name == 'P05':
            return data[self.offset + 2]
        if self.name == 'P11':
            return data[self.offset + 1] & 0x0F
        return None

    def crc_ok(self, data):
        """Return True when the payload's CRC (and P11's nibble) is right; 'none': True."""
        if self.name == 'P05':
            return e2e.p05.e2e_p05_check(bytes(data), self.data_id, offset=self.offset)
        if self.name == 'P11':
            return e2e.p11.e2e_p11_check(bytearray(data), self.data_id,
                                         data_id_mode=self._mode(), offset=self.offset)
        return True


@dataclass(frozen=True)
class SmConfig:
    """E2E state-machine configuration (PRS names): window sizes and count limits."""

    window_init: int = 3
    window_valid: int = 5
    window_invalid: int = 5
    min_ok_init: int = 1
    max_error_init: int = 0
    min_ok_valid: int = 1
    max_error_valid: int = 2
    min_ok_invalid: int = 3
    max_error_invalid: int = 0

    def __post_init__(self):
        for key, v in vars(self).items():
            if not isinstance(v, int) or v < 0:
                raise ValueError(f'E2E state machine {key}: expected an integer >= 0, got '
                                 f'{v!r}')
        for state in ('init', 'valid', 'invalid'):
            w = getattr(self, 'window_' + state)
            if not 1 <= getattr(self, 'min_ok_' + state) <= w:
                raise ValueError(f'E2E state machine min_ok_{state}: expected 1..window_'
                                 f'{state} ({w})')


class Receiver:
    """The receiving end of one frame: length, CRC, counter and the state machine.

    ``check(data) -> (accepted, cause)``; ``no_data()`` records a cycle without a frame
    (NONEWDATA). State: ``status`` (last Status), ``state`` (SmState), ``counts`` of each
    cause, the last counter.
    """

    def __init__(self, profile, length, sm=None):
        self.profile = profile
        self.length = int(length)
        self.sm = SmConfig() if sm is None else sm
        self.state = SmState.NODATA
        self.status = None
        size = max(self.sm.window_init, self.sm.window_valid, self.sm.window_invalid)
        self._window: deque = deque(maxlen=size)
        self._last = None
        self.counts = dict.fromkeys(CAUSES, 0)

    def _counter_status(self, counter):
        if counter is None:
            return Status.OK
        if self._last is None:
            return Status.OK  # the first frame has nothing to be compared with
        mod = self.profile.counter_modulo
        if counter >= mod:
            return Status.ERROR
        delta = (counter - self._last) % mod
        if delta == 0:
            return Status.REPEATED
        if delta == 1:
            return Status.OK
        if delta <= self.profile.max_delta:
            return Status.OKSOMELOST
        return Status.WRONGSEQUENCE

    def _sm(self, status):
        ok = status in (Status.OK, Status.OKSOMELOST)
        if self.state is SmState.NODATA:
            if status in (Status.ERROR, Status.NONEWDATA):
                return
            self.state = SmState.INIT
            self._window.clear()
        self._window.append('ok' if ok else ('error' if status is Status.ERROR else 'other'))
        name = self.state.value
        w = getattr(self.sm, 'window_' + name)
        recent = list(self._window)[-w:]
        n_ok, n_err = recent.count('ok'), recent.count('error')
        good = (n_err <= getattr(self.sm, 'max_error_' + name)
                and n_ok >= getattr(self.sm, 'min_ok_' + name))
        if self.state is SmState.INIT:
            if good:
                self.state = SmState.VALID
            elif n_err > self.sm.max_error_init:
                self.state = SmState.INVALID
        elif self.state is SmState.VALID:
            if not good:
                self.state = SmState.INVALID
        elif good:
            self.state = SmState.VALID

    def check(self, data):
        """Check one received payload; return ``(accepted, cause)`` (cause None if accepted)."""
        if len(data) != self.length:
            self.status = Status.ERROR
            self._sm(self.status)
            return self._refuse('length')
        if not self.profile.crc_ok(data):
            self.status = Status.ERROR
            self._sm(self.status)
            return self._refuse('crc')
        counter = self.profile.counter(data)
        self.status = self._counter_status(counter)
        if self.status is not Status.ERROR:
            self._last = counter
        self._sm(self.status)
        if self.status not in (Status.OK, Status.OKSOMELOST):
            return self._refuse('counter' if self.status is not Status.ERROR else 'crc')
        if self.state is not SmState.VALID:
            return self._refuse('state')
        return True, None

    def no_data(self):
        """Record a cycle in which no frame came (NONEWDATA)."""
        self.status = Status.NONEWDATA
        self._sm(self.status)

    def _refuse(self, cause):
        self.counts[cause] += 1
        return False, cause
