"""The real damper: a force-velocity-current map, its inverse, the valve dynamics, sensors.

A production semi-active damper takes a valve current I (A), not a coefficient. Its force is
a table ``F(v_d, I)`` (N) from a datasheet or test rig: forces at a grid of relative
velocities (m/s, extension / rebound positive, compression negative) for a grid of currents.
Between the grid points the map is bilinear; beyond the outer velocities each row goes on
with the slope of its last segment. The file declares how the current acts,
``current_effect``: ``stiffening`` (the default: more current, more force; a MagneRide / MR
coil, the valves of the shipped maps) or ``softening`` (more current, less force; many CVSA
valves, hard when de-energized). Rows are listed in increasing current either way.

Below the lowest table current (I in [0, I_min)) the valve is *de-energized* or on the way
there: the force blends linearly from the de-energized row at 0 A (its own hydraulic path;
many valves fail to a medium-hard passive setting) to the I_min row, whatever the direction.
The inverse never commands that region; the plant reaches it only when the controller
commands 0 A (dead: no current).

Inverse (:func:`current_for_coefficient`): the current that gives the law's demand c (N s/m)
at the measured v_d, clamped to [I_min, I_max]: a demand below what the map can give gets
the softest current, one above it the hardest (I_min and I_max when stiffening, I_max and
I_min when softening). At |v_d| >= ``v_ref`` the target is the force ``c v_d``, solved
exactly on the row-wise linear map. Near v_d = 0 every current gives almost no force and the
sign of a noisy v_d flips: there the current is interpolated linearly in v_d between the
current for c at -v_ref (compression) and at +v_ref (rebound). The current is then a
continuous function of v_d (no jump at 0, no chatter from noise), and equals the exact
inverse from |v_d| = v_ref on. A force demand (:func:`current_for_force`) is the coefficient
``F / v_d`` beyond v_ref and ``|F| / v_ref`` below it, with the same rule.

One kernel serves both directions: it walks the rows in order of hardness and works in the
*hardness coordinate* u, the current itself when stiffening, the mirrored current
``I_min + I_max - I`` when softening, so that a softening map is solved as the stiffening
map mirrored in current and the stiffening path's arithmetic is the one it always was.

Valve dynamics (:class:`ValveParams`, :func:`valve_step`): the commanded current waits
``command_delay`` whole samples (bus and compute), then the effective current follows it
through an exact first-order lag with ``valve_time_constant``; an optional slew limit
(A/s) caps its change per sample. The state is explicit (:class:`ValveState`).

Sensors (:class:`AdcParams`, :func:`adc_measure`): a ride-height (position) sensor through
an ADC of ``bits`` over ``[lo, hi]``, white noise before quantization, a bias, and a sample
period of whole plant steps (held in between).

Files: ``config/dampers/*.yaml`` (see :func:`load_map`). Kernels are scalar numba-friendly
loops (:mod:`damper_control.core.jit`), vectorized over dampers by the wrappers.
"""

from dataclasses import dataclass
import math
import os

import numpy as np
import yaml

from damper_control.core.jit import njit

# Units a map file may state, with their factor to SI.
UNITS = {
    'velocity': {'m/s': 1.0, 'mm/s': 1e-3},
    'current': {'A': 1.0, 'mA': 1e-3},
    'force': {'N': 1.0, 'kN': 1e3},
}

# How the current acts on the force (a map's ``current_effect``); the first is the default.
CURRENT_EFFECTS = ('stiffening', 'softening')


class DamperMapError(ValueError):
    """A damper map is malformed; the message names the file, the key and the row."""


# ------------------------------------------------------------------------- scalar kernels

@njit(inline='always')
def _lerp(f0, f1, t):
    # Exact at both ends (t = 0 gives f0, t = 1 gives f1): table points are the table.
    if t < 0.5:
        return f0 + t * (f1 - f0)
    return f1 - (1.0 - t) * (f1 - f0)


@njit(inline='always')
def row_piece(vel, v):
    """Return the index i of the velocity piece [vel[i], vel[i + 1]] a row uses at v.

    The outer pieces go on beyond the ends (0 below vel[0], n_v - 2 above vel[-1]).
    """
    n = vel.shape[0]
    if v <= vel[0]:
        return 0
    if v >= vel[n - 1]:
        return n - 2
    i = 0
    while v > vel[i + 1]:
        i += 1
    return i


@njit(inline='always')
def _interp_row(vel, row, v):
    """Return one force row ``row (n_v,)`` at v: linear inside, last slope beyond the ends."""
    i = row_piece(vel, v)
    return _lerp(row[i], row[i + 1], (v - vel[i]) / (vel[i + 1] - vel[i]))


