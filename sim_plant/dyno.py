"""A virtual damper dynamometer: a damper model driven through the test protocol.

For the tests of ``identify_damper`` and for planning a test campaign. The damper model
(:class:`DynoDamper`) has each effect of a real damper on a rig, each of stated size:

- the static characteristic ``F(v, I)`` (a :class:`Characteristic`: a damper map, the same
  map as a softening valve, or a Bingham MR damper with yield force and remanence), with
  the de-energized path (0 A) of its own;
- the gas force ``F_gas(x) = -F0 (L / (L + x))^n`` (rod area times a polytropic pressure;
  L = gas volume / rod area; negative: it pushes the rod out, x > 0 is extension);
- the seal's Coulomb friction ``F_c tanh(v / v_c)``;
- hysteresis: the hydraulic force passes a first-order lag ``lag`` (s; oil and hose
  compressibility), so that a loop at speed has a width of about ``2 lag dF/dt`` at v = 0;
- the valve: the command waits ``delay`` (s), the coil current follows through a second
  order (``coil_frequency`` Hz, ``coil_damping``; inf: none), the hydraulic current (the one
  the force is made of) through a first-order lag ``time_constant`` (s; falling:
  ``time_constant_down``, if given);
- the oil temperature: from ``temperature0`` rising ``heating`` K/s; forces scale by
  ``1 + temperature_coefficient (T - temperature_ref)``;
- sensor noise: force ``force_noise`` times the test's peak force (white, per sample),
  displacement ``displacement_noise`` (m), temperature 0.05 K.

Sign convention of the whole package: v > 0 extension (rebound), a force > 0 resists it.
The protocol (:class:`Protocol`): the peak-velocity ladder of sine tests at each constant
current (0 A included), slow triangular strokes at two speeds (gas force and friction),
current steps during constant-velocity strokes (valve dynamics). :func:`run_campaign`
returns the records (:class:`DynoRecord`, arrays in SI units), :func:`write_records` writes
them as CSV files in the tool's default format (docs/damper.md), through core/fileio.
Randomness comes from the ``numpy.random.Generator`` passed in.
"""

from dataclasses import dataclass, field
import io
import math
import os

import numpy as np
from scipy import signal

from damper_control.core import damper_map as dmap
from damper_control.core.fileio import atomic_write_text
from damper_control.core.jit import njit

# The columns of a dyno file in the tool's default format, with their units.
COLUMNS = (('time', 's'), ('displacement', 'm'), ('force', 'N'),
           ('current_command', 'A'), ('current_measured', 'A'), ('temperature', 'degC'))


# ------------------------------------------------------------------ the characteristic

@dataclass(frozen=True)
class Characteristic:
    """A damper's static force ``F(v, I)`` (N), de-energized path at I = 0 A.

    ``kind``: ``'map'`` (the damper map, more current more force), ``'softening'`` (the
    same rows in reverse order of current: I_min is the hardest, I_max the softest; the
    de-energized row stays the map's) or ``'mr'`` (a Bingham MR damper:
    ``F_y(I) tanh(v / v_y) + c(I) v``, F_y and c linear in I from ``mr_low`` at I_min to
    ``mr_high`` at I_max; 0 A keeps the remanence ``mr_remanence`` (F_y, c)).
    """

    damper_map: dmap.DamperMap
    kind: str = 'map'
    mr_low: tuple = (80.0, 400.0)
    mr_high: tuple = (900.0, 1400.0)
    mr_remanence: tuple = (40.0, 350.0)
    mr_yield_velocity: float = 0.004

    def __post_init__(self):
        if self.kind not in ('map', 'softening', 'mr'):
            raise ValueError(f'kind: expected map, softening or mr, got {self.kind!r}')

    @property
    def currents(self):
        """Return the table currents of the current range in A, the map's: ``(n_i,)``."""
        return self.damper_map.currents

    def as_map(self):
        """Return this characteristic as a damper map (for the plant): ``-> DamperMap``.

        ``'map'``: the map; ``'softening'``: the map mirrored in current
        (:func:`damper_control.core.damper_map.mirrored`, ``current_effect: softening``),
        equal to :meth:`force` at 0 A and on [I_min, I_max] to rounding. An MR damper is no
        table: ValueError.
        """
        if self.kind == 'map':
            return self.damper_map
        if self.kind == 'softening':
            return dmap.mirrored(self.damper_map, f'{self.damper_map.name}_softening')
        raise ValueError('an MR characteristic is not a damper map: identify it')

    def force(self, v, current):
        """Return the static force in N at velocities v and currents (A), broadcast.

        ``(...) -> (...)``; current 0 is the de-energized path.
        """
        mp = self.damper_map
        v, current = np.broadcast_arrays(np.asarray(v, dtype=np.float64),
                                         np.asarray(current, dtype=np.float64))
        lo, hi = mp.current_min, mp.current_max
        if self.kind == 'map':
            return mp.force(v, current)
        if self.kind == 'softening':
            # Mirror the current axis inside [I_min, I_max]; 0 A stays the de-energized row.
            mirrored = np.where(current > 0, lo + hi - np.clip(current, lo, hi), 0.0)
            return mp.force(v, mirrored)
        u = np.clip((current - lo) / (hi - lo), 0.0, 1.0)
        f_y = self.mr_low[0] + u * (self.mr_high[0] - self.mr_low[0])
        c = self.mr_low[1] + u * (self.mr_high[1] - self.mr_low[1])
        dead = current <= 0
        f_y = np.where(dead, self.mr_remanence[0], f_y)
        c = np.where(dead, self.mr_remanence[1], c)
        return f_y * np.tanh(v / self.mr_yield_velocity) + c * v


