"""The damper ECU's CAN-side logic: setpoint supervision, the coil current, its frames.

ROS-free and plant-free; ``sim_plant.can_vehicle`` drives it with the plant.

:class:`SetpointSupervisor` (per corner, one call per ECU cycle) does what damper ECUs do
with their setpoints (:data:`ECU_STATES`):

- **normal**: a valid setpoint this cycle is applied as it came;
- **hold**: no valid setpoint (missing, refused by E2E, out of range): the last valid value
  is held for ``hold_cycles`` cycles;
- **fallback**: then the current ramps, at ``ramp_rate`` A/s, to the powered
  ``fallback_current`` (a medium-hard setting) and trouble code :data:`DTC_SETPOINT_LOST`
  is set (stored: it stays set after recovery, as a confirmed DTC does); back to normal
  after ``recover_cycles`` valid setpoints in a row;
- **deenergized**: only on an internal fault (:meth:`SetpointSupervisor.internal_fault`,
  :data:`DTC_INTERNAL`): 0 A, the damper's de-energized characteristic (a separate hydraulic
  path in the map); it stays until :meth:`SetpointSupervisor.reset` (an ECU reset).

:class:`CoilCurrent`: the measured coil current, modelled apart from the command: a
second-order current loop (natural frequency ``omega`` rad/s, damping ratio ``zeta`` < 1:
overshoot ``exp(-pi zeta / sqrt(1 - zeta^2))`` on a step), discretized exactly.

:class:`EcuLink`: the ECU's end of the bus (sensor and status frames out, setpoints in).
"""

from dataclasses import dataclass
import math

import numpy as np

from damper_control.can.bridge import Corners, NS_PER_S
from damper_control.can.codec import Codec

ECU_STATES = ('normal', 'hold', 'fallback', 'deenergized')
DTC_NONE = 0
DTC_SETPOINT_LOST = 0x5101   # setpoint missing or invalid beyond the hold time
DTC_INTERNAL = 0x5102        # internal fault: outputs de-energized


@dataclass(frozen=True)
class EcuParams:
    """The ECU's supervision and coil parameters (SI)."""

    hold_cycles: int = 3
    fallback_current: float = 0.9
    ramp_rate: float = 20.0
    recover_cycles: int = 3
    i_min: float = 0.0
    i_max: float = 2.0
    coil_omega: float = 2 * math.pi * 80.0
    coil_zeta: float = 0.6

    def __post_init__(self):
        if not (isinstance(self.hold_cycles, int) and self.hold_cycles >= 0):
            raise ValueError(f'hold_cycles: expected an integer >= 0, got {self.hold_cycles!r}')
        if not (isinstance(self.recover_cycles, int) and self.recover_cycles >= 1):
            raise ValueError(f'recover_cycles: expected an integer >= 1, got '
                             f'{self.recover_cycles!r}')
        if not self.i_min <= self.fallback_current <= self.i_max:
            raise ValueError(f'fallback_current {self.fallback_current!r} A: expected within '
                             f'[{self.i_min}, {self.i_max}]')
        if not self.ramp_rate > 0:
            raise ValueError(f'ramp_rate: expected > 0 A/s, got {self.ramp_rate!r}')
        if not (self.coil_omega > 0 and 0 < self.coil_zeta < 1):
            raise ValueError('coil: expected omega > 0 and 0 < zeta < 1')