@njit(inline='always')
def map_force(vel, cur, forces, dead, v, current):
    """Return the force (N) of the map at velocity v (m/s) and current (A); scalar.

    vel (n_v,), cur (n_i,), forces (n_i, n_v), dead (n_v,) the de-energized row at 0 A.
    Currents above cur[-1] are held there; below cur[0] the force blends to ``dead`` at 0 A
    (negative or NaN currents count as 0 A).
    """
    n_i = cur.shape[0]
    if not current > 0.0:
        return _interp_row(vel, dead, v)
    if current < cur[0]:
        w = current / cur[0]
        return (1.0 - w) * _interp_row(vel, dead, v) + w * _interp_row(vel, forces[0], v)
    if current >= cur[n_i - 1]:
        return _interp_row(vel, forces[n_i - 1], v)
    j = 0
    while current > cur[j + 1]:
        j += 1
    return _lerp(_interp_row(vel, forces[j], v), _interp_row(vel, forces[j + 1], v),
                 (current - cur[j]) / (cur[j + 1] - cur[j]))


@njit(inline='always')
def _hard_row(vel, forces, soft, k, v):
    # The force at v of row k in order of hardness (k = 0: the softest).
    if soft:
        return _interp_row(vel, forces[forces.shape[0] - 1 - k], v)
    return _interp_row(vel, forces[k], v)


@njit(inline='always')
def _hardness(cur, soft, k):
    # The hardness coordinate of row k in order of hardness: its current when stiffening,
    # the mirrored current I_min + I_max - I when softening (increasing in k either way).
    if soft:
        n_i = cur.shape[0]
        return (cur[0] + cur[n_i - 1]) - cur[n_i - 1 - k]
    return cur[k]


@njit(inline='always')
def _current_of(cur, soft, u):
    # The current of hardness u; the ends are the table's own currents, exactly.
    if not soft:
        return u
    n_i = cur.shape[0]
    top = cur[0] + cur[n_i - 1]
    if not u > top - cur[n_i - 1]:
        return cur[n_i - 1]
    if u >= top - cur[0]:
        return cur[0]
    x = top - u
    return min(max(x, cur[0]), cur[n_i - 1])


@njit(inline='always')
def _softest(cur, soft):
    # The softest commandable current: I_min when stiffening, I_max when softening.
    return cur[cur.shape[0] - 1] if soft else cur[0]


@njit(inline='always')
def _hardness_at(vel, cur, forces, soft, v, f):
    """Return the hardness (:func:`_hardness`) with force f at v != 0 (exact), clamped."""
    n_i = cur.shape[0]
    # |F| grows with the hardness on both sides: work with the force in the direction of v.
    s = 1.0 if v > 0.0 else -1.0
    target = s * f
    lo = s * _hard_row(vel, forces, soft, 0, v)
    if not target > lo:
        return _hardness(cur, soft, 0)
    for j in range(n_i - 1):
        hi = s * _hard_row(vel, forces, soft, j + 1, v)
        if target <= hi:
            u0 = _hardness(cur, soft, j)
            u1 = _hardness(cur, soft, j + 1)
            x = u0 + (u1 - u0) * (target - lo) / (hi - lo)
            # Inside the bracket by construction; NaN only from infinite forces (a v_d near
            # the float limit): the bracket's top, as the demand reached it.
            if not x <= u1:
                return u1
            return x if x >= u0 else u0
        lo = hi
    return _hardness(cur, soft, n_i - 1)


@njit(inline='always')
def _current_at(vel, cur, forces, soft, v, f):
    """Return the current in [cur[0], cur[-1]] with force f at v != 0 (exact), clamped.

    soft: the map's direction (True: softening). A force below the softest row's gives the
    softest current, one above the hardest row's the hardest current.
    """
    return _current_of(cur, soft, _hardness_at(vel, cur, forces, soft, v, f))


@njit(inline='always')
def current_for_coefficient(vel, cur, forces, soft, v_ref, v, c):
    """Return the current (A) that gives coefficient c (N s/m) at measured v (m/s); scalar.

    soft: True for a softening map (``DamperMap.softening``). ``|v| >= v_ref``: the exact
    inverse of the force ``c v``; below: linear in v between the currents for c at -v_ref
    and +v_ref (continuous, no chatter at v = 0). Clamped: the softest current below the
    map's range, the hardest above it. A NaN v or c gives the softest current.
    """
    if not (v == v and c == c):
        return _softest(cur, soft)
    if v >= v_ref or v <= -v_ref:
        return _current_of(cur, soft, _hardness_at(vel, cur, forces, soft, v, c * v))
    u_c = _hardness_at(vel, cur, forces, soft, -v_ref, -c * v_ref)
    u_r = _hardness_at(vel, cur, forces, soft, v_ref, c * v_ref)
    return _current_of(cur, soft, u_c + (u_r - u_c) * (v + v_ref) / (2.0 * v_ref))


@njit(inline='always')
def current_for_force(vel, cur, forces, soft, v_ref, v, f):
    """Return the current (A) that gives force f (N) at measured v (m/s); scalar.

    The coefficient ``f / v`` beyond v_ref, ``|f| / v_ref`` below it, then
    :func:`current_for_coefficient`. A force against the motion (f v < 0) cannot be made by
    a passive damper: the softest current.
    """
    if v >= v_ref or v <= -v_ref:
        c = f / v
    else:
        c = abs(f) / v_ref
    return current_for_coefficient(vel, cur, forces, soft, v_ref, v, c)