# ------------------------------------------------------------------------ the damper

@dataclass(frozen=True)
class DynoDamper:
    """The damper on the rig, SI units (module docstring; every effect of stated size)."""

    characteristic: Characteristic
    gas_force0: float = 150.0          # N, gas force at x = 0
    gas_length: float = 0.30           # m, gas volume / rod area
    gas_index: float = 1.1             # polytropic index
    friction: float = 20.0             # N, seal Coulomb friction
    friction_velocity: float = 0.001   # m/s, its smoothing
    lag: float = 0.001                 # s, hysteresis (compressibility) lag of the force
    delay: float = 0.002               # s, command to coil
    coil_frequency: float = math.inf   # Hz, coil current's natural frequency (inf: none)
    coil_damping: float = 0.7          # coil current's damping ratio
    time_constant: float = 0.010       # s, coil current to hydraulic current
    time_constant_down: object = None  # s, the same when the current falls (None: equal)
    temperature0: float = 40.0         # degC at the start of the campaign
    heating: float = 0.002             # K/s during the campaign
    temperature_ref: float = 40.0      # degC where the characteristic holds exactly
    temperature_coefficient: float = -0.004  # 1/K, relative force change
    force_noise: float = 0.02          # x the test's peak force, white per sample
    displacement_noise: float = 1e-6   # m, white per sample

    def gas(self, x):
        """Return the gas force (N) at displacements x (m): ``(...) -> (...)``."""
        x = np.asarray(x, dtype=np.float64)
        return -self.gas_force0 * (self.gas_length / (self.gas_length + x)) ** self.gas_index

    def temperature_factor(self, temp):
        """Return the force scale at oil temperatures temp (degC): ``(...) -> (...)``."""
        return 1.0 + self.temperature_coefficient * (np.asarray(temp) - self.temperature_ref)


# ----------------------------------------------------------------------- the protocol

@dataclass(frozen=True)
class Protocol:
    """The test campaign: sine ladders, slow strokes, current steps (SI units).

    Sine tests: at each of ``currents`` (0 A: de-energized) each of ``peak_velocities``,
    ``cycles`` full cycles at about ``frequency`` Hz (amplitude clipped to
    ``amplitude_range``), faded in and out over half a cycle each, ``rest`` s apart.
    Slow strokes: triangles over +-``gas_amplitude`` at each of ``gas_velocities`` (m/s) at
    ``gas_current``. Steps: triangles over +-``step_amplitude`` at each of
    ``step_velocities``, the current stepping between ``step_currents`` at mid-stroke,
    up on one stroke, down on the next. ``sample_rate`` (Hz) of the data acquisition.
    """

    currents: tuple = (0.0, 0.3, 0.5, 0.7, 0.9, 1.1, 1.3, 1.6)
    peak_velocities: tuple = (0.01, 0.02, 0.035, 0.05, 0.075, 0.1, 0.15, 0.2, 0.3, 0.4,
                              0.55, 0.75, 1.0, 1.3, 1.6, 2.0)
    frequency: float = 1.5
    amplitude_range: tuple = (0.002, 0.04)
    cycles: int = 4
    rest: float = 0.2
    gas_velocities: tuple = (0.005, 0.01)
    gas_amplitude: float = 0.04
    gas_current: float = 0.3
    step_velocities: tuple = (0.05, 0.2)
    step_amplitude: float = 0.04
    step_currents: tuple = (0.3, 1.6)
    sample_rate: float = 1000.0


@dataclass(frozen=True)
class DynoRecord:
    """One dyno file's channels, ``(n,)`` each, SI units; ``role`` says which tests.

    role: ``'characteristic'``, ``'gas'`` or ``'steps'``. current_measured may be None.
    """

    role: str
    time: np.ndarray
    displacement: np.ndarray
    force: np.ndarray
    current_command: np.ndarray
    current_measured: object
    temperature: np.ndarray
    velocity: np.ndarray = field(default=None, repr=False)  # the true velocity (tests)


