"""The controller's end of the bus: frames to samples, commands to frames (ROS-free).

:class:`ControllerLink` is what ``can_bridge_node`` runs (and an in-process run calls the
same way):

- :meth:`ControllerLink.on_frame` takes a received frame ``(frame_id, data, t_ns)``; when
  the frame closes a sample (the message of the map's ``stamp``, else the ride-height
  message with the highest identifier: the last to win arbitration) it returns a
  :class:`Sample`: the stamp (the sample's own, unwrapped,
  else the receive time), positions and velocities per damper, the body accelerations, and
  per damper the cause of a fault (None: valid). A corner is NaN (its fault, so the
  controller's graded fail-safe acts on that corner only) when its message was refused
  (``crc``, ``counter``, ``length``, ``state``), its signal holds an invalid raw
  (``invalid``) or the ECU's fault bit is set (``fault``), or its message has not been
  accepted for ``timeout_periods`` sample periods (``timeout``); until then the last
  accepted value of a frame not of this cycle is held and counted ``stale``.
- :meth:`ControllerLink.setpoints` turns one command (stamp, coefficients, currents) into
  the frames of the ``tx`` messages; the link never invents a command: no command, no frame.

Counts of every cause per message and per corner are kept for /diagnostics.
"""

from dataclasses import dataclass
import math
from typing import Dict, List, Optional, Set

import numpy as np

from damper_control.can.codec import Codec

NS_PER_S = 1_000_000_000
# The controller's fail-safe stages as the status frame carries them (core/guard.STAGES).
STAGES = ('ok', 'substitute', 'failsafe', 'latched')
# Its mode numbers (the DBC's value table of Setpoints.Mode / ControllerStatus.Mode).
MODES = ('off', 'curve', 'skyhook', 'groundhook', 'add', 'sh_add', 'passive')


@dataclass
class Sample:
    """One sample from the bus; arrays are the link's own, valid until the next sample."""

    stamp_ns: int
    position: np.ndarray
    velocity: Optional[np.ndarray]
    accel: Optional[np.ndarray]
    causes: list