@njit(inline='always')
def currents_for_coefficients(vel, cur, forces, soft, v_ref, v, c, out):
    """:func:`current_for_coefficient` over dampers: ``v, c (m,) -> out (m,)``; returns out."""
    for i in range(v.shape[0]):
        out[i] = current_for_coefficient(vel, cur, forces, soft, v_ref, v[i], c[i])
    return out


@njit(inline='always')
def map_forces(vel, cur, forces, dead, v, current, out):
    """:func:`map_force` over dampers: ``v, current (m,) -> out (m,)``; returns out."""
    for i in range(v.shape[0]):
        out[i] = map_force(vel, cur, forces, dead, v[i], current[i])
    return out


@njit(inline='always')
def valve_step(cmd, buf, head, i_eff, alpha, max_step, out):
    """Advance the valve one sample: ``cmd (m,)`` in, effective current ``out (m,)``.

    ``buf (d, m)`` holds the last d commands (d = command_delay; ring with write index
    ``head``), ``i_eff (m,)`` the effective current before the step. The command leaves the
    ring d samples later, the effective current moves ``alpha`` of the way towards it
    (exact first-order lag, :func:`lag_factor`), by at most ``max_step`` A (slew limit x dt;
    inf: none). Updates buf and i_eff in place; returns the new head.
    """
    d = buf.shape[0]
    for i in range(cmd.shape[0]):
        if d > 0:
            target = buf[head, i]
            buf[head, i] = cmd[i]
        else:
            target = cmd[i]
        # alpha = 1 (no lag) takes the target itself, not i + (target - i): exact.
        new = target if alpha == 1.0 else i_eff[i] + alpha * (target - i_eff[i])
        if new - i_eff[i] > max_step:
            new = i_eff[i] + max_step
        elif new - i_eff[i] < -max_step:
            new = i_eff[i] - max_step
        i_eff[i] = new
        out[i] = i_eff[i]
    if d > 0:
        head += 1
        if head == d:
            head = 0
    return head


@njit(inline='always')
def adc_measure(x, noise, bias, lo, step, n_codes):
    """Return one ADC reading of x: ``x + bias + noise`` quantized to ``lo + code step``; scalar.

    code = round((x + bias + noise - lo) / step), clamped to [0, n_codes - 1]; step <= 0
    turns quantization off (noise and bias only).
    """
    y = x + bias + noise
    if step <= 0.0:
        return y
    code = np.floor((y - lo) / step + 0.5)
    if code < 0.0:
        code = 0.0
    elif code > n_codes - 1.0:
        code = n_codes - 1.0
    return lo + code * step


def lag_factor(tau, dt):
    """Exact first-order lag factor over one step: ``1 - exp(-dt/tau)`` (1 when tau = 0)."""
    return 1.0 if tau <= 0 else 1.0 - math.exp(-dt / tau)


# ------------------------------------------------------------------------- the map value

@dataclass(frozen=True)
class DamperMap:
    """A validated damper characteristic, SI units.

    velocities (n_v,) m/s strictly increasing, containing 0; currents (n_i,) A strictly
    increasing, [I_min, I_max] = their ends; forces (n_i, n_v) N, strictly increasing in
    velocity, zero at 0, |F| strictly monotone in current at every v != 0 in the declared
    direction ``current_effect`` (``'stiffening'``: increasing, ``'softening'``:
    decreasing); deenergized (n_v,) N, the force at 0 A; v_ref (m/s) the inverse's
    threshold velocity.
    """

    name: str
    velocities: np.ndarray
    currents: np.ndarray
    forces: np.ndarray
    deenergized: np.ndarray
    v_ref: float
    source: str = ''
    current_effect: str = CURRENT_EFFECTS[0]

    def __post_init__(self):
        for key in ('velocities', 'currents', 'forces', 'deenergized'):
            arr = np.array(getattr(self, key), dtype=np.float64)
            arr.setflags(write=False)
            object.__setattr__(self, key, arr)
        _validate(self, self.source or self.name)

    @property
    def current_min(self):
        """Lowest commandable current I_min (A)."""
        return float(self.currents[0])

    @property
    def current_max(self):
        """Highest commandable current I_max (A)."""
        return float(self.currents[-1])

    @property
    def softening(self):
        """True when the force falls with the current (``current_effect: softening``)."""
        return self.current_effect == 'softening'

    @property
    def softest_current(self):
        """The current of the softest force (A): I_min when stiffening, I_max when softening."""
        return float(_softest(self.currents, self.softening))

    @property
    def hardest_current(self):
        """The current of the hardest force (A): I_max when stiffening, I_min when softening."""
        return self.current_min if self.softening else self.current_max

    def force(self, v, current):
        """Evaluate the map at velocities v, currents (broadcast) in N: ``(...) -> (...)``."""
        v, current = np.broadcast_arrays(np.asarray(v, dtype=np.float64),
                                         np.asarray(current, dtype=np.float64))
        out = np.empty(v.size)
        map_forces(self.velocities, self.currents, self.forces, self.deenergized,
                   np.array(v).ravel(), np.array(current).ravel(),
                   out)
        return out.reshape(v.shape)

    def current_for(self, c, v):
        """Return the current (A) for demand c (N s/m) at measured v (m/s), clamped.

        Broadcast shapes: ``(...) -> (...)``.
        """
        c, v = np.broadcast_arrays(np.asarray(c, dtype=np.float64),
                                   np.asarray(v, dtype=np.float64))
        out = np.empty(v.size)
        currents_for_coefficients(*self.inverse_arrays(), np.array(v).ravel(),
                                  np.array(c).ravel(), out)
        return out.reshape(v.shape)

    def current_for_force(self, f, v):
        """Return the current (A) for force demand f (N) at v (m/s): ``(...) -> (...)``."""
        f, v = np.broadcast_arrays(np.asarray(f, dtype=np.float64),
                                   np.asarray(v, dtype=np.float64))
        arrays = self.inverse_arrays()
        out = np.array([current_for_force(*arrays, vi, fi)
                        for vi, fi in zip(v.ravel(), f.ravel())])
        return out.reshape(v.shape)

    def coefficient_range(self, v):
        """Return the secants F/v (N s/m) softest and hardest, v != 0: ``(...) -> 2 x (...)``.

        At the softest and the hardest current (:attr:`softest_current`,
        :attr:`hardest_current`): I_min and I_max when stiffening, the reverse when softening.
        """
        v = np.asarray(v, dtype=np.float64)
        return (self.force(v, self.softest_current) / v,
                self.force(v, self.hardest_current) / v)

    def as_arrays(self):
        """Return ``(velocities, currents, forces, deenergized, v_ref)`` for the kernels."""
        return self.velocities, self.currents, self.forces, self.deenergized, self.v_ref

    def inverse_arrays(self):
        """Return ``(velocities, currents, forces, softening, v_ref)``: the inverse's arguments.

        The leading arguments of :func:`current_for_coefficient`, :func:`current_for_force`
        and :func:`currents_for_coefficients`.
        """
        return self.velocities, self.currents, self.forces, self.softening, self.v_ref


