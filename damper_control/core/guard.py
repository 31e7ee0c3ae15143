"""The sample guard: per-sample checks, graded fail-safe, watchdog and hysteresis (ROS-free).

:class:`SampleGuard` turns decoded sensor samples (arrays and stamps) into damping commands.
It is what ``controller_node`` runs for every message, and what a replay of a recorded bag
calls to reproduce the node's commands bit for bit (see :meth:`SampleGuard.ride`). It never
reads a clock: time comes as the sample stamp (sensor time, int ns) and as ``rx_ns`` / the
watchdog tick's ``now_ns`` (the node clock, int ns). Its state is explicit (attributes
listed below); every buffer is allocated once, in the constructor.

Per-sample checks (per damper): a damper whose name is missing from the message or present
twice, or whose position / velocity (and, in the body modes, its sprung and unsprung
velocity and sprung acceleration) is NaN, inf or beyond the plausibility limits
(``max_deflection``, ``max_velocity``, ``max_accel``) is *invalid* for that sample, and so
is a *stuck* damper: its raw position and velocity bit for bit those of the previous
accepted sample for ``stuck_samples`` samples in a row while another damper's change (with
one damper: alone; every damper frozen is a vehicle at rest, not a fault). A
message that cannot be attributed to dampers (arrays whose length is neither 0 nor the
number of names, no position and no velocity) makes every damper invalid. A message whose
stamp is not after the previous sample's (or is beyond builtin_interfaces/Time) cannot be
placed in time: it is answered with ``failsafe_c`` on every damper and changes no stage
(only the recovery counts restart); a sensor clock that restarts behind the old one is
adopted after ``max(recovery_samples, 1)`` consecutive increasing stamps behind it (every
damper then enters failsafe). Undecodable bytes are the caller's to detect
(:meth:`SampleGuard.reject`).

Graded fail-safe, per damper (``STAGES``; the stage of every damper is in ``stage``)::

            valid sample                  invalid for > substitute_time
    ok <------------------- substitute ---------------------------------+
     |  invalid, last valid                                             v
     |  <= substitute_time ago                           +--------- failsafe <--+
     +-------------------------------------------------->|  recovery_samples+1  |
        invalid, no valid value to substitute,           |  valid in a row: ok  |
        or the watchdog (no valid sample for             |                      |
        sensor_timeout)                                  | latch_count entries  |
                                                         | within latch_window  |
                                                         v                      |
                                                      latched ---- reset() -----+

- **ok**: the law's command from this sample's values.
- **substitute** (entry: the damper is invalid and its last valid sample is at most
  ``substitute_time`` s of sensor time old; exit: a valid sample -> ok, or the age exceeds
  ``substitute_time`` -> failsafe). The law is served with the damper's last valid values
  (velocity, measured or estimated from positions by
  :class:`damper_control.core.estimator.VelocityEstimator`, and in the body modes its body
  velocities and acceleration). ``substitute_time = 0`` turns the stage off.
- **failsafe** (entry: as drawn; exit: ``recovery_samples`` valid samples in a row are still
  answered with failsafe_c, the next one is served: -> ok). Command ``failsafe_c``.
- **latched** (entry: the ``latch_count``-th failsafe entry of that damper within
  ``latch_window`` s of sensor time; exit: only :meth:`SampleGuard.reset` (the node's
  ``~/reset_failsafe`` service) or a new guard (the node's configure): -> failsafe, then
  the recovery as above). Command ``failsafe_c``. ``latch_count = 0`` turns it off.

Watchdog: armed by the first valid sample (a sample with at least one valid damper).
:meth:`SampleGuard.tick` at node-clock time ``now_ns``: when no valid sample was received
for ``sensor_timeout`` (``now_ns - rx_ns`` of the last one), every damper not latched
enters failsafe and failsafe_c is commanded on every damper, stamped on the sensor clock
(the last valid sample's stamp plus ``now_ns - rx_ns``), again at every ``watchdog_period``
while no valid sample comes. ``tick`` returns when it wants to be
called next: at the timeout itself (``rx_ns + sensor_timeout``), so a caller that schedules
its timer by that return value commands failsafe within its own timer latency of the
timeout, whatever the sample period.

Body modes (the law needs body motion): ride height and body motion of one stamp are paired;
the answer leaves when both arrived. A ride-height sample whose body message never came is
answered, with the body data held, when the next ride-height sample or a body message of
another stamp arrives (``body_stale``).

Mode clipped_lq (a body mode: it needs the body accelerometer) keeps a state per damper,
its Kalman filter (:class:`damper_control.core.lq.LqState`): every answer corrects it with
the valid dampers' samples (deflection, v_d, acceleration; a held body message's values
when the body data are stale) and predicts it with the commands sent, failsafe_c
included. A damper in the substitute stage is served from the filter's prediction, not
from its last values; a restarted sensor clock starts the filter at rest again.

Every command is either the law's value (clamped by :func:`damper_control.core.laws.commands`
to [c_min, c_max]) or ``failsafe_c`` (validated within them). Commands go to ``emit(stamp,
out)``; ``out`` is the guard's own ``(m,)`` buffer, valid only during the call (copy or
encode it there).

Valve currents (a damper map, :func:`damper_control.core.control_params.build_valve`): the
guard built with ``valve`` (a :class:`damper_control.core.damper_map.ValveCommand`) also
fills ``current`` ``(m,)`` (A) before every ``emit``: the map's inverse of each command at
the damper's velocity, and in the failsafe stage (failsafe, latched, and every failsafe
command: watchdog, bad stamp, undecodable, deactivate) the valve's ``failsafe_current``, a
medium-hard setting, never the inverse of failsafe_c. Like ``out`` it is valid only during
the call. What a dead controller leaves (no current at all) is the valve's de-energized
behaviour, a property of the map (``DamperMap.deenergized``), not of the guard.

Replay (a recorded bag -> the node's commands, bit for bit): build the guard as the node's
configure does, ``SampleGuard(build_law(params), GuardConfig.from_values(params), emit)``
(both of :mod:`damper_control.core.control_params`) with the node's parameters (a missing
one comes from config/controller.yaml, as in the node), then feed the recorded messages in
their order: :meth:`SampleGuard.ride` for each ride_height message (``stamp``,
``position``, ``velocity``, ``names``, ``n_effort`` as decoded, ``rx_ns`` = its receive
time on the watchdog's clock: in a lockstep run the stamp), :meth:`SampleGuard.body` for
each body_motion message, and :meth:`SampleGuard.tick` where the node's watchdog ran (its
commands carry the tick time as stamp). The node calls exactly these; its fast path
:meth:`SampleGuard.ride_fixed` gives the same commands as ``ride`` (tested).

State (read by the node's diagnostics; write none of it): ``stage`` (m,) int8,
``failsafe_samples`` / ``substituted`` / ``entries`` (m,) int64 per damper, counters
``handled``, ``rejected``, ``failsafe_sent``, ``failsafe_entries`` (episodes: from no damper
in failsafe to some), ``body_stale``, ``estimated``, ``faults`` (cause -> count),
``last_fault`` (text), ``timed_out``, ``events`` (bounded list of (level, text) for the
caller to log off the sample path).
"""