def _sine_test(v_peak, proto, fs):
    """Displacement and velocity of one faded sine test and its rest: ``-> (x, v)``."""
    lo, hi = proto.amplitude_range
    amp = min(max(v_peak / (2 * math.pi * proto.frequency), lo), hi)
    w = v_peak / amp
    period = 2 * math.pi / w
    n = int(round(proto.cycles * period * fs))
    t = np.arange(n) / fs
    # A raised-cosine envelope over the first and last half cycle: the rig starts at rest.
    ramp = 0.5 * period
    env = np.ones(n)
    d_env = np.zeros(n)
    a = t < ramp
    env[a] = 0.5 - 0.5 * np.cos(math.pi * t[a] / ramp)
    d_env[a] = 0.5 * math.pi / ramp * np.sin(math.pi * t[a] / ramp)
    b = t > t[-1] - ramp
    tb = t[-1] - t[b]
    env[b] = 0.5 - 0.5 * np.cos(math.pi * tb / ramp)
    d_env[b] = -0.5 * math.pi / ramp * np.sin(math.pi * tb / ramp)
    x = amp * env * np.sin(w * t)
    v = amp * (d_env * np.sin(w * t) + env * w * np.cos(w * t))
    n_rest = int(round(proto.rest * fs))
    return np.concatenate([x, np.zeros(n_rest)]), np.concatenate([v, np.zeros(n_rest)])


def _triangle(speed, amplitude, n_strokes, fs):
    """Return a triangle from 0: up to +amplitude, then strokes of 2 amplitude: ``-> (x, v)``.

    Corners rounded over 20 ms (a rig reverses in finite time).
    """
    legs = [amplitude] + [2 * amplitude] * n_strokes + [amplitude]
    signs = [(-1) ** k for k in range(len(legs))]
    v = np.concatenate([np.full(int(round(d / speed * fs)), s * speed)
                        for d, s in zip(legs, signs)])
    k = max(1, int(round(0.02 * fs)))
    v = np.convolve(v, np.ones(k) / k, mode='same')
    x = np.cumsum(v) / fs
    return x, v


@njit
def _two_way_lag(u, a_up, a_down):
    """First-order lag with one factor rising and another falling: ``(n,) -> (n,)``."""
    y = np.empty_like(u)
    y[0] = u[0]
    for k in range(1, u.shape[0]):
        a = a_up if u[k] > y[k - 1] else a_down
        y[k] = y[k - 1] + a * (u[k] - y[k - 1])
    return y


def _valve(cmd, damper, fs):
    """Coil and hydraulic current (A) for the command ``(n,)``: ``-> (coil, hydraulic)``."""
    n_d = int(round(damper.delay * fs * 10))  # a 10x finer grid for the delay and lags
    fine = np.repeat(cmd, 10)
    delayed = np.concatenate([np.full(n_d, fine[0]), fine[:fine.size - n_d]])
    dt = 1.0 / (10 * fs)
    if math.isinf(damper.coil_frequency):
        coil = delayed
    else:
        wn = 2 * math.pi * damper.coil_frequency
        sys_c = signal.cont2discrete(([wn * wn], [1.0, 2 * damper.coil_damping * wn, wn * wn]),
                                     dt, method='zoh')
        zi = signal.lfiltic(sys_c[0].ravel(), sys_c[1], [fine[0]] * 2, [fine[0]] * 2)
        coil = signal.lfilter(sys_c[0].ravel(), sys_c[1], delayed, zi=zi)[0]
    down = damper.time_constant if damper.time_constant_down is None \
        else damper.time_constant_down
    if down != damper.time_constant:
        hyd = _two_way_lag(coil, dmap.lag_factor(damper.time_constant, dt),
                           dmap.lag_factor(down, dt))
    elif damper.time_constant > 0:
        a = dmap.lag_factor(damper.time_constant, dt)
        hyd = signal.lfilter([a], [1.0, a - 1.0], coil, zi=[(1 - a) * coil[0]])[0]
    else:
        hyd = coil
    # Sample k of the command holds from t_k on (zero-order hold): fine index 10 k is t_k.
    return coil[::10], hyd[::10]


def _peaks(f, sizes):
    """Each test's peak |f| over its samples: ``f (n,), sizes (n_tests,) -> (n,)``."""
    out = np.empty_like(f)
    bounds = np.cumsum([0] + list(sizes))
    for a, b in zip(bounds[:-1], bounds[1:]):
        out[a:b] = np.max(np.abs(f[a:b]))
    return out