def map_reach(mp):
    """Return the coefficients ``(lo, hi)`` (N s/m) the map makes on both sides at ±v_ref.

    The secants F/v at the valve's ends, at ``-v_ref`` and ``+v_ref``: ``lo`` the larger of
    the two softest, ``hi`` the smaller of the two hardest (what either direction reaches).
    """
    v = np.array([-mp.v_ref, mp.v_ref])
    soft, hard = mp.coefficient_range(v)
    return float(np.max(soft)), float(np.min(hard))


# How far the map's reach may miss the damper's range (a fraction of c_max - c_min): short
# of it the controller's commands cannot be made; beyond it by more the map is another
# damper's (the truck cabin's 500..3000 N s/m map on the 500..2000 quarter car).
REACH_SHORT = 0.02
REACH_OVER = 0.10


def check_reach(mp, c_min, c_max, where):
    """Refuse a map that is not the damper of ``[c_min, c_max]`` (DamperMapError).

    The map's reach (:func:`map_reach`) must cover the range less :data:`REACH_SHORT` of
    its span at each end and exceed it by at most :data:`REACH_OVER` of it.
    """
    lo, hi = map_reach(mp)
    span = float(c_max) - float(c_min)
    short = lo > c_min + REACH_SHORT * span or hi < c_max - REACH_SHORT * span
    over = lo < c_min - REACH_OVER * span or hi > c_max + REACH_OVER * span
    if short or over:
        raise DamperMapError(
            f'{where}: the map {mp.name} makes {lo:.0f}..{hi:.0f} N s/m at +-{mp.v_ref:g} '
            f'm/s, the damper it drives has [{c_min:g}, {c_max:g}] N s/m: '
            + ('it cannot make the range' if short else 'a map of another damper')
            + ' (of another vehicle model?)')


