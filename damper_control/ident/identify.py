"""Identify a damper from its dyno files: the map, the de-energized row, the valve.

:func:`identify` runs the steps of :mod:`damper_control.ident.characteristic` and
:mod:`damper_control.ident.valve` over the files of a test campaign:

- ``characteristic``: sine tests (peak-velocity ladders) at constant currents, 0 A (the
  de-energized path, fitted as a row of its own) among them;
- ``gas`` (optional, strongly advised): slow triangular strokes at two speeds;
- ``steps`` (optional): current steps during constant-velocity strokes.

The result (:class:`Identified`) holds the map in the config format's terms (velocities,
currents, forces, deenergized; SI), the points and residuals, the gas force and friction,
the hysteresis, the valve, the temperatures and the warnings. Errors
(:class:`~damper_control.ident.characteristic.IdentificationError`) name the file and the
column or row.
"""

from dataclasses import dataclass, field, replace
import math
from typing import Optional

import numpy as np

from damper_control.core.damper_map import DamperMap, DamperMapError
from damper_control.ident import characteristic as ch
from damper_control.ident import valve as vl
from damper_control.ident.characteristic import IdentificationError


@dataclass(frozen=True)
class Options:
    """Settings of an identification (SI units).

    current_sign: 'auto' (from the data), 'stiffening' (more current, more force) or
    'softening'. knots: the velocity grid (|v|, m/s). min_slope (N s/m) and eps (N): the
    fit's bounds. v_ref: the inverse's reference velocity. velocity_cutoff (Hz): the
    differentiation's low-pass. monotone_tolerance: the share by which the data may fall
    before they count as non-monotone. min_levels: velocity levels per row and side.
    poor_fit_percent: RMS residual (%) above which a row is a poor fit (written, warned).
    temperature_coefficient (1/K) and reference_temperature (degC): with both, forces are
    corrected to the reference temperature; else the map holds at the tests' mean.
    plant_dt (s): the plant's sample time, for the delay in samples. friction (N): the
    seal's Coulomb friction if known from a seal test (None: from the slow strokes; an MR
    damper's yield at 0 A cannot be told from friction by forces alone: declare it).
    temperature_spread (K): a wider span of the tests' temperatures warns.
    """

    name: str = 'identified'
    current_sign: str = 'auto'
    knots: tuple = ch.DEFAULT_KNOTS
    min_slope: float = 10.0
    eps: float = 0.05
    smoothing: float = 3e-3
    v_ref: float = 0.052
    velocity_cutoff: float = 40.0
    monotone_tolerance: float = 0.05
    min_levels: int = 4
    poor_fit_percent: float = 3.0
    temperature_coefficient: float = 0.0
    reference_temperature: Optional[float] = None
    plant_dt: float = 0.001
    friction: Optional[float] = None
    temperature_spread: float = 5.0

    def __post_init__(self):
        if self.current_sign not in ('auto', 'stiffening', 'softening'):
            raise ValueError(f'current_sign: expected auto, stiffening or softening, got '
                             f'{self.current_sign!r}')
        for key in ('min_slope', 'eps', 'v_ref', 'velocity_cutoff', 'plant_dt',
                    'poor_fit_percent'):
            val = getattr(self, key)
            if not (isinstance(val, (int, float)) and math.isfinite(val) and val > 0):
                raise ValueError(f'{key}: expected a finite value > 0, got {val!r}')
        if not (isinstance(self.min_levels, int) and self.min_levels >= 2):
            raise ValueError(f'min_levels: expected an integer >= 2, got {self.min_levels!r}')