class SetpointSupervisor:
    """Setpoint supervision of ``m`` corners (see the module docstring)."""

    def __init__(self, params, m, dt, initial=None):
        self.params = params
        self.dt = float(dt)
        self.m = int(m)
        self.state = ['normal'] * self.m
        init = params.fallback_current if initial is None else initial
        self.out = np.full(self.m, float(init))
        self._missing = np.zeros(self.m, int)
        self._good = np.zeros(self.m, int)
        self.dtc = DTC_NONE

    def reset(self):
        """Reset the ECU: every corner normal, the DTC cleared, the fallback current out."""
        self.state = ['normal'] * self.m
        self.out[:] = self.params.fallback_current
        self._missing[:] = 0
        self._good[:] = 0
        self.dtc = DTC_NONE

    def internal_fault(self):
        """Signal an internal fault: every corner de-energized (0 A) until :meth:`reset`."""
        self.state = ['deenergized'] * self.m
        self.dtc = DTC_INTERNAL
        self.out[:] = 0.0

    def step(self, setpoint):
        """Advance one cycle; ``setpoint (m,)`` (A, NaN: none for that corner) or None.

        Returns the current applied to each valve this cycle ``(m,)`` (the supervisor's own
        buffer).
        """
        p = self.params
        ramp = p.ramp_rate * self.dt
        for i in range(self.m):
            if self.state[i] == 'deenergized':
                continue
            v = math.nan if setpoint is None else float(setpoint[i])
            valid = math.isfinite(v) and p.i_min <= v <= p.i_max
            if valid:
                self._missing[i] = 0
                self._good[i] += 1
                if self.state[i] == 'fallback' and self._good[i] < p.recover_cycles:
                    self.out[i] = _towards(self.out[i], p.fallback_current, ramp)
                    continue
                self.state[i] = 'normal'
                self.out[i] = v
                continue
            self._good[i] = 0
            self._missing[i] += 1
            if self._missing[i] <= p.hold_cycles and self.state[i] != 'fallback':
                self.state[i] = 'hold'
                continue  # the last valid value stays in out
            self.state[i] = 'fallback'
            if self.dtc == DTC_NONE:
                self.dtc = DTC_SETPOINT_LOST
            self.out[i] = _towards(self.out[i], p.fallback_current, ramp)
        return self.out

    def ecu_state(self):
        """Return the worst corner state's index in :data:`ECU_STATES` (for EcuStatus)."""
        return max(ECU_STATES.index(s) for s in self.state)


def _towards(x, target, step):
    if x < target:
        return min(x + step, target)
    return max(x - step, target)


class CoilCurrent:
    """The measured coil current of ``m`` valves: an exact second-order step response."""

    def __init__(self, params, m, dt, initial=0.0):
        w, z = params.coil_omega, params.coil_zeta
        # x = (i, di/dt); x' = A x + b u, A = [[0, 1], [-w^2, -2 z w]], b = (0, w^2)
        wd = w * math.sqrt(1 - z * z)
        e = math.exp(-z * w * dt)
        c, s = math.cos(wd * dt), math.sin(wd * dt)
        self.Phi = e * np.array([[c + z * w / wd * s, s / wd],
                                 [-w * w / wd * s, c - z * w / wd * s]])
        # zero-order hold on u: Gamma = (I - Phi) x_ss with x_ss = (u, 0)
        self.gamma = np.array([1.0 - self.Phi[0, 0], -self.Phi[1, 0]])
        self.x = np.zeros((2, m))
        self.x[0] = initial
        self.out = self.x[0].copy()

    def step(self, command):
        """Advance one cycle with ``command (m,)`` (A) held; return the current ``(m,)``."""
        self.x = self.Phi @ self.x + np.outer(self.gamma, command)
        self.out[:] = self.x[0]
        return self.out