def _validate(mp, where):
    vel, cur, F, dead = mp.velocities, mp.currents, mp.forces, mp.deenergized
    if mp.current_effect not in CURRENT_EFFECTS:
        raise DamperMapError(f'{where}: current_effect: expected one of '
                             f'{list(CURRENT_EFFECTS)}, got {mp.current_effect!r}')
    if vel.ndim != 1 or vel.size < 3:
        raise DamperMapError(f'{where}: velocities: expected a list of >= 3 numbers')
    if cur.ndim != 1 or cur.size < 2:
        raise DamperMapError(f'{where}: currents: expected a list of >= 2 numbers')
    for key, arr in (('velocities', vel), ('currents', cur), ('deenergized', dead)):
        if not np.all(np.isfinite(arr)):
            raise DamperMapError(f'{where}: {key}: values must be finite, got {arr.tolist()}')
    if not np.all(np.diff(vel) > 0):
        raise DamperMapError(f'{where}: velocities: must be strictly increasing, got '
                             f'{vel.tolist()}')
    if not (vel[0] < 0 < vel[-1] and np.any(vel == 0.0)):
        raise DamperMapError(f'{where}: velocities: must contain 0 and reach both '
                             f'compression (< 0) and rebound (> 0), got {vel.tolist()}')
    if not (cur[0] > 0 and np.all(np.diff(cur) > 0)):
        raise DamperMapError(f'{where}: currents: must be > 0 and strictly increasing, got '
                             f'{cur.tolist()}')
    if F.shape != (cur.size, vel.size):
        raise DamperMapError(f'{where}: forces: expected {cur.size} rows (one per current) '
                             f'of {vel.size} values (one per velocity), got shape {F.shape}')
    if dead.shape != vel.shape:
        raise DamperMapError(f'{where}: deenergized: expected {vel.size} values (one per '
                             f'velocity), got {dead.size}')
    zero = int(np.flatnonzero(vel == 0.0)[0])
    rows = [(f'forces row {j} (current {cur[j]:g} A)', F[j]) for j in range(cur.size)]
    rows.append(('deenergized row (0 A)', dead))
    for label, row in rows:
        bad = np.flatnonzero(~np.isfinite(row))
        if bad.size:
            raise DamperMapError(f'{where}: {label}: force at v = {vel[bad[0]]:g} m/s is '
                                 f'{row[bad[0]]!r}, must be finite')
        if row[zero] != 0.0:
            raise DamperMapError(f'{where}: {label}: force at v = 0 must be 0 N, got '
                                 f'{row[zero]:g}')
        dec = np.flatnonzero(np.diff(row) <= 0)
        if dec.size:
            i = dec[0]
            raise DamperMapError(f'{where}: {label}: force not increasing in velocity between '
                                 f'v = {vel[i]:g} and {vel[i + 1]:g} m/s ({row[i]:g} N, '
                                 f'{row[i + 1]:g} N)')
    # |F| strictly monotone in current at every v != 0 in the declared direction, the end
    # slopes too (the extrapolation beyond the table keeps the order).
    d = -1.0 if mp.current_effect == 'softening' else 1.0
    mag = F * np.sign(vel)
    slopes = np.stack(((F[:, 1] - F[:, 0]) / (vel[1] - vel[0]),
                       (F[:, -1] - F[:, -2]) / (vel[-1] - vel[-2])), axis=1)
    word, must, wrong = (('below', 'fall', 'above') if d < 0 else ('above', 'grow', 'below'))
    for j in range(1, cur.size):
        label = f'forces row {j} (current {cur[j]:g} A)'
        worse = np.flatnonzero((d * mag[j] <= d * mag[j - 1]) & (vel != 0))
        if worse.size:
            i = worse[0]
            nz = vel != 0
            other = CURRENT_EFFECTS[1] if d > 0 else CURRENT_EFFECTS[0]
            hint = (f' (the rows are monotone the other way: current_effect: {other}?)'
                    if np.all(d * np.diff(mag[:, nz], axis=0) < 0) else '')
            raise DamperMapError(f'{where}: {label}: |force| at v = {vel[i]:g} m/s is '
                                 f'{abs(F[j, i]):g} N, not {word} {abs(F[j - 1, i]):g} N of '
                                 f'row {j - 1} ({cur[j - 1]:g} A): with current_effect: '
                                 f'{mp.current_effect}, forces must {must} with the current'
                                 + hint)
        if np.any(d * slopes[j] < d * slopes[j - 1]):
            raise DamperMapError(f'{where}: {label}: an end slope is {wrong} '
                                 f"row {j - 1}'s, so beyond the table the force would "
                                 f'{"grow" if d < 0 else "fall"} with the current '
                                 f'(current_effect: {mp.current_effect})')
    if not (isinstance(mp.v_ref, (int, float)) and math.isfinite(mp.v_ref)
            and 0 < mp.v_ref <= min(-vel[0], vel[-1])):
        raise DamperMapError(f'{where}: inverse.reference_velocity: expected 0 < v_ref <= '
                             f'{min(-vel[0], vel[-1]):g} m/s, got {mp.v_ref!r}')


def _vector(where, key, value):
    if isinstance(value, (str, bytes)) or not isinstance(value, (list, tuple)):
        raise DamperMapError(f'{where}: {key}: expected a list of numbers, got {value!r}')
    if any(isinstance(x, bool) or not isinstance(x, (int, float)) for x in value):
        raise DamperMapError(f'{where}: {key}: expected numbers, got {value!r}')
    return np.array(value, dtype=np.float64)