@dataclass(frozen=True)
class Identified:
    """An identified damper (module docstring); arrays in SI units.

    velocities (n_v,), currents (n_i,) increasing, forces (n_i, n_v) signed (a row per
    current), deenergized (n_v,), sign (+1 stiffening, -1 softening), v_ref (m/s).
    """

    name: str
    velocities: np.ndarray
    currents: np.ndarray
    forces: np.ndarray
    deenergized: np.ndarray
    sign: int
    v_ref: float
    points: ch.Points
    gas: ch.GasFriction
    residuals: tuple
    hysteresis: dict
    steps: tuple
    valve: dict
    temperature: dict
    velocity_range: dict
    warnings: tuple = ()
    loops: dict = field(default_factory=dict, repr=False)
    strokes: object = field(default=None, repr=False)  # ch.Points, one per stroke

    @property
    def current_effect(self):
        """The map's direction: ``'stiffening'`` (sign +1) or ``'softening'`` (sign -1)."""
        return 'stiffening' if self.sign > 0 else 'softening'

    def evaluation_map(self):
        """Return the :class:`DamperMap` of this damper (its ``current_effect`` declared)."""
        return DamperMap(self.name, self.velocities, self.currents, self.forces,
                         self.deenergized, self.v_ref, current_effect=self.current_effect)

    def force(self, v, current):
        """Return the identified static force in N at v (m/s), valve current (A), broadcast."""
        return self.evaluation_map().force(v, current)

    @property
    def poor(self):
        """True when a row's residual is above the poor-fit threshold."""
        return any(r['poor'] for r in self.residuals)


def _velocity(data, cutoff):
    if data.velocity is not None:
        return data.velocity
    return ch.velocity(data.time, data.displacement, cutoff)


def _displacement(data):
    if data.displacement is not None:
        return data.displacement
    return np.concatenate([[0.0], np.cumsum(0.5 * (data.velocity[1:] + data.velocity[:-1])
                                            * np.diff(data.time))])


def _levels(values, tol):
    """Cluster sorted values: ``-> [(level, members mask)]`` (within tol of the first)."""
    out: list[tuple[float, np.ndarray]] = []
    for val in np.unique(values):
        if out and val - out[-1][0] <= tol:
            continue
        out.append((val, np.abs(values - val) <= tol))
    return out


def _where(pts, k):
    return f'{pts.source[k]}: row {int(pts.line[k])}'


def _side_rows(pts, levels, sgn, opts):
    """Points of one side per current level: ``-> [(|v|, |F|, indices)]`` sorted by |v|."""
    rows = []
    for cur, mask in levels:
        k = np.flatnonzero(mask & (np.sign(pts.v) == sgn))
        k = k[np.argsort(np.abs(pts.v[k]))]
        side = 'rebound' if sgn > 0 else 'compression'
        n_lev = len(_levels(np.abs(pts.v[k]), 0.02 * np.max(np.abs(pts.v[k])))) if k.size \
            else 0
        if n_lev < opts.min_levels:
            src = pts.source[k[0]] if k.size else pts.source[0]
            raise IdentificationError(
                f'{src}: column current_command: {n_lev} {side} velocity levels at '
                f'{cur:g} A, need at least {opts.min_levels} for the velocity grid')
        rows.append((np.abs(pts.v[k]), np.abs(pts.force[k]), k))
    return rows


def _sign(pts, rows_by_side, levels, opts):
    """Return the current's sign from the data (+1: more current, more force), checked."""
    rel = []
    for rows in rows_by_side:
        (v0, f0, _), (v1, f1, _) = rows[0], rows[-1]
        for v, f in zip(v1, f1):
            j = np.argmin(np.abs(v0 - v))
            if abs(v0[j] - v) <= 0.05 * v:
                rel.append(2 * (f - f0[j]) / (f + f0[j]))
    med = float(np.median(rel)) if rel else 0.0
    lo, hi = levels[0][0], levels[-1][0]
    if abs(med) < 0.05:
        raise IdentificationError(
            f'{pts.source[0]}: column current_command: the currents {lo:g}..{hi:g} A do not '
            f'change the force (median difference {100 * med:+.1f} % between them): check '
            'the current channel and the valve')
    data_sign = 1 if med > 0 else -1
    declared = {'stiffening': 1, 'softening': -1}.get(opts.current_sign)
    if declared is not None and declared != data_sign:
        raise IdentificationError(
            f'{pts.source[0]}: column current_command: declared {opts.current_sign}, but the '
            f'force {"rises" if med > 0 else "falls"} with the current '
            f'({100 * med:+.1f} % from {lo:g} to {hi:g} A)')
    return data_sign


