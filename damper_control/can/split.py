"""The production split: the damper ECU runs the curve lookup, the bus carries the curve.

Production semi-active systems close the fast loop inside the damper ECU on hard-wired
sensors; CAN carries only what changes slowly. Here (``config/can/damper_split.yaml``):

- the package sends, every link period (10 ms), ``SplitCommand`` (mode, road class, the
  curve version it has on offer) and, while the ECU does not report that version active,
  one ``CurveSegment`` of the offered curve (:mod:`damper_control.can.curve_link`: versioned
  64-byte segments with the CRC-32 of the whole curve), the segments in turn, so a lost one
  comes round again (:class:`SplitSender`);
- the ECU (:class:`SplitEcu`) checks every frame (E2E Profile 5), assembles the curve in a
  :class:`~damper_control.can.curve_link.CurveReceiver` (newest version only, switched in
  one step when whole and checked), and runs at its own rate (the plant's) the package's
  one curve law (:func:`damper_control.core.laws.commands` on the curve's packed
  parameters, the v_d estimate of :class:`~damper_control.core.estimator.VelocityEstimator`
  for position-only sensors, the damper map's inverse for the valve current) on its own
  sensors. It reads its active curve once at the start of a cycle: a switch takes effect at
  a sample, for every corner at once;
- the ECU reports its sensors, measured currents, state and the active curve's version
  (``EcuStatus.ActiveCurve``, 0: the curve it was flashed with) every link period: the
  package's acknowledgement.

Modes (the DBC's value table, :data:`damper_control.can.bridge.MODES`): ``curve`` runs the
lookup; ``off`` and ``passive`` hold the powered fallback current (a medium-hard setting);
a mode the ECU cannot run on its own sensors (skyhook, groundhook, ADD, SH-ADD need the
body's) is refused and counted (``mode``), the last mode stays. Without a curve the ECU
holds the fallback current too. A ``SplitCommand`` unseen for ``timeout_periods`` periods
is counted ``timeout``; the ECU keeps its curve and mode (its loop needs nothing from the
bus). The road class travels and is kept (:attr:`SplitEcu.road_class`); the ECU runs the
one curve it has.

A curve set stays on the package's side (:class:`SetSchedule`): it offers the set's curve
of the road class and speed it knows (:func:`set_curve`, the set's coefficient blend as
one multipoint curve) whenever the class changes or the speed moves to another step.
"""

import math

import numpy as np

from damper_control.can import curve_link
from damper_control.can.bridge import MODES, NS_PER_S
from damper_control.can.codec import Codec
from damper_control.core import curves, damper_map as dmap, laws
from damper_control.core.estimator import VelocityEstimator

ROAD_CLASSES = 'ABCDEFGH'    # ISO 8608 classes, raw 0-7
ROAD_UNKNOWN = 15
CURVE_MODE = MODES.index('curve')
FALLBACK_MODES = (MODES.index('off'), MODES.index('passive'))


def _need(contract, key):
    ref = contract.fields.get(key)
    if ref is None:
        raise ValueError(f'{contract.path}: the production split needs the field {key!r}')
    return ref


def _check_split(contract):
    if contract.curve_segment is None:
        raise ValueError(f'{contract.path}: the production split needs curve_segment (the '
                         'message that carries a curve)')
    return _need(contract, 'mode'), _need(contract, 'road_class')