def map_from_dict(data, where='damper map'):
    """Build a :class:`DamperMap` from the ``damper_map`` mapping of a file.

    Keys: ``name``, ``units`` {velocity: m/s | mm/s, current: A | mA, force: N | kN},
    ``velocities``, ``currents`` (increasing), ``forces`` (one row per current),
    ``deenergized`` (the row at 0 A), ``inverse: {reference_velocity}`` (m/s, in the file's
    velocity unit); optional ``current_effect`` (``stiffening``, the default: |F| grows
    with the current; ``softening``: it falls) and ``provenance`` (free-form).
    DamperMapError naming the key or row otherwise.
    """
    if not isinstance(data, dict):
        raise DamperMapError(f'{where}: expected a mapping damper_map: {{...}}')
    optional = {'provenance', 'current_effect'}
    known = {'name', 'units', 'velocities', 'currents', 'forces', 'deenergized', 'inverse'}
    known |= optional
    unknown = sorted(set(data) - known)
    missing = sorted(known - optional - set(data))
    if unknown or missing:
        raise DamperMapError(f'{where}: missing keys {missing}, unknown keys {unknown}')
    units = data['units']
    if not isinstance(units, dict) or set(units) != set(UNITS):
        raise DamperMapError(f'{where}: units: expected {{velocity, current, force}}, got '
                             f'{units!r}')
    scale = {}
    for key, table in UNITS.items():
        if units[key] not in table:
            raise DamperMapError(f'{where}: units.{key}: {units[key]!r} is not one of '
                                 f'{list(table)}')
        scale[key] = table[units[key]]
    rows = data['forces']
    if not isinstance(rows, list) or not rows:
        raise DamperMapError(f'{where}: forces: expected a list of rows, one per current')
    vel = _vector(where, 'velocities', data['velocities']) * scale['velocity']
    forces = []
    for j, row in enumerate(rows):
        arr = _vector(where, f'forces row {j}', row)
        if arr.size != vel.size:
            raise DamperMapError(f'{where}: forces row {j}: {arr.size} values for '
                                 f'{vel.size} velocities')
        forces.append(arr * scale['force'])
    inv = data['inverse']
    if not isinstance(inv, dict) or set(inv) != {'reference_velocity'}:
        raise DamperMapError(f'{where}: inverse: expected {{reference_velocity: m/s}}, got '
                             f'{inv!r}')
    v_ref = inv['reference_velocity']
    if isinstance(v_ref, bool) or not isinstance(v_ref, (int, float)):
        raise DamperMapError(f'{where}: inverse.reference_velocity: expected a number, got '
                             f'{v_ref!r}')
    effect = data.get('current_effect', CURRENT_EFFECTS[0])
    if not isinstance(effect, str) or effect not in CURRENT_EFFECTS:
        raise DamperMapError(f'{where}: current_effect: expected one of '
                             f'{list(CURRENT_EFFECTS)}, got {effect!r}')
    return DamperMap(
        name=str(data['name']), velocities=vel,
        currents=_vector(where, 'currents', data['currents']) * scale['current'],
        forces=np.array(forces),
        deenergized=_vector(where, 'deenergized', data['deenergized']) * scale['force'],
        v_ref=float(v_ref) * scale['velocity'], source=where, current_effect=effect)


def map_to_dict(mp):
    """Return the ``damper_map`` mapping of a :class:`DamperMap` (SI units, plain lists).

    The inverse of :func:`map_from_dict` (``current_effect`` always stated).
    """
    return {'name': mp.name, 'units': {'velocity': 'm/s', 'current': 'A', 'force': 'N'},
            'current_effect': mp.current_effect,
            'velocities': mp.velocities.tolist(), 'currents': mp.currents.tolist(),
            'forces': mp.forces.tolist(), 'deenergized': mp.deenergized.tolist(),
            'inverse': {'reference_velocity': float(mp.v_ref)}}


def mirrored(mp, name=None):
    """Return the map with its current axis mirrored in [I_min, I_max], the other direction.

    ``F'(v, I) = F(v, I_min + I_max - I)`` on [I_min, I_max] (rows in reverse order at the
    mirrored currents), the de-energized row (0 A) kept: a stiffening valve's softening twin
    and back.
    """
    cur = mp.currents
    effect = CURRENT_EFFECTS[1] if mp.current_effect == CURRENT_EFFECTS[0] else \
        CURRENT_EFFECTS[0]
    return DamperMap(name or f'{mp.name}_mirrored', mp.velocities,
                     ((cur[0] + cur[-1]) - cur)[::-1], mp.forces[::-1], mp.deenergized,
                     mp.v_ref, current_effect=effect)


def load_map(path):
    """Read a damper map file (``config/dampers/*.yaml``): ``-> DamperMap``.

    The file holds one mapping ``damper_map: {...}`` (:func:`map_from_dict`).
    """
    path = os.fspath(path)
    try:
        with open(path, encoding='utf-8') as fh:
            doc = yaml.safe_load(fh)
    except yaml.YAMLError as exc:
        raise DamperMapError(f'{path}: not valid YAML: {exc}') from None
    if not isinstance(doc, dict) or 'damper_map' not in doc:
        raise DamperMapError(f'{path}: expected a top-level key damper_map')
    return map_from_dict(doc['damper_map'], path)


def linear_map(c_min, c_max, currents=(0.3, 1.6), velocities=(-1.0, 0.0, 1.0), v_ref=0.05,
               name='linear'):
    """Return the ideal damper as a map: ``F = c(I) v``, c linear in I from c_min to c_max.

    currents (A) must be > 0 at the low end for the table; ``currents=(a, b)`` maps a to
    c_min and b to c_max. De-energized: c_min.
    """
    cur = np.asarray(currents, dtype=np.float64)
    vel = np.asarray(velocities, dtype=np.float64)
    c = c_min + (c_max - c_min) * (cur - cur[0]) / (cur[-1] - cur[0])
    return DamperMap(name=name, velocities=vel, currents=cur, forces=c[:, None] * vel[None],
                     deenergized=c_min * vel, v_ref=float(v_ref))