def _check_monotone(pts, rows, levels_order, tol):
    """Refuse data that would force a non-monotone map (beyond ``tol``)."""
    for (v, f, k), cur in zip(rows, levels_order):
        for a in range(1, v.size):
            if f[a] < (1 - tol) * np.max(f[:a]):
                b = int(np.argmax(f[:a]))
                raise IdentificationError(
                    f'{_where(pts, k[a])}: |force| {f[a]:.4g} N at '
                    f'{pts.v[k[a]]:.4g} m/s, {cur:g} A is below {f[b]:.4g} N at '
                    f'{pts.v[k[b]]:.4g} m/s ({_where(pts, k[b])}): the data would force a '
                    'map that is not increasing in velocity')
    for j in range(1, len(rows)):
        (v0, f0, k0), (v1, f1, k1) = rows[j - 1], rows[j]
        for a in range(v1.size):
            i = int(np.argmin(np.abs(v0 - v1[a])))
            if abs(v0[i] - v1[a]) <= 0.05 * v1[a] and f1[a] < (1 - tol) * f0[i]:
                raise IdentificationError(
                    f'{_where(pts, k1[a])}: |force| {f1[a]:.4g} N at {pts.v[k1[a]]:.4g} m/s, '
                    f'{levels_order[j]:g} A is below {f0[i]:.4g} N at {levels_order[j - 1]:g} A '
                    f'({_where(pts, k0[i])}): the data would force a map that is not '
                    'monotone in current')


def _residual_rows(pts, model, groups, poor):
    out = []
    for cur, k in groups:
        res = model[k] - pts.force[k]
        f = np.abs(pts.force[k])
        rms = float(np.sqrt(np.mean(res ** 2)))
        rms_pct = 100 * rms / float(np.sqrt(np.mean(f ** 2)))
        worst = int(np.argmax(np.abs(res)))
        out.append({'current': float(cur), 'n': int(k.size), 'rms_N': rms,
                    'rms_percent': rms_pct, 'worst_N': float(abs(res[worst])),
                    'worst_percent': float(100 * abs(res[worst]) / max(f[worst], 1e-9)),
                    'worst_at_velocity': float(pts.v[k[worst]]), 'poor': rms_pct > poor})
    return tuple(out)


def _hysteresis(loops, ident, fs_of):
    """Lag (s) and loop width (N at v = 0) from the fastest test of each file."""
    best = None
    for src, (t, x, v, f_corr, cur, st, labels) in loops.items():
        k = np.argmax(np.abs(st.v))
        members = np.flatnonzero(labels == labels[k])
        if members.size < 3:
            continue
        a, b = st.start[members[0]], st.stop[members[-1]]
        static = ident.force(v[a:b], np.full(b - a, st.current[k]))
        tau = vl.fit_hysteresis_lag(fs_of(t), f_corr[a:b], static)
        turn = np.concatenate([st.start[members], [st.stop[members[-1]]]])
        hi = [f_corr[i] for i in turn if x[i] > np.mean(x[a:b])]
        lo = [f_corr[i] for i in turn if x[i] <= np.mean(x[a:b])]
        width = float(np.mean(hi) - np.mean(lo)) if hi and lo else math.nan
        peak = float(np.max(np.abs(f_corr[a:b])))
        cand = {'lag_s': tau, 'width_N': width, 'width_percent': 100 * width / peak,
                'at_velocity': float(abs(st.v[k])), 'at_current': float(st.current[k]),
                'file': src}
        if best is None or cand['at_velocity'] > best['at_velocity']:
            best = cand
    return best or {}


def _valve_summary(steps, plant_dt):
    if not steps:
        return {}
    d = np.array([s.delay for s in steps])
    tau = np.array([s.time_constant for s in steps])
    out = {'time_constant_s': float(np.median(tau)), 'delay_ms': 1e3 * float(np.median(d)),
           'command_delay_samples': int(round(float(np.median(d)) / plant_dt)),
           'plant_dt_s': plant_dt, 'n_steps': len(steps),
           'time_constant_range_s': [float(tau.min()), float(tau.max())],
           'delay_range_ms': [1e3 * float(d.min()), 1e3 * float(d.max())]}
    for name, sel in (('up', [s for s in steps if s.direction > 0]),
                      ('down', [s for s in steps if s.direction < 0])):
        if sel:
            out[f'time_constant_{name}_s'] = float(np.median([s.time_constant for s in sel]))
            out[f'delay_{name}_ms'] = 1e3 * float(np.median([s.delay for s in sel]))
    coil = [s for s in steps if not math.isnan(s.coil_frequency)]
    if coil:
        out['coil'] = {'delay_ms': 1e3 * float(np.median([s.coil_delay for s in coil])),
                       'natural_frequency_hz': float(np.median([s.coil_frequency
                                                                for s in coil])),
                       'damping_ratio': float(np.median([s.coil_damping for s in coil])),
                       'overshoot_percent': float(np.median([s.coil_overshoot
                                                             for s in coil])),
                       'hydraulic_delay_ms': 1e3 * float(np.median([s.hydraulic_delay
                                                                    for s in coil])),
                       'hydraulic_time_constant_s': float(np.median(
                           [s.hydraulic_time_constant for s in coil]))}
    return out