class SplitSender:
    """The package's end of the split: mode, road class and the curve, once per period."""

    def __init__(self, contract):
        self.contract = contract
        self._mode_ref, self._road_ref = _check_split(contract)
        self._offer_ref = contract.fields.get('curve_version')
        self._ack_ref = contract.fields.get('active_curve')
        self.codec = Codec(contract)
        self._segments: list = []
        self._next = 0
        self.version = 0       # the version last offered (0: none)
        self.acked = None      # the ECU's active version, as it last reported it
        self.sent_segments = 0

    def offer(self, curve):
        """Offer ``curve`` as the next version (after the ECU's own); return the version.

        The version follows the newer of the last offered and the ECU's reported one, so a
        restarted package does not offer a version the ECU takes for an old one.
        """
        base = max(self.version, self.acked or 0)
        self.version = base % 0xFFFF + 1   # 1..65535; 0 is the ECU's flashed curve
        self._segments = curve_link.segments(curve, self.version)
        self._next = 0
        return self.version

    @property
    def in_transfer(self):
        """True while the ECU has not reported the offered curve active."""
        return bool(self._segments) and self.acked != self.version

    def tick(self, mode, road_class):
        """Return one period's frames ``[(frame_id, data, is_fd)]``.

        The command frame, and the next segment of the offered curve while
        :attr:`in_transfer` (the segments in turn: a lost one comes round again).
        """
        c, msgs = self.codec, self.contract.messages
        raws: dict = {}
        for ref, val in ((self._mode_ref, mode), (self._road_ref, road_class),
                         (self._offer_ref, self.version)):
            if ref is not None:
                raws.setdefault(ref.message, {})[ref.signal] = int(val)
        out = [(msgs[n].frame_id, c.encode(n, raw), msgs[n].is_fd) for n, raw in raws.items()]
        if self.in_transfer:
            seg = self._segments[self._next % len(self._segments)]
            self._next += 1
            name = self.contract.curve_segment
            out.append((msgs[name].frame_id, c.protect(name, seg), msgs[name].is_fd))
            self.sent_segments += 1
        return out

    def on_frame(self, frame_id, data):
        """Take a frame from the ECU: its reported active curve (an accepted EcuStatus)."""
        if self._ack_ref is None:
            return
        dec = self.codec.decode(frame_id, data)
        if dec is not None and dec.accepted and dec.name == self._ack_ref.message:
            self.acked = int(dec.raw[self._ack_ref.signal])


class SplitEcu:
    """The ECU's end of the split and its curve loop (see the module docstring).

    Parameters
    ----------
    contract : damper_control.can.contract.Contract
        A map with ``curve_segment``, ``mode`` and ``road_class``.
    m : int
        Dampers.
    c_min, c_max : float
        The damper's coefficient range (N s/m), the law's clamp.
    inverse : tuple
        The damper map's inverse
        (:meth:`~damper_control.core.damper_map.DamperMap.inverse_arrays`).
    cutoff_hz : float
        The v_d estimator's cut-off (position-only sensors).
    fallback_current : float
        A without a curve, in ``off`` and ``passive``.
    curve : damper_control.core.curves.MultipointCurve or None
        The curve the ECU was flashed with (version 0), or None.
    """

    def __init__(self, contract, m, c_min, c_max, inverse, cutoff_hz, fallback_current,
                 curve=None):
        self.contract = contract
        self._mode_ref, self._road_ref = _check_split(contract)
        self.codec = Codec(contract)
        self.receiver = curve_link.CurveReceiver(active=curve,
                                                 version=None if curve is None else 0)
        self.c_min, self.c_max = float(c_min), float(c_max)
        self._inverse = inverse
        self.fallback_current = float(fallback_current)
        self.mode = CURVE_MODE
        self.road_class = ROAD_UNKNOWN
        self.counts: dict = {}   # refused frames: '<message>.<cause>', 'mode', 'timeout'
        period_ns = NS_PER_S / contract.rate
        self._timeout_ns = int(round(contract.timeout_periods * period_ns))
        self._cmd_ns = None
        self._timed_out = False
        self._est = VelocityEstimator(m, cutoff_hz)
        self.v = np.zeros(m)
        self.coefficient = np.full(m, np.nan)
        self.out = np.full(m, self.fallback_current)
        self._zeros = np.zeros(m)
        self.curve = None
        self._p = None
        self.curve_version = None   # the version the last cycle ran (None: no curve)

    def _count(self, key):
        self.counts[key] = self.counts.get(key, 0) + 1

    def on_frame(self, frame_id, data, t_ns):
        """Take a frame from the package (received at ``t_ns``); others are ignored."""
        dec = self.codec.decode(frame_id, data)
        if dec is None or self.contract.messages[dec.name].direction != 'tx':
            return
        if not dec.accepted:
            self._count(f'{dec.name}.{dec.cause}')
            return
        if dec.name == self.contract.curve_segment:
            self.receiver.feed(bytes(data))
            return
        if dec.name == self._mode_ref.message:
            mode = int(dec.raw[self._mode_ref.signal])
            if mode == CURVE_MODE or mode in FALLBACK_MODES:
                self.mode = mode
            else:
                self._count('mode')
            self._cmd_ns, self._timed_out = t_ns, False
        if dec.name == self._road_ref.message:
            self.road_class = int(dec.raw[self._road_ref.signal])

    def cycle(self, stamp_ns, position, velocity=None):
        """Run one ECU cycle on the sensors: ``position (m,)`` m, ``velocity (m,)`` or None.

        Takes the active curve once (a switch lands at this sample for every corner), the
        v_d of the sensor or the estimate from positions, the curve law and the valve
        current; returns the currents ``(m,)`` A (the ECU's own buffer).
        """
        if (self._cmd_ns is not None and not self._timed_out
                and stamp_ns - self._cmd_ns > self._timeout_ns):
            self._timed_out = True
            self._count('timeout')
        curve = self.receiver.active
        if curve is not self.curve:
            self.curve = curve
            self._p = np.ascontiguousarray(curve.packed, dtype=np.float64)
        self.curve_version = None if curve is None else self.receiver.version
        if velocity is None:
            self._est.update(position, stamp_ns, self.v)
        else:
            self.v[:] = velocity
        if self.mode != CURVE_MODE or self.curve is None:
            self.coefficient[:] = math.nan
            self.out[:] = self.fallback_current
            return self.out
        z = self._zeros
        laws.commands(laws.CURVE, self._p, self.v, z, z, z, self.c_min, self.c_max,
                      self.coefficient)
        dmap.currents_for_coefficients(*self._inverse, self.v, self.coefficient, self.out)
        return self.out

    def refused(self):
        """Return every refusal count: the frames' (E2E, mode, timeout) and the curve's."""
        out = dict(self.counts)
        for cause, n in self.receiver.refused.items():
            if n:
                out[f'curve.{cause}'] = n
        return out