import math
import operator

import numpy as np

from damper_control.core import laws
from damper_control.core.dampers import body_motion_names
from damper_control.core.estimator import VelocityEstimator
from damper_control.core.lq import LqState

STAGES = ('ok', 'substitute', 'failsafe', 'latched')
OK, SUBSTITUTE, FAILSAFE, LATCHED = range(4)
# Fault causes (``faults[cause]``; body_motion ones as ``body.<cause>``).
FAULT_CAUSES = ('nonfinite', 'out_of_range', 'missing_name', 'duplicate_name', 'unknown_name',
                'wrong_length', 'no_data', 'stamp_not_increasing', 'undecodable',
                'internal_error', 'stuck')
STAMP_LIMIT = (1 << 31) * 1_000_000_000  # builtin_interfaces/Time: int32 seconds
_NEVER = -(1 << 62)
_EVENTS_MAX = 100


class SampleGuard:
    """Per-sample checks, graded fail-safe and watchdog for m dampers (module docstring).

    ``law``: a :class:`~damper_control.core.control_params.ControlLaw` (its ``dampers`` fix m
    and the order of every array); ``config``: a
    :class:`~damper_control.core.control_params.GuardConfig`; ``emit(stamp_ns, out)``
    receives every command (``out`` (m,) is reused: copy or encode it during the call);
    ``valve``: a :class:`~damper_control.core.damper_map.ValveCommand`
    (:func:`~damper_control.core.control_params.build_valve`) or None, with which
    ``current`` (m,) holds the valve currents of each command during emit.

    The per-sample entry points, each returning the number of commands emitted:
    :meth:`ride` (a decoded ride_height message; the node's fast path hands the values of
    its fixed layout, ``names=None``), :meth:`body` (body_motion, the body modes),
    :meth:`reject` (a message the caller could not decode). :meth:`tick` is the watchdog.
    """

    def __init__(self, law, config, emit, valve=None):
        self.law = law
        self.config = config
        self._emit = emit
        self.valve = valve
        self.names = law.dampers
        m = self.m = len(law.dampers)
        self.body_names = body_motion_names(law.dampers)
        # Raw values of one message, in damper order: positions then velocities.
        self._pv = np.zeros(2 * m)
        self._pos = self._pv[:m]
        self._vel = self._pv[m:]
        # The law's inputs (what laws.commands reads) and the output buffer; v is the
        # message's velocity buffer itself (or the estimate written over it): no copy.
        self.v = self._vel
        self.zs = np.zeros(m)
        self.zsa = np.zeros(m)
        self.zu = np.zeros(m)
        # The graded path's body inputs: the latest body data with substitutes written in,
        # so that a substitute never overwrites the body data a later held answer uses.
        self._zs_in = np.zeros(m)
        self._zsa_in = np.zeros(m)
        self._zu_in = np.zeros(m)
        self.out = np.zeros(m)
        self.current = np.zeros(m)  # valve currents of out (A), with a valve
        self._abs = np.zeros(2 * m)
        self._okpv = np.zeros(2 * m, dtype=bool)
        self.ok = np.zeros(m, dtype=bool)  # per damper: valid in the latest sample
        self._ok_true = False  # ok is all True (so the fast path need not fill it)
        self._body_raw = np.zeros(3 * m)  # zs, zu, zsa of the latest body message
        self._babs = np.zeros(3 * m)
        self._bok = np.zeros(3 * m, dtype=bool)
        self.body_ok = np.ones(m, dtype=bool)
        self._body_all_ok = True
        self._estimator = VelocityEstimator(m, config.velocity_cutoff_hz)
        # Mode clipped_lq: the law's own state per damper (its Kalman filter; core/lq.py).
        self._lq = LqState(law.lq, m, law.c_min) if law.lq is not None else None
        # Stuck sensors: the previous accepted raw values (positions then velocities) and
        # each damper's count of identical ones in a row, as Python lists: the per-sample
        # test is one map of operator.eq over floats, cheaper than numpy for a few dampers.
        self._stuck_prev = [math.nan] * (2 * m)
        self._stuck_run = [0] * m
        self._stuck_any = False  # some count is not 0
        # Substitutes: the last valid values per damper.
        self.v_sub = np.zeros(m)
        self.zs_sub = np.zeros(m)
        self.zsa_sub = np.zeros(m)
        self.zu_sub = np.zeros(m)
        # Stages.
        self.stage = np.zeros(m, dtype=np.int8)
        self.last_good = np.full(m, _NEVER, dtype=np.int64)  # sensor time, ns
        # The stamp of the latest fast-path answer (every damper valid): last_good of every
        # damper, written into last_good only when the stage machine runs.
        self._last_fast = _NEVER
        self.good_run = np.zeros(m, dtype=np.int64)
        self._entry_ring = np.full((m, max(config.latch_count, 1)), _NEVER, dtype=np.int64)
        self._entry_pos = np.zeros(m, dtype=np.int64)
        self._abnormal = False  # some damper not ok: the stage machine runs
        # Counters.
        self.failsafe_samples = np.zeros(m, dtype=np.int64)
        self.substituted = np.zeros(m, dtype=np.int64)
        self.entries = np.zeros(m, dtype=np.int64)
        self.handled = 0
        self.rejected = 0
        self.failsafe_sent = 0
        self.failsafe_entries = 0
        self.latches = 0
        self.body_stale = 0
        self.estimated = 0
        self.faults = dict.fromkeys(FAULT_CAUSES, 0)
        self.faults.update(dict.fromkeys((f'body.{c}' for c in FAULT_CAUSES), 0))
        self.last_fault = ''
        self.events = []
        self._last_log = _NEVER
        self._faults_logged = 0
        # Time.
        self.last_stamp = -1  # the latest accepted sample stamp (sensor time)
        self._last_answer = -1
        self._back_stamp = -1
        self._back_run = 0
        self.rx_last = None  # node clock of the latest valid sample (None: not armed)
        self._rx_stamp = -1  # that sample's stamp (sensor time)
        self.timed_out = False
        self._next_repeat = 0
        # Body pairing.
        self._body_stamp = -1
        self._pending = None  # stamp of a ride sample waiting for its body message
        self._set_limits(config)

    def warm_up(self):
        """Compile (or load from the cache) the sample path's kernels, off the path.

        The v_d estimator and, with a valve, the current map, on scratch arrays of the
        guard's own types (numba specializes on them); the guard's state is untouched. With
        an empty numba cache the first sample compiled them: 29 s on 2 busy cores, and a
        lockstep ECU went on without that sample's answer.
        """
        m = self.m
        position, v = np.zeros(2 * m)[:m], np.zeros(2 * m)[m:]  # as _pos, _vel
        est = VelocityEstimator(m, self.config.velocity_cutoff_hz)
        est.update(position, 0, v)
        est.update(position, 1_000_000, v)
        if self.valve is not None:
            self.valve.currents(v, np.zeros(m), np.zeros(m))

    def _set_limits(self, config):
        m = self.m
        self._lim_pv = np.concatenate([np.full(m, config.max_deflection),
                                       np.full(m, config.max_velocity)])
        self._lim_seq = tuple(self._lim_pv.tolist())
        self._lim_body = np.concatenate([np.full(2 * m, config.max_velocity),
                                         np.full(m, config.max_accel)])
        self._timeout_ns = int(round(config.sensor_timeout * 1e9))
        self._period_ns = int(round(config.watchdog_period * 1e9))
        self._sub_ns = int(round(config.substitute_time * 1e9))
        self._window_ns = int(round(config.latch_window * 1e9))
        self._stuck_n = int(config.stuck_samples)

    # -- changes between two samples
    def replace(self, law=None, config=None):
        """Swap in a new law and/or config of the same dampers (between two samples).

        The stages, counters and substitutes carry over. A change of the dampers or of the
        estimator's cutoff needs a new guard (ValueError).
        """
        if law is not None:
            if law.dampers != self.names:
                raise ValueError('replace: other dampers need a new SampleGuard')
            if law.needs_body and not self.law.needs_body:
                self._body_stamp = -1
                self.body_ok.fill(True)
                self._body_all_ok = True
            self.law = law
            if law.lq is None:
                self._lq = None
            elif self._lq is None or self._lq.lq.identity != law.lq.identity:
                self._lq = LqState(law.lq, self.m, law.c_min)  # starts at rest
            if not law.needs_body:
                self._pending = None
        if config is not None:
            if config.velocity_cutoff_hz != self.config.velocity_cutoff_hz:
                raise ValueError('replace: another velocity_cutoff_hz needs a new SampleGuard')
            if config.latch_count != self.config.latch_count:
                self._entry_ring = np.full((self.m, max(config.latch_count, 1)), _NEVER,
                                           dtype=np.int64)
                self._entry_pos.fill(0)
            self.config = config
            self._set_limits(config)

    def reset(self):
        """Clear every latch (the operator's reset): latched dampers go to failsafe.

        They then recover as from any failsafe (``recovery_samples`` valid samples). Returns
        the names of the dampers unlatched.
        """
        freed = tuple(self.names[i] for i in range(self.m) if self.stage[i] == LATCHED)
        for i in range(self.m):
            if self.stage[i] == LATCHED:
                self.stage[i] = FAILSAFE
                self.good_run[i] = 0
        self._entry_ring.fill(_NEVER)
        if freed:
            self._event('warn', f'latch reset by the operator: {", ".join(freed)} in '
                        'failsafe until they recover')
        return freed

    # -- per-sample entry points
    def ride(self, stamp, position, velocity, rx_ns, names=None, n_effort=0):
        """Handle one ride_height sample; returns the number of commands emitted (0-2).

        The function a replay calls, with the arrays of a recorded message, to get the
        node's commands: ``stamp`` (int ns, the header stamp); ``position``, ``velocity``:
        the message's arrays (any length, possibly empty; None = empty); ``names``: the
        message's joint names (None: exactly the guard's dampers in order, the node's fast
        path); ``n_effort``: the length of its effort array; ``rx_ns``: when it was
        received, on the clock of :meth:`tick` (a replay of a lockstep run passes the
        stamp). Commands go to ``emit``: this sample's answer, and first, in the body modes,
        the held answer of a previous sample whose body data never came.
        """
        m = self.m
        n_p = 0 if position is None else len(position)
        n_v = 0 if velocity is None else len(velocity)
        if n_p == m and n_v == m and n_effort in (0, m) and (
                names is None or tuple(names) == self.names):
            return self.ride_fixed(stamp, position, velocity, rx_ns)
        n_out = self._flush_pending()
        names = self.names if names is None else names
        return n_out + self._ride_general(stamp, position, velocity, rx_ns, names, n_effort)

    def ride_fixed(self, stamp, position, velocity, rx_ns, values=None):
        """Handle the fast path of :meth:`ride`: positions, velocities ``(m,)`` in damper order.

        ``values``: instead, one ``(2m,)`` sequence of positions then velocities (the
        node's fixed-layout decoder gives that). Same result as :meth:`ride`.
        """
        n_out = self._flush_pending() if self._pending is not None else 0
        if values is not None:
            self._pv[:] = values
            # NaN fails every comparison: one chained test per value catches NaN, inf and
            # range at once (on the decoder's tuple: cheaper than numpy for a few dampers).
            all_ok = True
            for x, lim in zip(values, self._lim_seq):
                if not -lim <= x <= lim:
                    all_ok = False
                    break
        else:
            self._pos[:] = position
            self._vel[:] = velocity
            np.abs(self._pv, out=self._abs)
            np.less_equal(self._abs, self._lim_pv, out=self._okpv)
            all_ok = bool(self._okpv.all())
        if not (self.last_stamp < stamp < STAMP_LIMIT) and self._bad_stamp(stamp):
            return n_out + (1 if -STAMP_LIMIT <= stamp < STAMP_LIMIT else 0)
        self.last_stamp = stamp
        if self._back_run:
            self._back_run = 0
            self._back_stamp = -1
        ok = self.ok
        if all_ok:
            if not self._ok_true:
                ok.fill(True)
                self._ok_true = True
        else:
            m = self.m
            np.abs(self._pv, out=self._abs)
            np.less_equal(self._abs, self._lim_pv, out=self._okpv)
            np.logical_and(self._okpv[:m], self._okpv[m:], out=ok)
            self._ok_true = False
            self._value_faults(range(m), self._pos, self._vel, ok)
        if self._stuck_n and self._stuck(self._pv.tolist() if values is None else values, ok):
            all_ok = False
        self._estimator.reset()
        return n_out + self._accept(stamp, rx_ns, all_ok)

    def _flush_pending(self):
        """Answer a held body-mode sample whose body message never came (0 or 1 command)."""
        if self._pending is None:
            return 0
        self.body_stale += 1
        return self._answer(self._pending)

    def _ride_general(self, stamp, position, velocity, rx_ns, names, n_effort):
        position = () if position is None else position
        velocity = () if velocity is None else velocity
        n = len(names)
        sizes = (len(position), len(velocity), int(n_effort))
        if not (self.last_stamp < stamp < STAMP_LIMIT) and self._bad_stamp(stamp):
            return 1 if -STAMP_LIMIT <= stamp < STAMP_LIMIT else 0
        self._accept_stamp(stamp)
        ok = self.ok
        self._ok_true = False
        m = self.m
        if any(k not in (0, n) for k in sizes) or not n or not (sizes[0] or sizes[1]):
            if any(k not in (0, n) for k in sizes):
                self._fault('wrong_length', f'ride_height: arrays of lengths {sizes} '
                            f'(position, velocity, effort) for {n} names')
            else:
                self._fault('no_data', f'ride_height: {n} names, neither position nor '
                            'velocity')
            ok.fill(False)
            return self._accept(stamp, rx_ns)
        if self._lq is not None and not sizes[0]:
            # The filter needs the deflection: a velocity-only message is no sample for it.
            self._fault('no_data', f'ride_height: no position for {n} names (mode '
                        'clipped_lq needs the deflection)')
            ok.fill(False)
            return self._accept(stamp, rx_ns)
        order = self.names_order(names, self.names, 'ride_height')
        has_p, has_v = sizes[0] > 0, sizes[1] > 0
        for i, j in enumerate(order):
            ok[i] = j >= 0
            self._pos[i] = position[j] if has_p and j >= 0 else 0.0
            self._vel[i] = velocity[j] if has_v and j >= 0 else 0.0
        self._value_faults(order, self._pos if has_p else None, self._vel if has_v else None,
                           ok)
        if self._stuck_n:
            self._stuck(self._pv.tolist(), ok)
        if has_v:
            self._estimator.reset()
        else:
            # Position only: estimate v_d; an invalid damper's estimator input is held.
            for i in range(m):
                if not ok[i]:
                    self._pos[i] = self._estimator.last_position(i)
            self._estimator.update(self._pos, stamp, self.v)
            self.estimated += 1
            vl = self.config.max_velocity
            for i in range(m):
                if ok[i] and not -vl <= self.v[i] <= vl:
                    self._fault('out_of_range', f'ride_height {self.names[i]}: estimated '
                                f'velocity {self.v[i]} (limit {vl})')
                    ok[i] = False
        return self._accept(stamp, rx_ns)

    def body(self, stamp, names, velocity, effort, n_position=0):
        """Handle one body_motion message (body modes); returns the commands emitted (0-1).

        ``names`` None: the guard's ``body_names`` in order (the fast path), ``velocity``
        and ``effort`` ``(2m,)``. Otherwise the message's names and arrays as they came.
        """
        m = self.m
        # A held sample is answered with the body data it was held with, before they go.
        n_out = self._flush_pending() if self._pending not in (None, stamp) else 0
        raw = self._body_raw
        bok = self.body_ok
        velocity = () if velocity is None else velocity
        effort = () if effort is None else effort
        if len(velocity) == 2 * m and len(effort) == 2 * m and n_position in (0, 2 * m) and (
                names is None or tuple(names) == self.body_names):
            raw[:2 * m] = velocity
            raw[2 * m:] = effort[0::2]
            bok.fill(True)
        else:
            names = self.body_names if names is None else names
            n = len(names)
            sizes = (int(n_position), len(velocity), len(effort))
            raw.fill(0.0)
            bok.fill(False)
            if any(k not in (0, n) for k in sizes) or not (sizes[1] and sizes[2]):
                cause = 'body.no_data' if n and all(k in (0, n) for k in sizes) else \
                    'body.wrong_length'
                self._fault(cause, f'body_motion: arrays of lengths {sizes} for {n} names '
                            '(velocity and effort needed)')
            else:
                order = self.names_order(names, self.body_names, 'body_motion', 'body.')
                for i in range(m):
                    js, ju = order[2 * i], order[2 * i + 1]
                    if js >= 0 and ju >= 0:
                        bok[i] = True
                        raw[2 * i] = velocity[js]
                        raw[2 * i + 1] = velocity[ju]
                        raw[2 * m + i] = effort[js]
        np.abs(raw, out=self._babs)
        np.less_equal(self._babs, self._lim_body, out=self._bok)
        if not self._bok.all():
            bad = self._bok
            for i in range(m):
                if bok[i] and not (bad[2 * i] and bad[2 * i + 1] and bad[2 * m + i]):
                    zs, zu, za = raw[2 * i], raw[2 * i + 1], raw[2 * m + i]
                    fin = math.isfinite(zs) and math.isfinite(zu) and math.isfinite(za)
                    self._fault('body.out_of_range' if fin else 'body.nonfinite',
                                f'body_motion {self.names[i]}: velocities {zs}, {zu}, '
                                f'acceleration {za} (limits {self.config.max_velocity}, '
                                f'{self.config.max_accel})')
                    bok[i] = False
        self._body_all_ok = bool(bok.all())
        self.zs[:] = raw[0:2 * m:2]
        self.zu[:] = raw[1:2 * m:2]
        self.zsa[:] = raw[2 * m:]
        self._body_stamp = stamp
        if self._pending == stamp:
            return n_out + self._answer(stamp)
        return n_out

    def reject(self, cause, text, stamp=None):
        """Count a message the caller could not use (e.g. undecodable); answer failsafe_c.

        ``stamp``: the message's stamp when readable (then failsafe_c on every damper is
        emitted with it), else None. Returns the commands emitted (0-1).
        """
        self._whole_fault(cause, f'ride_height: {text}')
        return self._send_failsafe(stamp) if stamp is not None else 0

    def command_failsafe(self, stamp):
        """Emit failsafe_c on every damper once, stamped ``stamp`` (e.g. at deactivate)."""
        return self._send_failsafe(stamp)

    def sensor_time(self, now_ns):
        """Return node-clock time ``now_ns`` on the sensor clock (ns), for a command's stamp.

        Commands are stamped in the samples' time base, so a command that answers no sample
        (the watchdog's, the one at deactivate) still sorts among the answers in a bag or on
        the bus: the latest valid sample's stamp plus the node-clock time since it came, and
        never before the latest stamp seen. ``now_ns`` itself before any valid sample.
        """
        if self.rx_last is None:
            return now_ns
        return max(self._rx_stamp + (now_ns - self.rx_last), self.last_stamp + 1)

    def tick(self, now_ns):
        """Run the watchdog at node-clock time ``now_ns``; returns the next due time (ns).

        Emits failsafe_c on every damper when no valid sample came for sensor_timeout, then
        every watchdog_period while none comes, stamped on the sensor clock
        (:meth:`sensor_time`).
        """
        if self.rx_last is None:
            return now_ns + self._period_ns
        due = self.rx_last + self._timeout_ns
        if now_ns < due:
            return due
        if not self.timed_out:
            self.timed_out = True
            t_entry = self.last_stamp + self._timeout_ns
            for i in range(self.m):
                self.good_run[i] = 0
                if self.stage[i] < FAILSAFE:
                    self._enter_failsafe(i, t_entry)
            self._event('error', f'failsafe: no valid sample for '
                        f'{self.config.sensor_timeout * 1e3:g} ms; commanding failsafe_c = '
                        f'{self.config.failsafe_c} N s/m on every damper')
            self._next_repeat = now_ns
        if now_ns >= self._next_repeat:
            self._send_failsafe(self.sensor_time(now_ns))
            self._next_repeat = now_ns + self._period_ns
        return self._next_repeat

    # -- the stage machine
    def _accept_stamp(self, stamp):
        self.last_stamp = stamp
        if self._back_run:
            self._back_run = 0
            self._back_stamp = -1

    def _accept(self, stamp, rx_ns, all_ok=False):
        """Grade the checked sample (``self.ok``) and answer it (or wait for its body)."""
        ok = self.ok
        if all_ok or ok.any():
            self.rx_last = rx_ns
            self._rx_stamp = stamp
            if self.timed_out:
                self.timed_out = False
                self._event('info', 'valid samples again after the sensor timeout')
        else:
            self.good_run.fill(0)
        if self.law.needs_body and self._body_stamp != stamp:
            self._pending = stamp
            return 0
        return self._answer(stamp, all_ok)

    def _answer(self, stamp, all_ok=False):
        """Compute and emit the answer of sample ``stamp`` from the checked values."""
        self._pending = None
        if stamp <= self._last_answer:
            return 0
        ok = self.ok
        law = self.law
        if law.needs_body and not self._body_all_ok:
            ok &= self.body_ok
            self._ok_true = all_ok = False
        if not self._abnormal and (all_ok or ok.all()):
            # The fast path: every damper valid and ok.
            if law.needs_body:
                self.zs_sub[:] = self.zs
                self.zsa_sub[:] = self.zsa
                self.zu_sub[:] = self.zu
            self.v_sub[:] = self.v
            self._last_fast = stamp
            lq = self._lq
            if lq is None:
                laws.commands(law.code, law.params, self.v, self.zs, self.zsa, self.zu,
                              law.c_min, law.c_max, self.out)
            else:
                lq.command(self._pos, self.v, self.zsa, lq.use_all, law.c_min, law.c_max,
                           self.out)
                lq.advance(self.out)
        else:
            self._grade(stamp)
        if self.valve is not None:
            self._currents()
        self._emit(stamp, self.out)
        self._last_answer = stamp
        self.handled += 1
        return 1

    def _grade(self, T):
        """Run the per-damper stage machine for one answer at sensor time T (module doc)."""
        ok = self.ok
        st = self.stage
        law = self.law
        fs = self.config.failsafe_c
        any_fs = False
        if self._last_fast != _NEVER:
            self.last_good.fill(self._last_fast)
            self._last_fast = _NEVER
        zs, zsa, zu = self._zs_in, self._zsa_in, self._zu_in
        zs[:] = self.zs
        zsa[:] = self.zsa
        zu[:] = self.zu
        for i in range(self.m):
            s = st[i]
            if ok[i]:
                self.last_good[i] = T
                self.v_sub[i] = self.v[i]
                self.zs_sub[i] = self.zs[i]
                self.zsa_sub[i] = self.zsa[i]
                self.zu_sub[i] = self.zu[i]
                if s == SUBSTITUTE:
                    st[i] = OK
                elif s == FAILSAFE:
                    self.good_run[i] += 1
                    if self.good_run[i] > self.config.recovery_samples:
                        st[i] = OK
                        self._event('info', f'{self.names[i]}: {self.good_run[i] - 1} valid '
                                    'samples after failsafe: normal control resumes')
            else:
                self.good_run[i] = 0
                if s <= SUBSTITUTE:
                    if T - self.last_good[i] <= self._sub_ns:
                        st[i] = SUBSTITUTE
                    else:
                        self._enter_failsafe(i, T)
            if st[i] == SUBSTITUTE:
                self.v[i] = self.v_sub[i]
                zs[i] = self.zs_sub[i]
                zsa[i] = self.zsa_sub[i]
                zu[i] = self.zu_sub[i]
                self.substituted[i] += 1
            elif st[i] >= FAILSAFE:
                self.v[i] = 0.0  # a finite input for the law; its value is replaced below
                any_fs = True
        lq = self._lq
        if lq is None:
            laws.commands(law.code, law.params, self.v, zs, zsa, zu, law.c_min, law.c_max,
                          self.out)
        else:
            # The filter takes only the valid dampers' samples: the others keep its
            # prediction (their substitute is the filter's own, not the last values).
            lq.command(self._pos, self.v, zsa, ok, law.c_min, law.c_max, self.out)
        for i in range(self.m):
            if st[i] >= FAILSAFE:
                self.out[i] = fs
                self.failsafe_samples[i] += 1
        if lq is not None:
            lq.advance(self.out)  # the commands sent, failsafe_c included
        if any_fs:
            self.failsafe_sent += 1
        if any_fs or not ok.all():
            self.rejected += 1
        self._abnormal = bool((st != OK).any())

    def _enter_failsafe(self, i, T):
        """Damper i enters failsafe at sensor time T (or latches: latch_count in the window)."""
        if not (self.stage >= FAILSAFE).any():
            self.failsafe_entries += 1
        self.stage[i] = FAILSAFE
        self.good_run[i] = 0
        self.entries[i] += 1
        self._abnormal = True
        n = self.config.latch_count
        if n == 0:
            return
        ring = self._entry_ring[i]
        p = self._entry_pos[i]
        ring[p] = T
        p = (p + 1) % ring.size
        self._entry_pos[i] = p
        if T - ring[p] <= self._window_ns:  # ring[p]: the n-th latest entry
            self.stage[i] = LATCHED
            self.latches += 1
            self._event('error', f'{self.names[i]}: {n} failsafe entries within '
                        f'{self.config.latch_window:g} s: latched in failsafe until reset '
                        '(~/reset_failsafe) or reconfigured')

    def _bad_stamp(self, stamp):
        """Handle a stamp not after the previous one (or beyond Time): True if rejected.

        A rejected stamp within Time is answered with failsafe_c (the caller counts it).
        """
        if stamp >= STAMP_LIMIT or stamp < -STAMP_LIMIT:
            self._whole_fault('undecodable', f'ride_height: stamp {stamp} ns beyond '
                              'builtin_interfaces/Time')
            return True
        if self._stamp_restart(stamp):
            return False
        self._whole_fault('stamp_not_increasing', f'ride_height: sample stamp {stamp} ns '
                          f'not after the previous {self.last_stamp}')
        self._send_failsafe(stamp)
        return True

    def _stamp_restart(self, stamp):
        """Whether a stamp behind the sensor clock starts a clock we now adopt."""
        if stamp > self._back_stamp >= 0:
            self._back_run += 1
        else:
            self._back_run = 1
        self._back_stamp = stamp
        if self._back_run > max(self.config.recovery_samples, 1):
            self._event('warn', f'sample stamps restarted at {stamp} ns (were '
                        f'{self.last_stamp}): adopting the new clock')
            self._back_run = 0
            self._back_stamp = -1
            self._last_answer = stamp - 1  # answers follow the new clock
            self._pending = None
            self._body_stamp = -1
            self._estimator.reset()
            if self._lq is not None:
                self._lq.reset()
            # Entry times and substitutes of the old clock mean nothing on the new one.
            self._entry_ring.fill(_NEVER)
            self.last_good.fill(_NEVER)
            self._last_fast = _NEVER
            for i in range(self.m):  # the samples before were answered with failsafe_c
                if self.stage[i] < FAILSAFE:
                    self._enter_failsafe(i, stamp)
                self.good_run[i] = 0
            return True
        return False

    def _whole_fault(self, cause, text):
        self.rejected += 1
        self._fault(cause, text)
        self.good_run.fill(0)

    def _send_failsafe(self, stamp):
        """Emit failsafe_c on every damper with ``stamp`` (not an answer: no bookkeeping)."""
        if not -STAMP_LIMIT <= stamp < STAMP_LIMIT:
            return 0
        self.out.fill(self.config.failsafe_c)
        if self.valve is not None:
            self.current.fill(self.valve.failsafe_current)
        self.failsafe_sent += 1
        self._emit(stamp, self.out)
        return 1

    def _currents(self):
        """Fill ``current`` for ``out``: the inverse, failsafe_current in the failsafe stage."""
        self.valve.currents(self.v, self.out, self.current)
        if self._abnormal:
            fc = self.valve.failsafe_current
            for i in range(self.m):
                if self.stage[i] >= FAILSAFE:
                    self.current[i] = fc

    def _stuck(self, values, ok):
        """Count identical raw samples; a stuck damper is invalid: True if one is.

        ``values``: this sample's positions then velocities ``(2m,)`` (an absent array as
        zeros). A damper whose two values are bit for bit the previous accepted sample's
        for ``stuck_samples`` samples in a row is stuck, unless every damper is (a vehicle
        at rest, or a frozen message: nothing to compare with); with one damper, alone.
        Its ``ok`` is cleared and the fault counted (``faults['stuck']``) at every such
        sample. NaN never equals itself, so a NaN sample is not stuck (it is nonfinite).
        """
        prev = self._stuck_prev
        if not any(map(operator.eq, values, prev)):  # the common case: every value moved
            prev[:] = values
            if self._stuck_any:
                self._stuck_run[:] = [0] * self.m
                self._stuck_any = False
            return False
        m, n, run = self.m, self._stuck_n, self._stuck_run
        hit = False
        for i in range(m):
            if values[i] == prev[i] and values[m + i] == prev[m + i]:
                run[i] += 1
                hit = hit or run[i] >= n
            else:
                run[i] = 0
        prev[:] = values
        self._stuck_any = True
        if not hit or (m > 1 and min(run) >= n):
            return False
        found = False
        for i in range(m):
            if run[i] >= n:
                if ok[i]:
                    self._fault('stuck', f'ride_height {self.names[i]}: position and velocity '
                                f'unchanged for {run[i]} samples')
                ok[i] = False
                found = True
        if found:
            self._ok_true = False
        return found

    def _value_faults(self, order, pos, vel, ok):
        """Count the causes of the invalid dampers (``ok`` False) and clear ``ok`` for them.

        ``order[i]``: damper i's index in the message (-1: absent, already counted).
        """
        names = self.names
        cfg = self.config
        for i, j in enumerate(order):
            if j < 0:
                ok[i] = False
                continue
            for what, arr, lim in (('position', pos, cfg.max_deflection),
                                   ('velocity', vel, cfg.max_velocity)):
                if arr is None:
                    continue
                x = float(arr[i])
                if not -lim <= x <= lim:
                    cause = 'out_of_range' if math.isfinite(x) else 'nonfinite'
                    self._fault(cause, f'ride_height {names[i]}: {what} {x} (limit {lim})')
                    ok[i] = False
                    break

    def names_order(self, names, wanted, topic, prefix=''):
        """``-> order``: per wanted name its index in ``names``, -1 if absent or twice."""
        index = {}
        dup = set()
        for j, n in enumerate(names):
            if n in index:
                dup.add(n)
            index[n] = j
        order = []
        for w in wanted:
            if w in dup:
                self._fault(prefix + 'duplicate_name', f'{topic}: {w!r} appears twice')
                order.append(-1)
            elif w not in index:
                self._fault(prefix + 'missing_name', f'{topic}: no {w!r} in {list(names)}')
                order.append(-1)
            else:
                order.append(index[w])
        known = set(wanted)
        unknown = [n for n in index if n not in known]
        if unknown:
            self._fault(prefix + 'unknown_name', f'{topic}: unknown names {unknown}')
        return order

    def _fault(self, cause, text):
        self.faults[cause] += 1
        self.last_fault = text
        # One log line per second of sensor time at most: a sensor bad at every sample
        # must not flood the log (the counts carry the rest).
        t = self.last_stamp
        if t - self._last_log >= 1_000_000_000 or t < self._last_log:
            self._last_log = t
            n = sum(self.faults.values()) - self._faults_logged
            self._faults_logged += n
            self._event('warn', f'input fault: {text} ({n} faults since the last report)')

    def _event(self, level, text):
        if len(self.events) < _EVENTS_MAX:
            self.events.append((level, text))

    # -- reporting
    @property
    def position(self):
        """Positions (deflections, m) of the latest sample, in damper order ``(m,)``."""
        return self._pos

    def damper_stages(self):
        """Per damper ``(name, stage name)``; 'stale' before its first valid sample."""
        out = []
        for i, name in enumerate(self.names):
            s = int(self.stage[i])
            if s == OK and self.last_good[i] == _NEVER and self._last_fast == _NEVER and \
                    not self.timed_out:
                out.append((name, 'stale'))
            else:
                out.append((name, STAGES[s]))
        return out

    def in_failsafe(self):
        """Return the names of the dampers in failsafe or latched now."""
        return tuple(self.names[i] for i in range(self.m) if self.stage[i] >= FAILSAFE)

    def failsafe_reason(self):
        """Return why a damper is in failsafe now ('' when none is)."""
        fs = self.in_failsafe()
        if not fs:
            return ''
        if self.timed_out:
            return (f'sensor timeout: no valid sample for more than '
                    f'{self.config.sensor_timeout * 1e3:g} ms')
        latched = [self.names[i] for i in range(self.m) if self.stage[i] == LATCHED]
        if latched:
            return f'dampers {",".join(latched)} latched (reset with ~/reset_failsafe)'
        return f'dampers {",".join(fs)} in failsafe, recovering; last fault: {self.last_fault}'