def _corrected(pts, opts):
    """Points with the forces corrected to the reference temperature (if asked)."""
    if not (opts.temperature_coefficient and opts.reference_temperature is not None):
        return pts
    if np.any(np.isnan(pts.temperature)):
        raise IdentificationError(f'{pts.source[0]}: column temperature: needed for the '
                                  'temperature correction, absent')
    scale = 1 + opts.temperature_coefficient * (pts.temperature - opts.reference_temperature)
    return replace(pts, force=pts.force / scale)


def _gas_friction(gas, opts, warnings):
    """Return the gas force and friction of the slow strokes ``gas`` (None: none removed)."""
    if gas is not None:
        vg = _velocity(gas, opts.velocity_cutoff)
        try:
            gf = ch.fit_gas_friction(gas.time, _displacement(gas), vg, gas.force,
                                     where=gas.source)
        except IdentificationError as exc:
            raise IdentificationError(f'{gas.source}: {exc}') from None
        if math.isnan(gf.low_speed_damping):
            warnings.append(f'{gas.source}: slow strokes at one speed only: the friction '
                            'includes the damping at that speed')
    else:
        gf = ch.NO_GAS
        warnings.append('no slow-stroke file: gas force and friction not removed')
    if opts.friction is not None:
        gf = replace(gf, friction=float(opts.friction))
    return gf