def set_curve(cset, road_class, speed_kmh):
    """Return a curve set's curve at an ISO class (0-7: A-H) and speed as one curve.

    The set's weights at that class coordinate and speed
    (:meth:`~damper_control.core.curve_set.CurveSet.class_weights`: the two neighbouring
    grid speeds, a class outside the set's grades its nearest) and their coefficient blend
    (:meth:`~damper_control.core.curve_set.CurveSet.blended_packed`), a
    :class:`~damper_control.core.curves.MultipointCurve`: at a grid cell, that cell's curve.
    ValueError for a set that does not blend by coefficients.
    """
    p = cset.blended_packed(cset.class_weights(float(road_class), float(speed_kmh)))
    n = int(p[1])
    return curves.MultipointCurve(cset.c_min, cset.c_max, p[2:2 + n].copy(), p[2 + n:].copy())


class SetSchedule:
    """The package's side of a curve set in the split: offers the curve of class and speed.

    ``speed_step_kmh``: the speed is taken in steps of this size (a new curve only when it
    moves to another step, not on every km/h); an unknown class (:data:`ROAD_UNKNOWN`) is
    the set's default grade.
    """

    def __init__(self, sender, cset, speed_step_kmh=5.0):
        if not speed_step_kmh > 0:
            raise ValueError(f'speed_step_kmh: expected > 0, got {speed_step_kmh!r}')
        self.sender = sender
        self.cset = cset
        self.step = float(speed_step_kmh)
        self._default = ROAD_CLASSES.index(cset.default_grade)
        self.key = None

    def update(self, road_class, speed_kmh):
        """Offer the curve of ``road_class`` at ``speed_kmh`` if it is new; -> version or None."""
        rc = self._default if road_class == ROAD_UNKNOWN else int(road_class)
        key = (rc, self.step * round(float(speed_kmh) / self.step))
        if key == self.key:
            return None
        self.key = key
        return self.sender.offer(set_curve(self.cset, *key))