# -------------------------------------------------------------------- valve and sensors

@dataclass(frozen=True)
class ValveParams:
    """Valve dynamics, SI units.

    valve_time_constant (s, >= 0: first-order lag, 0 = none), command_delay (whole samples,
    >= 0), slew_limit (A/s, > 0, inf = none).
    """

    valve_time_constant: float = 0.0
    command_delay: int = 0
    slew_limit: float = math.inf

    def __post_init__(self):
        tau = self.valve_time_constant
        if isinstance(tau, bool) or not (isinstance(tau, (int, float)) and math.isfinite(tau)
                                         and tau >= 0):
            raise ValueError(f'valve_time_constant: expected a finite value >= 0 s, got '
                             f'{tau!r}')
        d: float = self.command_delay  # a whole float (2.0) is taken as that int
        if isinstance(d, float) and d.is_integer():
            object.__setattr__(self, 'command_delay', int(d))
        if isinstance(self.command_delay, bool) or not isinstance(self.command_delay, int) \
                or self.command_delay < 0:
            raise ValueError(f'command_delay: expected a whole number of samples >= 0, got '
                             f'{d!r}')
        if not (isinstance(self.slew_limit, (int, float)) and self.slew_limit > 0):
            raise ValueError(f'slew_limit: expected a value > 0 A/s (inf: none), got '
                             f'{self.slew_limit!r}')

    @property
    def ideal(self):
        """True without lag, delay and slew limit."""
        return (self.valve_time_constant == 0 and self.command_delay == 0
                and self.slew_limit == math.inf)


class ValveState:
    """Explicit state of m valves: the delay ring ``buf (d, m)``, ``head``, ``i_eff (m,)``.

    :meth:`step` applies :func:`valve_step`; ``initial`` (A) fills the ring and i_eff.
    """

    __slots__ = ('buf', 'head', 'i_eff', 'alpha', 'max_step')

    def __init__(self, params, m, dt, initial):
        self.buf = np.full((params.command_delay, m), float(initial))
        self.head = 0
        self.i_eff = np.full(m, float(initial))
        self.alpha = lag_factor(params.valve_time_constant, dt)
        self.max_step = params.slew_limit * dt

    def step(self, cmd, out):
        """Command ``cmd (m,)`` A in, effective current ``out (m,)`` A; returns out."""
        self.head = valve_step(cmd, self.buf, self.head, self.i_eff, self.alpha,
                               self.max_step, out)
        return out


@dataclass(frozen=True)
class AdcParams:
    """A position sensor through an ADC: ``bits`` (0: no quantization) over [lo, hi] (m).

    noise_std (m, white, before quantization), bias (m), sample_period (whole plant steps
    between readings, held in between; 1 = every step).
    """

    bits: int = 0
    lo: float = -0.1
    hi: float = 0.1
    noise_std: float = 0.0
    bias: float = 0.0
    sample_period: int = 1

    def __post_init__(self):
        for key in ('bits', 'sample_period'):
            v = getattr(self, key)
            if isinstance(v, float) and v.is_integer():
                object.__setattr__(self, key, int(v))
        if not isinstance(self.bits, int) or not 0 <= self.bits <= 32:
            raise ValueError(f'adc bits: expected an integer in [0, 32], got {self.bits!r}')
        if not isinstance(self.sample_period, int) or self.sample_period < 1:
            raise ValueError(f'sample_period: expected a whole number of steps >= 1, got '
                             f'{self.sample_period!r}')
        for key in ('lo', 'hi', 'noise_std', 'bias'):
            if not math.isfinite(getattr(self, key)):
                raise ValueError(f'adc {key}: expected a finite number, got '
                                 f'{getattr(self, key)!r}')
        if not self.lo < self.hi:
            raise ValueError(f'adc range: need lo < hi, got {self.lo}, {self.hi}')
        if self.noise_std < 0:
            raise ValueError(f'noise_std: must be >= 0, got {self.noise_std}')

    @property
    def resolution(self):
        """One ADC step (m), 0 without quantization."""
        return 0.0 if self.bits == 0 else (self.hi - self.lo) / (2 ** self.bits)

    @property
    def n_codes(self):
        """Number of ADC codes 2^bits (0 without quantization)."""
        return 0 if self.bits == 0 else 2 ** self.bits

    @property
    def ideal(self):
        """True when the reading is the position itself."""
        return (self.bits == 0 and self.noise_std == 0 and self.bias == 0
                and self.sample_period == 1)

    def measure(self, x, noise):
        """Return readings of positions x, standard-normal draws noise: ``(...) -> (...)``."""
        x, z = np.broadcast_arrays(np.asarray(x, dtype=np.float64),
                                   np.asarray(noise, dtype=np.float64))
        out = np.array([adc_measure(a, b * self.noise_std, self.bias, self.lo,
                                    self.resolution, float(self.n_codes))
                        for a, b in zip(x.ravel(), z.ravel())])
        return out.reshape(x.shape)


