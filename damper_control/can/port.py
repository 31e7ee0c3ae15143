"""The bus under the bridge: a python-can bus with bounded retries, and a faulty one for tests.

:class:`BusPort` is what the bridge sends and receives through. Bus errors are reported,
retried with a bound and never fatal:

- a frame that cannot be sent (a full transmit queue, bus-off, an interface error) is tried
  again at most ``retries`` times at once, then dropped and counted: a late setpoint is
  worse than none (the ECU holds the last one, then falls back);
- after ``bus_off_after`` consecutive failed frames the port is ``bus_off``: it stops
  sending and, every ``recovery_period`` seconds, tries one frame again (and, where the
  interface can, flushes its transmit buffer); a frame that goes through makes it
  ``active`` again. Error-passive (where the interface reports it) is reported, frames
  still go;
- :meth:`BusPort.recv_all` takes what is waiting without blocking (at most ``limit``).

:class:`FaultyBus` wraps any python-can bus (the tests use the ``virtual`` one, which has no
error frames, arbitration or bus-off) and injects what a real controller sees: bus-off for
a number of sends, error-passive, a full transmit queue, dropped and corrupted frames.

:func:`open_bus` makes a bus from the bridge's parameters (interface, channel, bitrates); an
unknown interface or a channel that cannot be opened is one :class:`BusError` line.
"""

import time

import can

STATES = ('active', 'error_passive', 'bus_off')
# CAN log formats python-can reads and writes (the suffix picks the format; .mf4: asammdf).
LOG_SUFFIXES = ('.log', '.asc', '.blf', '.csv', '.trc', '.mf4')


class BusError(ValueError):
    """A bus that cannot be opened: the message names the interface and channel."""


def open_bus(interface, channel, *, fd=False, bitrate=None, data_bitrate=None, **kw):
    """Return a python-can bus, or raise :class:`BusError` in one line.

    ``bitrate`` / ``data_bitrate`` are passed where the interface sets them; SocketCAN
    takes its bitrates from ``ip link`` (``ip link set can0 type can bitrate 500000 dbitrate
    2000000 fd on``), not from here.
    """
    if interface not in can.VALID_INTERFACES:
        raise BusError(f'interface {interface!r}: not a python-can interface (one of '
                       f'{", ".join(sorted(can.VALID_INTERFACES))})')
    args = dict(kw)
    if interface not in ('socketcan', 'virtual'):
        if bitrate is not None:
            args['bitrate'] = int(bitrate)
        if fd and data_bitrate is not None:
            args['data_bitrate'] = int(data_bitrate)
    try:
        return can.Bus(interface=interface, channel=channel, fd=fd, **args)
    except (can.CanError, OSError, ValueError, ImportError, NotImplementedError) as exc:
        text = ' '.join(str(exc).split()) or type(exc).__name__
        raise BusError(f'interface {interface!r}, channel {channel!r}: cannot open: '
                       f'{text}') from None


def log_suffix(path):
    """Return the suffix of a CAN log path; ValueError for a format python-can lacks."""
    import os
    suffix = os.path.splitext(os.fspath(path))[1].lower()
    if suffix not in LOG_SUFFIXES:
        raise ValueError(f'{path}: unknown CAN log format {suffix or "(no suffix)"!r}: '
                         f'expected one of {", ".join(LOG_SUFFIXES)}')
    return suffix


def open_log(path):
    """Return a python-can writer of a live CAN log (its format by suffix), or ValueError."""
    log_suffix(path)
    try:
        return can.Logger(path)
    except (OSError, ValueError, ImportError) as exc:
        raise ValueError(f'{path}: cannot write the CAN log: {exc}') from None