class EcuLink:
    """The ECU's end of the bus: sensor / status frames out, setpoints in.

    ``corners``: the map's corner of each damper ``(m,)``, as
    :class:`~damper_control.can.bridge.ControllerLink` takes them; ``keys``: the SecOC
    keys of the map's authenticated messages.
    """

    def __init__(self, contract, corners, keys=None):
        self.contract = contract
        self.codec = Codec(contract, keys)
        self._ref = Corners(contract, corners)
        self.m = len(corners)
        self.setpoint = np.full(self.m, np.nan)
        self.coefficient = np.full(self.m, np.nan)
        self.setpoint_stamp_ns = None
        self.counts = {}
        self._rx = [n for n, s in contract.messages.items() if s.direction == 'rx']
        self._fresh = np.zeros(self.m, bool)

    def sensor_frames(self, stamp_ns, position, velocity=None, accel=None, faults=None):
        """Return the frames of one sample ``[(frame_id, data, is_fd)]``.

        ``position (m,)`` m, ``velocity (m,)`` m/s or None (not measured: the absent
        raw), ``accel (3,)`` heave, roll, pitch or None, ``faults (m,)`` bool or None.
        """
        c, r = self.codec, self._ref
        raws: dict = {}
        stamp = self.contract.fields.get('stamp')
        for i in range(self.m):
            for ref, val in ((r.position[i], position[i]),
                             (r.velocity[i], None if velocity is None else velocity[i]),
                             (r.fault[i], None if faults is None else bool(faults[i]))):
                if ref is None:
                    continue
                d = raws.setdefault(ref.message, {})
                if ref is r.fault[i]:
                    d[ref.signal] = int(bool(val))
                else:
                    d[ref.signal] = c.raw_for(ref, val)
        for k, ref in enumerate(r.axes):
            if ref is not None:
                raws.setdefault(ref.message, {})[ref.signal] = c.raw_for(
                    ref, None if accel is None else float(accel[k]))
        if stamp is not None:
            sig = c.signal(stamp)
            unit = sig.scale * stamp.scale
            for name in raws:
                if any(s.name == stamp.signal for s in c.message(name).signals):
                    raws[name][stamp.signal] = int(round(stamp_ns / NS_PER_S / unit)) % (
                        1 << sig.length)
        # in arbitration order (lowest identifier first), as a bus delivers frames queued
        # together; the map's stamp message should be the last (docs/can.md)
        order = sorted(raws, key=lambda n: (n == r.trigger, self.contract.messages[n].frame_id))
        return [(self.contract.messages[n].frame_id, c.encode(n, raws[n]),
                 self.contract.messages[n].is_fd) for n in order]

    def status_frames(self, measured, ecu_state, dtc, valve_faults=None, active_curve=None):
        """Return the ECU status frames: measured currents ``(m,)`` A, state, DTC.

        ``active_curve``: the version of the curve the ECU runs (the production split's
        acknowledgement, where the map has the field).
        """
        c, r = self.codec, self._ref
        raws: dict = {}
        for i in range(self.m):
            ref = r.measured[i]
            if ref is not None:
                raws.setdefault(ref.message, {})[ref.signal] = c.raw_for(ref, float(
                    measured[i]))
        for key, val in (('ecu_state', ecu_state), ('dtc', dtc), ('active_curve', active_curve)):
            ref = self.contract.fields.get(key)
            if ref is not None and val is not None:
                sig = c.signal(ref)
                for name in raws:
                    if any(s.name == ref.signal for s in c.message(name).signals):
                        raws[name][ref.signal] = min(int(val), (1 << sig.length) - 1)
        return [(self.contract.messages[n].frame_id, c.encode(n, raws[n]),
                 self.contract.messages[n].is_fd) for n in raws]

    def on_frame(self, frame_id, data):
        """Take a frame from the controller: a setpoint is kept when its checks pass."""
        dec = self.codec.decode(frame_id, data)
        if dec is None or self.contract.messages[dec.name].direction != 'tx':
            return
        if not dec.accepted:
            self.counts[dec.cause] = self.counts.get(dec.cause, 0) + 1
            return
        c, r = self.codec, self._ref
        for i in range(self.m):
            for ref, arr in ((r.current[i], self.setpoint), (r.coefficient[i], self.coefficient)):
                if ref is not None and ref.message == dec.name:
                    v = c.si_of(ref, dec.raw[ref.signal])
                    arr[i] = math.nan if v is None else v
                    if arr is self.setpoint:
                        self._fresh[i] = True
        ref = self.contract.fields.get('setpoint_stamp')
        if ref is not None and ref.message == dec.name:
            self.setpoint_stamp_ns = int(round(
                c.si_of(ref, dec.raw[ref.signal]) * NS_PER_S))

    def has_setpoint(self):
        """Return True when every corner has a setpoint since the last :meth:`take_setpoint`."""
        return bool(self._fresh.all())

    def take_setpoint(self):
        """Return the setpoints received since the last call ``(m,)`` (NaN: none), and clear."""
        out = np.where(self._fresh, self.setpoint, np.nan)
        self._fresh[:] = False
        return out