class ValveCommand:
    """The controller's valve currents: the law's coefficients through the map's inverse.

    ``failsafe_current`` (A, within [I_min, I_max]) is what a damper in failsafe gets (a
    medium-hard setting: nearer I_min on a softening valve), never the inverse of
    failsafe_c. Either direction of map (:attr:`DamperMap.current_effect`). One per
    controller; no allocation per sample.
    """

    __slots__ = ('map', 'failsafe_current', '_arrays')

    def __init__(self, mp, failsafe_current):
        fc = failsafe_current
        if isinstance(fc, bool) or not isinstance(fc, (int, float)) or not (
                mp.current_min <= fc <= mp.current_max):
            raise ValueError(f'failsafe_current: {fc!r} outside the valve range '
                             f'[{mp.current_min}, {mp.current_max}] A of map {mp.name}')
        self.map = mp
        self.failsafe_current = float(fc)
        self._arrays = mp.inverse_arrays()

    def currents(self, v, c, out, failsafe=None):
        """Currents for coefficients c at velocities v, ``(m,) -> out (m,)``; returns out.

        ``failsafe``: indices of the dampers in failsafe (they get failsafe_current), or
        None.
        """
        currents_for_coefficients(*self._arrays, v, c, out)
        if failsafe is not None:
            for i in failsafe:
                out[i] = self.failsafe_current
        return out


class ActingDamper:
    """The damper that acts for the coefficients sent: the map at the valve's lagged current.

    What the plant model predicts of m dampers: each commanded coefficient c becomes the
    valve current of the map's inverse at the controller's v (as :class:`ValveCommand`
    sends it), passes the valve (:class:`ValveState`: delay, lag, slew limit of ``valve``, a
    :class:`ValveParams`) and gives the map's force at the effective current. ``mp`` None:
    the damper is ``c v`` and the valve acts on the coefficient itself. ``initial``: the
    command in effect before the first (A with a map, default the softest current; N s/m
    without, required). :meth:`coefficients` steps the valve once per sample; no
    allocation per sample.
    """

    __slots__ = ('map', 'valve', '_inverse', '_forward', '_current')

    def __init__(self, mp, valve, m, dt, initial=None):
        if initial is None:
            if mp is None:
                raise ValueError('ActingDamper: without a map the initial coefficient is '
                                 'needed')
            initial = mp.softest_current
        self.map = mp
        self.valve = ValveState(valve, m, dt, initial)
        self._inverse = None if mp is None else mp.inverse_arrays()
        self._forward = None if mp is None else mp.as_arrays()[:4]
        self._current = np.empty(m)

    def coefficients(self, v, c, out):
        """Return ``F / v`` of the acting dampers, ``v, c (m,) -> out (m,)`` N s/m.

        v the controller's damper velocities (m/s), c the coefficients commanded this
        sample (N s/m). Where v = 0 (no force, no power) the commanded c stands in.
        """
        valve = self.valve
        if self.map is None:
            valve.step(c, out)
            return out
        inverse, forward = self._inverse, self._forward
        assert inverse is not None and forward is not None  # both set with the map
        vel, cur, forces, soft, v_ref = inverse
        valve.head = _acting_coefficients(vel, cur, forces, soft, v_ref, forward[3],
                                          valve.buf, valve.head, valve.i_eff, valve.alpha,
                                          valve.max_step, v, c, self._current, out)
        return out


@njit
def _acting_coefficients(vel, cur, forces, soft, v_ref, dead, buf, head, i_eff, alpha,
                         max_step, v, c, current, out):
    # ActingDamper.coefficients in one kernel (one call per sample): the inverse, the
    # valve step, the map's force at the effective current over v. Returns the ring head.
    currents_for_coefficients(vel, cur, forces, soft, v_ref, v, c, current)
    head = valve_step(current, buf, head, i_eff, alpha, max_step, out)
    for i in range(out.shape[0]):
        f = map_force(vel, cur, forces, dead, v[i], out[i])
        out[i] = f / v[i] if v[i] != 0.0 else c[i]
    return head


# ------------------------------------------------------------ a measured map's range

# A run whose share of samples beyond a measured map's tested velocities exceeds this
# warns: there the map only extrapolates its last slope.
BEYOND_RANGE_WARN_SHARE = 0.05


def measured_range(path):
    """Return a measured map file's tested velocities ``(v_lo < 0, v_hi > 0)`` m/s, or None.

    From ``provenance.velocity_range`` (``{compression: [a, b], rebound: [c, d]}``, written
    by identify_damper): ``(a, d)``. None for a map without it (the shipped formula maps).
    """
    try:
        with open(os.fspath(path), encoding='utf-8') as fh:
            doc = yaml.safe_load(fh)
        rng = doc['damper_map']['provenance']['velocity_range']
        lo, hi = float(rng['compression'][0]), float(rng['rebound'][1])
    except (OSError, yaml.YAMLError, KeyError, TypeError, IndexError, ValueError):
        return None
    return (lo, hi) if lo < 0 < hi else None


def share_beyond(v, rng):
    """Return the share of samples ``v (...)`` outside ``rng = (v_lo, v_hi)``, all dampers."""
    v = np.asarray(v, dtype=np.float64)
    return float(np.mean((v < rng[0]) | (v > rng[1]))) if v.size else 0.0