def _measure(damper, role, parts, t0, fs, rng):
    """Run the damper model along the tests ``[(x, v, cmd)]`` from campaign time t0.

    The force noise scales with each test's peak force (a load cell range chosen per
    test). ``-> DynoRecord``.
    """
    x, v, cmd = (np.concatenate([p[k] for p in parts]) for k in range(3))
    n = x.size
    t = t0 + np.arange(n) / fs
    coil, hyd = _valve(cmd, damper, fs)
    temp = damper.temperature0 + damper.heating * t
    f_hyd = damper.characteristic.force(v, hyd) * damper.temperature_factor(temp)
    if damper.lag > 0:
        a = dmap.lag_factor(damper.lag, 1.0 / fs)
        f_hyd = signal.lfilter([a], [1.0, a - 1.0], f_hyd, zi=[(1 - a) * f_hyd[0]])[0]
    f = f_hyd + damper.gas(x) + damper.friction * np.tanh(v / damper.friction_velocity)
    noise = damper.force_noise * _peaks(f_hyd, [p[0].size for p in parts]) \
        * rng.standard_normal(n)
    return DynoRecord(
        role=role, time=t, displacement=x + damper.displacement_noise * rng.standard_normal(n),
        force=f + noise, current_command=cmd,
        current_measured=None if math.isinf(damper.coil_frequency) else
        coil + 0.002 * rng.standard_normal(n),
        temperature=temp + 0.05 * rng.standard_normal(n), velocity=v)


def characteristic_test(damper, proto, rng, t0=0.0):
    """Run the sine ladders at every current of the protocol: ``-> DynoRecord``."""
    fs = proto.sample_rate
    parts = []
    for cur in proto.currents:
        for vp in proto.peak_velocities:
            x, v = _sine_test(vp, proto, fs)
            parts.append((x, v, np.full(x.size, float(cur))))
    return _measure(damper, 'characteristic', parts, t0, fs, rng)


def gas_test(damper, proto, rng, t0=0.0):
    """Slow triangular strokes at the protocol's gas velocities: ``-> DynoRecord``."""
    fs = proto.sample_rate
    parts = [_triangle(s, proto.gas_amplitude, 4, fs) for s in proto.gas_velocities]
    parts = [(x, v, np.full(x.size, float(proto.gas_current))) for x, v in parts]
    return _measure(damper, 'gas', parts, t0, fs, rng)


def step_test(damper, proto, rng, t0=0.0):
    """Run current steps at mid-stroke of constant-velocity strokes: ``-> DynoRecord``."""
    fs = proto.sample_rate
    lo, hi = proto.step_currents
    parts = []
    for s in proto.step_velocities:
        x, v = _triangle(s, proto.step_amplitude, 9, fs)
        # The current steps where x crosses 0 in the middle of a full stroke: up, down,
        # hold, up, down, hold, ... so that steps up and down each come in both directions.
        cross = np.flatnonzero(np.diff(np.sign(x)) != 0)[1:]
        cmd = np.full(x.size, float(lo))
        level = lo
        for n, k in enumerate(cross):
            if n % 3 != 2:
                level = hi if level == lo else lo
            cmd[k + 1:] = level
        parts.append((x, v, cmd))
    return _measure(damper, 'steps', parts, t0, fs, rng)


def run_campaign(damper, proto, rng):
    """Run the whole protocol: ``-> {role: DynoRecord}`` (gas, characteristic, steps).

    The temperature drifts over the campaign in that order (one clock).
    """
    gas = gas_test(damper, proto, rng, 0.0)
    char = characteristic_test(damper, proto, rng, gas.time[-1] + 1.0)
    steps = step_test(damper, proto, rng, char.time[-1] + 1.0)
    return {'gas': gas, 'characteristic': char, 'steps': steps}


def record_csv(rec):
    """Return a record as CSV text in the tool's default format (a header of names)."""
    cols = [rec.time, rec.displacement, rec.force, rec.current_command]
    names = ['time', 'displacement', 'force', 'current_command']
    if rec.current_measured is not None:
        cols.append(rec.current_measured)
        names.append('current_measured')
    cols.append(rec.temperature)
    names.append('temperature')
    buf = io.StringIO()
    fmt = ['%.6f'] + ['%.7g'] * (len(cols) - 1)  # time to the microsecond at any length
    np.savetxt(buf, np.column_stack(cols), delimiter=',', fmt=fmt,
               header=','.join(names), comments='')
    return buf.getvalue()


def write_records(records, directory):
    """Write ``{role: DynoRecord}`` as ``DIRECTORY/<role>.csv``; ``-> {role: path}``."""
    os.makedirs(directory, exist_ok=True)
    paths = {}
    for role, rec in records.items():
        path = os.path.join(directory, f'{role}.csv')
        atomic_write_text(path, record_csv(rec), newline='')
        paths[role] = path
    return paths