class _Stamp:
    """Unwraps a stamp signal that counts modulo ``2**bits`` units of ``unit_ns``."""

    def __init__(self, bits, unit_ns):
        self.modulo = (1 << bits) * unit_ns
        self.unit_ns = unit_ns
        self.last = None

    def unwrap(self, raw):
        t = int(raw) * self.unit_ns
        if self.last is None:
            self.last = t
            return t
        base = self.last - self.last % self.modulo
        cands = (base - self.modulo + t, base + t, base + self.modulo + t)
        # the candidate nearest to the last stamp but not before it (a sample is newer)
        best = min(cands, key=lambda c: (c <= self.last - self.modulo // 2, abs(c - self.last)))
        self.last = best
        return best


class Corners:
    """The map's signals of each damper's corner ``(m,)`` lists, None where the map has none.

    ``position``, ``velocity``, ``fault``, ``current``, ``coefficient``, ``measured``,
    ``stage``; ``axes``: heave, roll, pitch; ``trigger``: the message that closes a sample
    (the stamp's, else the ride-height message with the highest identifier: the last to win
    arbitration).
    """

    def __init__(self, contract, corners):
        for c in corners:
            if c not in contract.corners:
                raise ValueError(f'{contract.path}: corner {c!r} is not in the map '
                                 f'(corners: {list(contract.corners)})')
        refs = [contract.corners[c] for c in corners]
        self.position = [r['position'] for r in refs]
        self.velocity = [r.get('velocity') for r in refs]
        self.fault = [r.get('fault') for r in refs]
        self.current = [r.get('current') for r in refs]
        self.coefficient = [r.get('coefficient') for r in refs]
        self.measured = [r.get('measured_current') for r in refs]
        self.stage = [r.get('stage') for r in refs]
        self.axes = [contract.fields.get(a) for a in ('heave', 'roll', 'pitch')]
        stamp = contract.fields.get('stamp')
        self.trigger = stamp.message if stamp is not None else max(
            (r.message for r in self.position), key=lambda n: contract.messages[n].frame_id)


class ControllerLink:
    """Frames from the ECU to samples, commands to frames (see the module docstring).

    Parameters
    ----------
    contract : damper_control.can.contract.Contract
    corners : sequence of str
        The map's corner of each damper, in the controller's damper order ``(m,)``.
    keys : dict or None
        The SecOC keys of the map's authenticated messages (:class:`Codec`).
    """

    def __init__(self, contract, corners, keys=None):
        self.contract = contract
        self.codec = Codec(contract, keys)
        self.refs = refs = Corners(contract, corners)
        self.corners = list(corners)
        m = len(self.corners)
        self.period_ns = int(round(NS_PER_S / contract.rate))
        self.timeout_ns = int(round(contract.timeout_periods * self.period_ns))
        self._pos, self._vel, self._fault = refs.position, refs.velocity, refs.fault
        self._cur, self._coef, self._meas = refs.current, refs.coefficient, refs.measured
        stamp = contract.fields.get('stamp')
        self._stamp_ref = stamp
        self.trigger = refs.trigger
        self._stamp: Optional[_Stamp] = None
        if stamp is not None:
            sig = self.codec.signal(stamp)
            self._stamp = _Stamp(sig.length, int(round(sig.scale * stamp.scale * NS_PER_S)))
        self._axes = refs.axes
        self.position = np.full(m, np.nan)
        self.velocity = np.full(m, np.nan)
        self.accel = np.full(3, np.nan)
        self.measured_current = np.full(m, np.nan)
        self._held_pos = np.full(m, np.nan)
        self._held_vel = np.full(m, np.nan)
        self._vel_absent = np.zeros(m, bool)
        # the cause of the last frame of each corner's message (None: accepted)
        self._cause: List[Optional[str]] = [None] * m
        self._rx_ns: Dict[str, int] = {}  # message -> receive time of its last accepted one
        self.causes: List[Optional[str]] = [None] * m
        self.counts: Dict[str, Dict[str, int]] = {name: {} for name in contract.messages}
        self.corner_counts: List[Dict[str, int]] = [{} for _ in range(m)]
        self.ecu_state: Optional[int] = None
        self.dtc: Optional[int] = None
        self.n_samples = 0
        self.last_cause: Optional[str] = None  # the refusal cause of the last frame taken
        # the tx messages that carry a command: sent once per command, in the map's order
        carriers = {r.message for r in self._cur + self._coef if r is not None}
        self.setpoint_messages = [n for n, s in contract.messages.items()
                                  if s.direction == 'tx' and n in carriers]
        self._sources: Dict[str, Set[int]] = {}
        for i in range(m):
            for ref in (self._pos[i], self._vel[i], self._fault[i]):
                if ref is not None:
                    self._sources.setdefault(ref.message, set()).add(i)

    def _count(self, table, cause):
        table[cause] = table.get(cause, 0) + 1

    def on_frame(self, frame_id, data, t_ns):
        """Take one received frame; return a :class:`Sample` when it closes a sample."""
        dec = self.codec.decode(frame_id, data)
        if dec is None:
            return None
        spec = self.contract.messages[dec.name]
        self.last_cause = dec.cause
        if spec.direction != 'rx':
            return None
        if not dec.accepted:
            self._count(self.counts[dec.name], dec.cause)
        else:
            self._rx_ns[dec.name] = t_ns
        corners = self._sources.get(dec.name, ())
        for i in corners:
            self._update_corner(i, dec)
        if dec.accepted:
            self._update_status(dec)
        if dec.name != self.trigger:
            return None
        stamp = t_ns
        if self._stamp is not None:
            if dec.accepted or dec.cause == 'state':  # CRC and counter right: its stamp holds
                stamp = self._stamp.unwrap(dec.raw[self._stamp_ref.signal])
            elif self._stamp.last is not None:
                stamp = self._stamp.last + self.period_ns  # refused: the next period's
                self._stamp.last = stamp
            else:
                return None  # nothing to place a refused first frame in time
        return self._sample(stamp, t_ns, dec)

    def _update_corner(self, i, dec):
        pos = self._pos[i]
        if pos.message != dec.name:
            return
        if not dec.accepted:
            self._cause[i] = dec.cause
            return
        c = self.codec
        p = c.si_of(pos, dec.raw[pos.signal])
        v = None
        vref = self._vel[i]
        if vref is not None and vref.message == dec.name:
            v = c.si_of(vref, dec.raw[vref.signal])
        fref = self._fault[i]
        fault = (fref is not None and fref.message == dec.name
                 and dec.raw[fref.signal] != 0)
        self._vel_absent[i] = v is None
        if fault:
            self._cause[i] = 'fault'
        elif p is None or math.isnan(p) or (v is not None and math.isnan(v)):
            self._cause[i] = 'invalid'
        else:
            self._cause[i] = None
            self._held_pos[i] = p
            self._held_vel[i] = math.nan if v is None else v

    def _update_status(self, dec):
        c = self.codec
        for i, ref in enumerate(self._meas):
            if ref is not None and ref.message == dec.name:
                v = c.si_of(ref, dec.raw[ref.signal])
                self.measured_current[i] = math.nan if v is None else v
        for key in ('ecu_state', 'dtc'):
            ref = self.contract.fields.get(key)
            if ref is not None and ref.message == dec.name:
                setattr(self, key, int(dec.raw[ref.signal]))
        for k, ref in enumerate(self._axes):
            if ref is not None and ref.message == dec.name:
                v = c.si_of(ref, dec.raw[ref.signal])
                self.accel[k] = math.nan if v is None else v

    def _sample(self, stamp, t_ns, dec):
        m = len(self.corners)
        for i in range(m):
            msg = self._pos[i].message
            cause = self._cause[i]
            last = self._rx_ns.get(msg)
            if msg != dec.name and cause is None:
                if last is None or t_ns - last > self.timeout_ns:
                    cause = 'timeout'
                elif 2 * (t_ns - last) > self.period_ns:  # not from this cycle
                    self._count(self.corner_counts[i], 'stale')
            if cause is None and last is None:
                cause = 'timeout'
            self.causes[i] = cause
            if cause is None:
                self.position[i] = self._held_pos[i]
                self.velocity[i] = self._held_vel[i]
            else:
                self.position[i] = math.nan
                self.velocity[i] = math.nan
                self._count(self.corner_counts[i], cause)
        self.n_samples += 1
        velocity = None if self._vel_absent.all() else self.velocity
        accel = None if all(a is None for a in self._axes) or np.isnan(self.accel).all() \
            else self.accel
        return Sample(int(stamp), self.position, velocity, accel, self.causes)

    def poll(self, t_ns):
        """Return the corners (indices) whose message is overdue by the timeout at ``t_ns``."""
        late = []
        for i in range(len(self.corners)):
            last = self._rx_ns.get(self._pos[i].message)
            if last is not None and t_ns - last > self.timeout_ns:
                late.append(i)
        return late

    def setpoints(self, stamp_ns, coefficients, currents=None, mode=None):
        """Return the frames ``[(frame_id, data, is_fd)]`` that carry one command."""
        c = self.codec
        raws: Dict[str, dict] = {name: {} for name in self.setpoint_messages}
        stamp_ref = self.contract.fields.get('setpoint_stamp')
        for name in raws:
            if stamp_ref is not None:
                msg = c.message(name)
                if any(s.name == stamp_ref.signal for s in msg.signals):
                    sig = msg.get_signal_by_name(stamp_ref.signal)
                    unit = sig.scale * stamp_ref.scale
                    raws[name][stamp_ref.signal] = int(round(stamp_ns / NS_PER_S / unit)) % (
                        1 << sig.length)
        for i in range(len(self.corners)):
            for ref, arr in ((self._coef[i], coefficients), (self._cur[i], currents)):
                if ref is not None and arr is not None and ref.message in raws:
                    raws[ref.message][ref.signal] = c.raw_for(ref, float(arr[i]))
        mref = self.contract.fields.get('mode')
        if mref is not None and mode is not None:
            for name in raws:
                if any(s.name == mref.signal for s in c.message(name).signals):
                    raws[name][mref.signal] = int(mode)
        out = []
        for name, raw in raws.items():
            spec = self.contract.messages[name]
            out.append((spec.frame_id, c.encode(name, raw), spec.is_fd))
        return out

    def status_frames(self, mode, stages, faults=0):
        """Return the controller's status frames: mode, stage per damper, fault bits.

        ``stages (m,)``: indices of :data:`STAGES` (ok, substitute, failsafe, latched).
        """
        c = self.codec
        raws: Dict[str, dict] = {}
        refs = [self.contract.corners[k].get('stage') for k in self.corners]
        for ref, stage in zip(refs, stages):
            if ref is not None:
                raws.setdefault(ref.message, {})[ref.signal] = int(stage)
        for key, val in (('controller_mode', mode), ('controller_faults', faults)):
            ref = self.contract.fields.get(key)
            if ref is not None:
                sig = c.signal(ref)
                raws.setdefault(ref.message, {})[ref.signal] = min(int(val),
                                                                   (1 << sig.length) - 1)
        return [(self.contract.messages[n].frame_id, c.encode(n, raw),
                 self.contract.messages[n].is_fd) for n, raw in raws.items()]

    def diagnostics(self):
        """Return ``{key: value}`` strings for /diagnostics: causes per message and corner."""
        out = {}
        for name, table in self.counts.items():
            for cause, n in sorted(table.items()):
                out[f'{name}.{cause}'] = str(n)
            out[f'{name}.e2e_state'] = self.codec.receivers[name].state.value
        for i, c in enumerate(self.corners):
            out[f'corner.{c}.cause'] = str(self.causes[i] or 'ok')
            for cause, n in sorted(self.corner_counts[i].items()):
                out[f'corner.{c}.{cause}'] = str(n)
        return out