def identify(characteristic, gas=None, steps=(), options=None):
    """Identify a damper from DynoData (``dynofile.read_dyno_file``): ``-> Identified``.

    ``characteristic``: sequence of DynoData (sine tests, 0 A among them); ``gas``: one
    DynoData of slow strokes or None (then neither gas force nor friction is removed: a
    warning); ``steps``: sequence of DynoData of current steps (none: no valve figures).
    """
    opts = options or Options()
    warnings: list[str] = []
    gf = _gas_friction(gas, opts, warnings)
    parts, stroke_parts, loops = [], [], {}
    for data in characteristic:
        v = _velocity(data, opts.velocity_cutoff)
        x = _displacement(data)
        try:
            st = ch.find_strokes(data.time, x, v, data.force, data.current_command,
                                 data.temperature)
        except IdentificationError as exc:
            raise IdentificationError(f'{data.source}: {exc}') from None
        parts.append(ch.peak_points(st, gf, data.line, data.source))
        stroke_parts.append(ch.peak_points(st, gf, data.line, data.source, per_stroke=True))
        loops[data.source] = (data.time, x, v, gf.remove(data.force, x, v),
                              data.current_command, st, ch.group_tests(st))
    pts = _corrected(ch.merge_points(parts), opts)
    strokes = _corrected(ch.merge_points(stroke_parts), opts)
    dead = pts.current <= 1e-3
    if not dead.any():
        raise IdentificationError(
            f'{pts.source[0]}: column current_command: no tests at 0 A: the de-energized '
            'characteristic is a hydraulic path of its own; test it at 0 A')
    live = np.flatnonzero(~dead)
    levels = [(cur, np.isin(np.arange(pts.v.size), live[m]))
              for cur, m in _levels(pts.current[live], 5e-3)]
    if len(levels) < 2:
        raise IdentificationError(
            f'{pts.source[0]}: column current_command: a single current level '
            f'({levels[0][0]:g} A) besides 0 A; need at least two to identify F(v, I)')
    rows_r = _side_rows(pts, levels, 1.0, opts)
    rows_c = _side_rows(pts, levels, -1.0, opts)
    sign = _sign(pts, (rows_r, rows_c), levels, opts)
    order = list(range(len(levels))) if sign > 0 else list(range(len(levels)))[::-1]
    cur_order = [levels[j][0] for j in order]
    dead_lv = [(0.0, dead)]
    fits = {}
    for sgn, rows in ((1.0, rows_r), (-1.0, rows_c)):
        hard = [rows[j] for j in order]
        _check_monotone(pts, hard, cur_order, opts.monotone_tolerance)
        drow = _side_rows(pts, dead_lv, sgn, opts)
        _check_monotone(pts, drow, [0.0], opts.monotone_tolerance)
        v_all = np.concatenate([r[0] for r in rows] + [drow[0][0]])
        knots = ch.knots_for(v_all.min(), v_all.max(), opts.knots)
        fit = ch.fit_rows(knots, [(r[0], r[1]) for r in hard], opts.min_slope, opts.eps,
                          opts.smoothing)
        dfit = ch.fit_rows(knots, [(drow[0][0], drow[0][1])], opts.min_slope, opts.eps,
                           opts.smoothing)
        mag = fit.magnitude if sign > 0 else fit.magnitude[::-1]
        fits[sgn] = (knots, mag, dfit.magnitude[0], (float(v_all.min()), float(v_all.max())))
    kr, mr, dr, range_r = fits[1.0]
    kc, mc, dc, range_c = fits[-1.0]
    vel = np.concatenate([-kc[::-1], [0.0], kr])
    forces = np.hstack([-mc[:, ::-1], np.zeros((mr.shape[0], 1)), mr])
    dead_row = np.concatenate([-dc[::-1], [0.0], dr])
    currents = np.array([lv[0] for lv in levels])
    v_ref = min(opts.v_ref, float(kc[-1]), float(kr[-1]))
    try:
        ident = Identified(opts.name, vel, currents, forces, dead_row, sign, v_ref, pts, gf,
                           (), {}, (), {}, {}, {}, ())
        ident.evaluation_map()
    except DamperMapError as exc:  # the construction should make this impossible
        raise IdentificationError(f'the fitted map is invalid: {exc}') from None
    # Residuals of every stroke against the map: the fit's error and the scatter.
    model = ident.force(strokes.v, strokes.current)
    groups = [(cur, np.flatnonzero(np.abs(strokes.current - cur) <= 5e-3))
              for cur in [0.0] + [lv[0] for lv in levels]]
    residuals = _residual_rows(strokes, model, groups, opts.poor_fit_percent)
    for r in residuals:
        if r['poor']:
            warnings.append(f'poor fit at {r["current"]:g} A: RMS residual '
                            f'{r["rms_percent"]:.2f} % (threshold {opts.poor_fit_percent:g} %)')
    hyst = _hysteresis(loops, ident, ch.sample_rate)
    step_fits = []
    for data in steps:
        v = _velocity(data, opts.velocity_cutoff)
        x = _displacement(data)
        f_corr = gf.remove(data.force, x, v)
        step_fits += vl.fit_steps(
            data.time, v, f_corr, data.current_command,
            lambda vm, i: ident.force(np.full(i.shape, vm), i), hyst.get('lag_s', 0.0),
            data.current_measured)
    if steps and not step_fits:
        warnings.append('step files given, but no step at constant velocity found: no '
                        'valve figures')
    temps = pts.temperature[~np.isnan(pts.temperature)]
    temperature = ({'mean_degC': float(np.mean(temps)), 'min_degC': float(np.min(temps)),
                    'max_degC': float(np.max(temps))} if temps.size else {})
    if opts.temperature_coefficient and opts.reference_temperature is not None:
        temperature['corrected_to_degC'] = float(opts.reference_temperature)
        temperature['coefficient_per_K'] = float(opts.temperature_coefficient)
    elif not temps.size:
        warnings.append('no temperature channel: the temperature the map holds at is '
                        'unknown')
    if temps.size and np.ptp(temps) > opts.temperature_spread:
        warnings.append(f'the oil temperature spans {np.ptp(temps):.1f} K over the tests '
                        f'(more than {opts.temperature_spread:g} K): condition the damper, or '
                        'correct with --temperature-coefficient')
    return Identified(
        opts.name, vel, currents, forces, dead_row, sign, v_ref, pts, gf, residuals, hyst,
        tuple(step_fits), _valve_summary(step_fits, opts.plant_dt), temperature,
        {'compression': [-range_c[1], -range_c[0]], 'rebound': list(range_r)},
        tuple(warnings), loops, strokes)