class BusPort:
    """Send and receive through a bus with bounded retries (see the module docstring).

    ``clock``: a function returning seconds (monotonic), for the recovery period.
    """

    def __init__(self, bus, *, retries=2, bus_off_after=10, recovery_period=0.1,
                 clock=time.monotonic):
        if retries < 0 or bus_off_after < 1 or not recovery_period > 0:
            raise ValueError('retries >= 0, bus_off_after >= 1, recovery_period > 0 needed')
        self.bus = bus
        self.retries = int(retries)
        self.bus_off_after = int(bus_off_after)
        self.recovery_period = float(recovery_period)
        self.clock = clock
        self.state = 'active'
        self.counts = {'sent': 0, 'retried': 0, 'dropped': 0, 'recovered': 0,
                       'received': 0, 'rx_error': 0}
        self.last_error = None
        self._fails = 0
        self._next_try = 0.0

    def _update_state(self):
        s = getattr(self.bus, 'state', None)
        if self.state != 'bus_off':
            self.state = 'error_passive' if s == can.BusState.PASSIVE else 'active'

    def send(self, msg):
        """Send one frame; return True when it went (never raises for a bus error)."""
        if self.state == 'bus_off':
            now = self.clock()
            if now < self._next_try:
                self.counts['dropped'] += 1
                return False
            self._next_try = now + self.recovery_period
            flush = getattr(self.bus, 'flush_tx_buffer', None)
            if flush is not None:
                try:
                    flush()
                except (can.CanError, NotImplementedError, OSError):
                    pass
            attempts = 1  # one probe per recovery period
        else:
            attempts = 1 + self.retries
        for i in range(attempts):
            try:
                self.bus.send(msg, timeout=0)
            except (can.CanError, OSError) as exc:
                self.last_error = ' '.join(str(exc).split()) or type(exc).__name__
                if i + 1 < attempts:
                    self.counts['retried'] += 1
                continue
            self.counts['sent'] += 1
            self._fails = 0
            if self.state == 'bus_off':
                self.state = 'active'
                self.counts['recovered'] += 1
            self._update_state()
            return True
        self.counts['dropped'] += 1
        self._fails += 1
        if self.state != 'bus_off' and self._fails >= self.bus_off_after:
            self.state = 'bus_off'
            self._next_try = self.clock() + self.recovery_period
        return False

    def recv_all(self, limit=1000):
        """Return the frames waiting now ``[can.Message]`` (non-blocking, at most ``limit``)."""
        out = []
        for _ in range(limit):
            try:
                msg = self.bus.recv(timeout=0)
            except (can.CanError, OSError) as exc:
                self.counts['rx_error'] += 1
                self.last_error = ' '.join(str(exc).split()) or type(exc).__name__
                break
            if msg is None:
                break
            if msg.is_error_frame:
                self.counts['rx_error'] += 1
                continue
            out.append(msg)
        self.counts['received'] += len(out)
        self._update_state()
        return out

    def diagnostics(self):
        """Return ``{key: str}`` for /diagnostics."""
        out = {f'bus.{k}': str(v) for k, v in self.counts.items()}
        out['bus.state'] = self.state
        if self.last_error:
            out['bus.last_error'] = self.last_error
        return out

    def shutdown(self):
        """Close the bus."""
        self.bus.shutdown()


class FaultyBus:
    """A python-can bus with injected faults (for tests: the virtual bus has none).

    :meth:`bus_off` (the next ``n`` sends fail), :meth:`queue_full` (the next ``n`` sends
    fail with a full transmit queue), :attr:`state` (set ``can.BusState.PASSIVE`` for
    error-passive), :meth:`drop` / :meth:`corrupt` (the next ``n`` frames vanish or have a
    bit flipped in byte ``byte``).
    """

    def __init__(self, bus):
        self.bus = bus
        self.state = can.BusState.ACTIVE
        self._off = 0
        self._full = 0
        self._drop = 0
        self._corrupt = (0, 0)
        self.flushed = 0

    def bus_off(self, n):
        """Make the next ``n`` sends fail as on a bus-off controller."""
        self._off = int(n)

    def queue_full(self, n):
        """Make the next ``n`` sends fail with a full transmit queue."""
        self._full = int(n)

    def drop(self, n):
        """Lose the next ``n`` frames sent (they never reach the bus)."""
        self._drop = int(n)

    def corrupt(self, n, byte=0):
        """Flip bit 0 of byte ``byte`` of the next ``n`` frames sent."""
        self._corrupt = (int(n), int(byte))

    def send(self, msg, timeout=None):
        """Send through the inner bus unless a fault says otherwise."""
        if self._off > 0:
            self._off -= 1
            raise can.CanOperationError('bus-off (injected)')
        if self._full > 0:
            self._full -= 1
            raise can.CanOperationError('transmit buffer full (injected)')
        if self._drop > 0:
            self._drop -= 1
            return
        n, byte = self._corrupt
        if n > 0:
            self._corrupt = (n - 1, byte)
            data = bytearray(msg.data)
            data[byte] ^= 0x01
            msg = can.Message(timestamp=msg.timestamp, arbitration_id=msg.arbitration_id,
                              data=bytes(data), is_fd=msg.is_fd,
                              bitrate_switch=msg.bitrate_switch,
                              is_extended_id=msg.is_extended_id)
        self.bus.send(msg, timeout=timeout)

    def recv(self, timeout=None):
        """Receive from the inner bus."""
        return self.bus.recv(timeout=timeout)

    def flush_tx_buffer(self):
        """Count a flush (the recovery's)."""
        self.flushed += 1

    def shutdown(self):
        """Close the inner bus."""
        self.bus.shutdown()
