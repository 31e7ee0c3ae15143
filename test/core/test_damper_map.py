"""The damper map, its inverse, the valve dynamics and the ADC against independent truth."""

import copy
import math

from hypothesis import example, given, settings, strategies as st
import numpy as np
import pytest
import yaml

from damper_control.core import damper_map as dm
from damper_control.core.paths import config_path

SHIPPED = ('quarter_car_cdc', 'truck_cab_cdc')


def _load(name):
    return dm.load_map(config_path('dampers', f'{name}.yaml'))


def _raw(name):
    with open(config_path('dampers', f'{name}.yaml'), encoding='utf-8') as fh:
        return yaml.safe_load(fh)['damper_map']


def _bilinear(mp, v, current):
    # Independent forward truth: np.interp along velocity (the end slopes by hand), then
    # along current; written here without the kernels.
    vel, cur, F = mp.velocities, mp.currents, mp.forces

    def row(r):
        if v < vel[0]:
            return r[0] + (r[1] - r[0]) / (vel[1] - vel[0]) * (v - vel[0])
        if v > vel[-1]:
            return r[-1] + (r[-1] - r[-2]) / (vel[-1] - vel[-2]) * (v - vel[-1])
        return np.interp(v, vel, r)
    col = np.array([row(F[j]) for j in range(cur.size)])
    return float(np.interp(min(max(current, cur[0]), cur[-1]), cur, col))


@pytest.mark.parametrize('name', SHIPPED)
def test_forward_map_is_the_bilinear_table(name):
    mp = _load(name)
    rng = np.random.default_rng(3)
    vs = np.concatenate((mp.velocities, rng.uniform(-2.0, 2.0, 200)))
    cs = np.concatenate((np.resize(mp.currents, mp.velocities.size),
                         rng.uniform(mp.current_min, mp.current_max, 200)))
    got = mp.force(vs, cs)
    want = np.array([_bilinear(mp, v, c) for v, c in zip(vs, cs)])
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-9)
    # Table points are the table.
    np.testing.assert_array_equal(mp.force(mp.velocities[None, :], mp.currents[:, None]),
                                  mp.forces)


@pytest.mark.parametrize('name', SHIPPED)
def test_shipped_maps_span_the_damping_range_and_are_digressive(name):
    mp = _load(name)
    c_min, c_max = {'quarter_car_cdc': (500.0, 2000.0), 'truck_cab_cdc': (500.0, 3000.0)}[name]
    for v in (-mp.v_ref, mp.v_ref):
        soft, hard = mp.coefficient_range(v)
        assert soft <= c_min * (1 + 1e-9) and hard >= c_max * (1 - 1e-9)
    # Digressive: the secant F / v falls with |v| on every row, both sides.
    pos = mp.velocities > 0
    neg = mp.velocities < 0
    sec = mp.forces / np.where(mp.velocities == 0, 1.0, mp.velocities)
    assert np.all(np.diff(sec[:, pos], axis=1) < 0)
    assert np.all(np.diff(sec[:, neg], axis=1) > 0)
    # De-energized: medium-hard, between the softest and the hardest rows.
    nz = mp.velocities != 0
    mag = np.abs(mp.deenergized[nz])
    assert np.all(mag > np.abs(mp.forces[0, nz])) and np.all(mag < np.abs(mp.forces[-1, nz]))


@pytest.mark.parametrize('name', SHIPPED)
def test_inverse_round_trip_beyond_the_threshold(name):
    mp = _load(name)
    rng = np.random.default_rng(11)
    v = rng.uniform(mp.v_ref, 2.0, 4000) * rng.choice((-1.0, 1.0), 4000)
    v[:4] = (mp.v_ref, -mp.v_ref, 2.0, -2.0)
    lo = mp.force(v, mp.current_min)
    hi = mp.force(v, mp.current_max)
    F = lo + rng.uniform(0.0, 1.0, v.size) * (hi - lo)   # every achievable force
    F[4:8] = lo[4:8]
    F[8:12] = hi[8:12]
    for current in (mp.current_for(F / v, v), mp.current_for_force(F, v)):
        assert np.all((current >= mp.current_min) & (current <= mp.current_max))
        err = np.abs(mp.force(v, current) - F) / np.abs(F)
        assert err.max() < 0.005


@pytest.mark.parametrize('name', SHIPPED)
def test_inverse_clamps_unreachable_demands(name):
    mp = _load(name)
    v = np.array([0.3, -0.3, 1.0])
    assert np.all(mp.current_for(np.full(3, 1e6), v) == mp.current_max)
    assert np.all(mp.current_for(np.zeros(3), v) == mp.current_min)
    assert np.all(mp.current_for(np.full(3, -50.0), v) == mp.current_min)
    # A force against the motion cannot come from a passive damper: softest.
    assert np.all(mp.current_for_force(np.array([-100.0, 100.0, -1.0]), v) == mp.current_min)
    assert mp.current_for(np.nan, 0.3) == mp.current_min
    assert mp.current_for(1000.0, np.nan) == mp.current_min


@settings(max_examples=300, deadline=None)
@given(c=st.floats(allow_nan=True, allow_infinity=True, width=64),
       v=st.floats(allow_nan=True, allow_infinity=True, width=64),
       f=st.floats(allow_nan=True, allow_infinity=True, width=64))
@example(c=1109.0, v=1.6212961173000688e305, f=0.0)  # c v overflows: was NaN
@pytest.mark.slow
def test_currents_never_leave_the_range(c, v, f):
    for name in SHIPPED:
        mp = _load(name)
        for current in (mp.current_for(c, v), mp.current_for_force(f, v)):
            assert mp.current_min <= float(current) <= mp.current_max


@pytest.mark.parametrize('name', SHIPPED)
def test_no_chatter_near_zero_velocity(name):
    mp = _load(name)
    c = np.array([500.0, 900.0, 1250.0, 1800.0])
    # Noise around v_d = 0: the current moves in proportion to v_d, never jumps.
    eps = 1e-4
    noisy = mp.current_for(c[:, None], eps * np.array([-1.0, 1.0, -1.0, 1.0])[None, :])
    slope = (mp.current_max - mp.current_min) / (2 * mp.v_ref)
    assert np.all(np.ptp(noisy, axis=1) <= slope * 2 * eps * (1 + 1e-12))
    # Continuous everywhere: a fine sweep through +-2 v_ref has no step larger than the
    # Lipschitz bound of the blend (inside) or of the exact inverse (outside, smooth).
    v = np.linspace(-2 * mp.v_ref, 2 * mp.v_ref, 40001)
    for ci in c:
        i = mp.current_for(ci, v)
        assert np.max(np.abs(np.diff(i))) < 1e-3
    # Beyond v_ref it is the exact inverse; at +-v_ref both rules agree.
    for s in (-1.0, 1.0):
        vb = s * mp.v_ref
        i = mp.current_for(c, vb)
        np.testing.assert_allclose(mp.force(vb, i), np.clip(
            c * vb * s, *sorted((mp.force(vb, mp.current_min) * s,
                                 mp.force(vb, mp.current_max) * s))) * s, rtol=1e-9)


def test_below_minimum_current_blends_to_the_deenergized_row():
    mp = _load('quarter_car_cdc')
    v = mp.velocities
    np.testing.assert_array_equal(mp.force(v, 0.0), mp.deenergized)
    np.testing.assert_array_equal(mp.force(v, -1.0), mp.deenergized)
    half = mp.force(v, 0.5 * mp.current_min)
    np.testing.assert_allclose(half, 0.5 * (mp.deenergized + mp.forces[0]), rtol=1e-12)
    np.testing.assert_array_equal(mp.force(v, 10.0), mp.forces[-1])


def test_linear_map_is_the_ideal_damper():
    mp = dm.linear_map(500.0, 2000.0, currents=(0.3, 1.6))
    rng = np.random.default_rng(5)
    c = rng.uniform(500.0, 2000.0, 1000)
    v = rng.uniform(-1.5, 1.5, 1000)
    v[np.abs(v) < mp.v_ref] += np.sign(v[np.abs(v) < mp.v_ref] + 1e-300) * mp.v_ref
    current = mp.current_for(c, v)
    np.testing.assert_allclose(mp.force(v, current), c * v, rtol=1e-12)
    # Below v_ref too: c linear in I and F linear in v make the blend exact.
    v0 = rng.uniform(-mp.v_ref, mp.v_ref, 1000)
    np.testing.assert_allclose(mp.force(v0, mp.current_for(c, v0)), c * v0, rtol=1e-9,
                               atol=1e-9)


# --------------------------------------------------------------------- validation

def _bad(mutate):
    data = copy.deepcopy(_raw('quarter_car_cdc'))
    mutate(data)
    with pytest.raises(dm.DamperMapError) as exc:
        dm.map_from_dict(data, 'bad.yaml')
    return str(exc.value)


def test_shipped_maps_load_and_state_units():
    for name in SHIPPED:
        assert _raw(name)['units'] == {'velocity': 'm/s', 'current': 'A', 'force': 'N'}
        assert _load(name).name == name


def test_bad_maps_name_the_row():
    def swap(data):
        data['forces'][3], data['forces'][4] = data['forces'][4], data['forces'][3]
    msg = _bad(swap)
    assert 'forces row 4 (current 1.1 A)' in msg and 'grow with the current' in msg

    def dent(data):
        data['forces'][2][12] = data['forces'][2][11] - 1.0
    msg = _bad(dent)
    assert 'forces row 2 (current 0.7 A)' in msg and 'not increasing in velocity' in msg

    def nan(data):
        data['forces'][5][3] = float('nan')
    msg = _bad(nan)
    assert 'forces row 5' in msg and 'finite' in msg

    def offset(data):
        data['deenergized'][8] = 3.0
    assert 'deenergized row (0 A)' in _bad(offset) and 'v = 0' in _bad(offset)

    def short(data):
        data['forces'][1] = data['forces'][1][:-1]
    assert 'forces row 1: 16 values for 17 velocities' in _bad(short)


def test_bad_map_keys_and_units():
    assert "units.force: 'lbf'" in _bad(lambda d: d['units'].update(force='lbf'))
    assert 'unknown keys' in _bad(lambda d: d.update(extra=1))
    assert 'missing keys' in _bad(lambda d: d.pop('deenergized'))
    assert 'currents' in _bad(lambda d: d.update(currents=[0.3, 0.2, 0.7, 0.9, 1.1, 1.3, 1.6]))
    assert 'velocities' in _bad(lambda d: d.update(velocities=list(range(17))))
    assert 'reference_velocity' in _bad(lambda d: d['inverse'].update(reference_velocity=9))
    assert 'reference_velocity' in _bad(lambda d: d['inverse'].update(reference_velocity=0))


def test_units_are_converted():
    data = copy.deepcopy(_raw('quarter_car_cdc'))
    data['units'] = {'velocity': 'mm/s', 'current': 'mA', 'force': 'kN'}
    data['velocities'] = [v * 1e3 for v in data['velocities']]
    data['currents'] = [c * 1e3 for c in data['currents']]
    data['forces'] = [[f * 1e-3 for f in row] for row in data['forces']]
    data['deenergized'] = [f * 1e-3 for f in data['deenergized']]
    data['inverse']['reference_velocity'] = 52.0
    a, b = dm.map_from_dict(data), _load('quarter_car_cdc')
    np.testing.assert_allclose(a.forces, b.forces, rtol=1e-12)
    np.testing.assert_allclose(a.currents, b.currents, rtol=1e-12)
    np.testing.assert_allclose(a.velocities, b.velocities, rtol=1e-12)
    assert a.v_ref == pytest.approx(b.v_ref, rel=1e-12)


def test_load_map_errors_name_the_file(tmp_path):
    p = tmp_path / 'x.yaml'
    p.write_text('other: 1\n')
    with pytest.raises(dm.DamperMapError, match='x.yaml: expected a top-level key'):
        dm.load_map(p)
    p.write_text('damper_map: [\n')
    with pytest.raises(dm.DamperMapError, match='not valid YAML'):
        dm.load_map(p)


# ------------------------------------------------------------------- valve dynamics

def _response(params, cmd, dt, initial=0.0):
    m = cmd.shape[1]
    state = dm.ValveState(params, m, dt, initial)
    out = np.empty_like(cmd)
    for k in range(cmd.shape[0]):
        state.step(cmd[k], out[k])
    return out


@pytest.mark.parametrize('tau', [0.005, 0.010, 0.014, 0.040])
def test_valve_lag_63_percent_point_at_tau(tau):
    dt = 0.001
    cmd = np.ones((400, 1))
    i_eff = _response(dm.ValveParams(valve_time_constant=tau), cmd, dt)[:, 0]
    # out[k] is the current over step k, i.e. reached at t = (k + 1) dt.
    t_63 = (np.argmax(i_eff >= 1.0 - math.exp(-1.0)) + 1) * dt
    assert abs(t_63 - tau) <= dt
    # And it is the continuous first-order response sampled: 1 - exp(-t / tau).
    t = (np.arange(400) + 1) * dt
    np.testing.assert_allclose(i_eff, 1.0 - np.exp(-t / tau), rtol=1e-12)


@pytest.mark.parametrize('delay', [0, 1, 3, 10])
def test_delay_holds_whole_samples(delay):
    rng = np.random.default_rng(delay)
    cmd = rng.uniform(0.3, 1.6, (200, 4))
    out = _response(dm.ValveParams(command_delay=delay), cmd, 0.001, initial=0.7)
    np.testing.assert_array_equal(out[delay:], cmd[:200 - delay])
    np.testing.assert_array_equal(out[:delay], 0.7)


def test_slew_limit_ramps():
    out = _response(dm.ValveParams(slew_limit=100.0), np.full((30, 1), 1.6), 0.001,
                    initial=0.3)[:, 0]
    ramp = 0.3 + 0.1 * (np.arange(30) + 1)
    np.testing.assert_allclose(out, np.minimum(ramp, 1.6), rtol=1e-12)


def test_valve_params_validate():
    with pytest.raises(ValueError, match='command_delay'):
        dm.ValveParams(command_delay=1.5)
    with pytest.raises(ValueError, match='valve_time_constant'):
        dm.ValveParams(valve_time_constant=-0.01)
    with pytest.raises(ValueError, match='slew_limit'):
        dm.ValveParams(slew_limit=0.0)
    assert dm.ValveParams(command_delay=2.0).command_delay == 2
    assert dm.ValveParams().ideal and not dm.ValveParams(command_delay=1).ideal


# ------------------------------------------------------------------------------ ADC

def test_adc_quantizes_to_its_resolution():
    adc = dm.AdcParams(bits=12, lo=-0.1, hi=0.1)
    q = 0.2 / 4096
    assert adc.resolution == q
    x = np.linspace(-0.0999, 0.0999, 100001)
    y = adc.measure(x, np.zeros_like(x))
    codes = (y - adc.lo) / q
    np.testing.assert_allclose(codes, np.round(codes), atol=1e-6)   # on the grid
    assert np.max(np.abs(y - x)) <= q / 2 * (1 + 1e-9)             # nearest level
    assert np.unique(np.round(codes)).size == pytest.approx(0.1998 / q, abs=2)
    # Beyond the range: the end codes.
    assert adc.measure(1.0, 0.0) == adc.lo + 4095 * q
    assert adc.measure(-1.0, 0.0) == adc.lo


def test_adc_noise_and_bias_before_quantization():
    adc = dm.AdcParams(bits=0, noise_std=0.002, bias=0.001)
    z = np.random.default_rng(1).standard_normal(200000)
    y = adc.measure(np.zeros_like(z), z)
    assert np.mean(y) == pytest.approx(0.001, abs=4 * 0.002 / math.sqrt(z.size))
    assert np.std(y) == pytest.approx(0.002, rel=0.01)
    assert dm.AdcParams().ideal and not adc.ideal


# ------------------------------------------------------------------- softening maps

def _softening_twin(mp):
    # Built by hand (not dm.mirrored): F_soft(v, I) = F_stiff(v, I_min + I_max - I), the rows
    # in reverse order at the mirrored currents, the de-energized row kept.
    top = mp.currents[0] + mp.currents[-1]
    return dm.DamperMap(f'{mp.name}_soft', mp.velocities, (top - mp.currents)[::-1],
                        mp.forces[::-1], mp.deenergized, mp.v_ref,
                        current_effect='softening')


def _dyadic_map():
    """Return a digressive stiffening map on dyadic currents (exact mirrors)."""
    vel = np.array([-1.5, -0.5, -0.2, -0.05, 0.0, 0.05, 0.2, 0.5, 1.5])
    cur = np.array([0.25, 0.5, 0.75, 1.0, 1.5])
    c0 = np.array([450.0, 700.0, 1100.0, 1600.0, 2300.0])
    shape = np.where(vel > 0, 0.12, 0.08) * np.tanh(vel / np.where(vel > 0, 0.12, 0.08))
    forces = c0[:, None] * (0.6 * shape + 0.4 * vel)[None, :]
    return dm.DamperMap('dyadic', vel, cur, forces, 1200.0 * (0.6 * shape + 0.4 * vel), 0.05)


def _probe(rng, mp, n=20000):
    v = np.concatenate([rng.uniform(-2.5, 2.5, n), rng.uniform(-mp.v_ref, mp.v_ref, n),
                        [0.0, mp.v_ref, -mp.v_ref, np.nan, 1.0, 1e305]])
    c = np.concatenate([rng.uniform(-100.0, 4000.0, 2 * n), [900.0, 1e9, -1.0, 900.0,
                                                             np.nan, 1109.0]])
    return v, c


def test_a_mirrored_softening_map_gives_the_mirrored_currents_exactly():
    stiff = _dyadic_map()
    soft = _softening_twin(stiff)
    top = stiff.currents[0] + stiff.currents[-1]
    assert np.array_equal(top - soft.currents[::-1], stiff.currents)  # exact: dyadic
    v, c = _probe(np.random.default_rng(21), stiff)
    np.testing.assert_array_equal(soft.current_for(c, v), top - stiff.current_for(c, v))
    f = c[:3000] * v[:3000] * 0.9
    np.testing.assert_array_equal(soft.current_for_force(f, v[:3000]),
                                  top - stiff.current_for_force(f, v[:3000]))
    # The same force at the mirrored current (forward map, to rounding), and the same range.
    i = stiff.current_for(c, v)
    ok = np.isfinite(v) & (np.abs(v) < 10)
    np.testing.assert_allclose(soft.force(v[ok], top - i[ok]), stiff.force(v[ok], i[ok]),
                               rtol=1e-12, atol=1e-9)
    vz = np.array([-1.0, -0.1, 0.07, 0.9])
    np.testing.assert_array_equal(np.array(soft.coefficient_range(vz)),
                                  np.array(stiff.coefficient_range(vz)))


@pytest.mark.parametrize('name', SHIPPED)
def test_softening_inverse_clamps_to_the_hardest_and_softest_ends(name):
    mp = _softening_twin(_load(name))
    assert mp.softening and mp.softest_current == mp.current_max
    assert mp.hardest_current == mp.current_min
    v = np.array([0.3, -0.3, 1.0, 0.01])
    # Above what the map can give: the hardest force's current, I_min on a softening valve.
    assert np.all(mp.current_for(np.full(4, 1e6), v) == mp.current_min)
    assert np.all(mp.current_for(np.zeros(4), v) == mp.current_max)
    assert np.all(mp.current_for(np.full(4, -50.0), v) == mp.current_max)
    assert np.all(mp.current_for_force(np.array([-100.0, 100.0, -1.0, 0.0]), v)
                  == mp.current_max)
    assert mp.current_for(np.nan, 0.3) == mp.current_max
    assert mp.current_for(1000.0, np.nan) == mp.current_max
    # More demand, less current: monotone the other way.
    c = np.linspace(0.0, 4000.0, 401)
    for vi in (-0.8, -0.02, 0.0, 0.03, 0.4):
        assert np.all(np.diff(mp.current_for(c, vi)) <= 0)


@pytest.mark.parametrize('name', SHIPPED)
@pytest.mark.parametrize('effect', ['stiffening', 'softening'])
def test_round_trip_force_current_force(name, effect):
    mp = _load(name)
    if effect == 'softening':
        mp = _softening_twin(mp)
    rng = np.random.default_rng(31)
    v = rng.uniform(mp.v_ref, 2.0, 3000) * rng.choice((-1.0, 1.0), 3000)
    soft = np.array([_bilinear(mp, x, mp.softest_current) for x in v])
    hard = np.array([_bilinear(mp, x, mp.hardest_current) for x in v])
    F = soft + rng.uniform(0.0, 1.0, v.size) * (hard - soft)
    for current in (mp.current_for(F / v, v), mp.current_for_force(F, v)):
        assert np.all((current >= mp.current_min) & (current <= mp.current_max))
        back = np.array([_bilinear(mp, x, i) for x, i in zip(v, current)])
        np.testing.assert_allclose(back, F, rtol=1e-9)


def _random_map(draw, softening):
    n_side = draw(st.integers(2, 5))
    n_i = draw(st.integers(2, 5))
    pos = np.cumsum(draw(st.lists(st.floats(0.01, 0.5), min_size=n_side, max_size=n_side)))
    neg = np.cumsum(draw(st.lists(st.floats(0.01, 0.5), min_size=n_side, max_size=n_side)))
    vel = np.concatenate([-neg[::-1], [0.0], pos])
    cur = np.cumsum(draw(st.lists(st.floats(0.05, 0.8), min_size=n_i, max_size=n_i)))

    def slopes():
        return np.array(draw(st.lists(st.floats(50.0, 3000.0), min_size=2 * n_side,
                                      max_size=2 * n_side)))
    # Slopes per segment, each harder row's at least its softer neighbour's plus a margin:
    # |F| strictly increasing in hardness everywhere, the end slopes too.
    rows = [slopes()]
    for _ in range(n_i - 1):
        rows.append(rows[-1] + slopes() * 0.2 + 1.0)
    dv = np.diff(vel)
    forces = []
    for s in rows:
        f = np.concatenate([[0.0], np.cumsum(s * dv)])
        forces.append(f - f[n_side])
    forces = np.array(forces)
    if softening:
        forces = forces[::-1]
    v_ref = draw(st.floats(0.1, 1.0)) * min(neg[-1], pos[-1])
    return dm.DamperMap('random', vel, cur, forces, forces[n_i // 2], v_ref,
                        current_effect='softening' if softening else 'stiffening')


@settings(max_examples=60, deadline=None)
@given(data=st.data(), softening=st.booleans())
def test_random_maps_of_both_directions_invert(data, softening):
    mp = _random_map(data.draw, softening)
    rng = np.random.default_rng(data.draw(st.integers(0, 2 ** 32 - 1)))
    span = min(-mp.velocities[0], mp.velocities[-1])
    v = rng.uniform(mp.v_ref, 1.5 * span, 200) * rng.choice((-1.0, 1.0), 200)
    soft = np.array([_bilinear(mp, x, mp.softest_current) for x in v])
    hard = np.array([_bilinear(mp, x, mp.hardest_current) for x in v])
    F = soft + rng.uniform(0.0, 1.0, v.size) * (hard - soft)
    cur = mp.current_for(F / v, v)
    assert np.all((cur >= mp.current_min) & (cur <= mp.current_max))
    back = np.array([_bilinear(mp, x, i) for x, i in zip(v, cur)])
    np.testing.assert_allclose(back, F, rtol=1e-9, atol=1e-9 * np.max(np.abs(hard)))
    # Beyond the range: the hardest and the softest ends, whichever they are.
    assert np.all(mp.current_for(F / v * 0 + 1e7, v) == mp.hardest_current)
    assert np.all(mp.current_for(np.zeros(v.size), v) == mp.softest_current)
    # Everywhere, near 0 too: more demand, a harder (never softer) current.
    w = rng.uniform(-1.5 * span, 1.5 * span, 50)
    c = np.sort(rng.uniform(0.0, 5000.0, 40))
    grid = mp.current_for(c[:, None], w[None, :])
    step = np.diff(grid, axis=0) * (-1.0 if softening else 1.0)
    assert np.all(step >= 0)
    # The twin of the other direction gives the mirrored current (to rounding).
    twin = _softening_twin(mp) if not softening else dm.DamperMap(
        'stiff', mp.velocities, (mp.currents[0] + mp.currents[-1] - mp.currents)[::-1],
        mp.forces[::-1], mp.deenergized, mp.v_ref)
    top = mp.currents[0] + mp.currents[-1]
    np.testing.assert_allclose(twin.current_for(c[:, None], w[None, :]), top - grid,
                               rtol=0, atol=1e-12 * top)


def test_valve_command_on_a_softening_map():
    mp = _softening_twin(_load('quarter_car_cdc'))
    valve = dm.ValveCommand(mp, 0.6)
    v = np.array([0.3, -0.2, 0.01, np.nan])
    c = np.array([900.0, 1200.0, 700.0, 900.0])
    out = valve.currents(v, c, np.empty(4), failsafe=[2])
    assert out[2] == 0.6 and out[3] == mp.current_max
    for k in (0, 1):
        assert _bilinear(mp, v[k], out[k]) == pytest.approx(c[k] * v[k], rel=1e-9)


def test_current_effect_is_validated_and_named():
    msg = _bad(lambda d: d.update(current_effect='softening'))
    # Declared softening, data that stiffen: one line naming the file, the row, the velocity.
    assert '\n' not in msg
    assert msg.startswith('bad.yaml: forces row 1 (current 0.5 A): |force| at v = -1.5 m/s')
    assert 'not below 305.9 N of row 0 (0.3 A)' in msg and 'must fall' in msg
    assert 'current_effect: stiffening?' in msg
    assert "current_effect: expected one of ['stiffening', 'softening'], got 'hard'" in _bad(
        lambda d: d.update(current_effect='hard'))
    assert 'current_effect' in _bad(lambda d: d.update(current_effect=1))
    # A softening map's rows declared without the key: refused as stiffening, with the hint.
    msg = _bad(lambda d: d.update(forces=d['forces'][::-1]))
    assert 'must grow' in msg and 'current_effect: softening?' in msg

    # Declared softening, one row out of order: named, no hint.
    def dent(d):
        d.update(current_effect='softening', forces=d['forces'][::-1])
        d['forces'][3][14] = d['forces'][2][14] + 1.0
    msg = _bad(dent)
    assert 'forces row 3 (current 0.9 A): |force| at v = 0.524 m/s' in msg and '?' not in msg
    # Every shipped file loads unchanged, stiffening by default; an explicit key is the same.
    for name in SHIPPED:
        data = _raw(name)
        assert 'current_effect' not in data and _load(name).current_effect == 'stiffening'
        a = dm.map_from_dict(dict(data, current_effect='stiffening'))
        assert np.array_equal(a.forces, _load(name).forces)


def test_a_softening_file_loads_and_names_the_file(tmp_path):
    mp = _softening_twin(_load('quarter_car_cdc'))
    p = tmp_path / 'soft.yaml'
    p.write_text(yaml.safe_dump({'damper_map': dm.map_to_dict(mp)}))
    back = dm.load_map(p)
    assert back.current_effect == 'softening'
    assert np.array_equal(back.forces, mp.forces)
    assert np.array_equal(back.currents, mp.currents)
    doc = yaml.safe_load(p.read_text())
    doc['damper_map']['forces'][4][0] = doc['damper_map']['forces'][3][0] - 1.0
    p.write_text(yaml.safe_dump(doc))
    with pytest.raises(dm.DamperMapError, match=r'soft\.yaml: forces row 4 .* v = -1\.5 m/s'):
        dm.load_map(p)
    # dm.mirrored is the hand-built twin.
    twin = dm.mirrored(_load('quarter_car_cdc'))
    assert twin.current_effect == 'softening'
    assert np.array_equal(twin.forces, mp.forces)
    assert np.array_equal(twin.currents, mp.currents)
    assert dm.mirrored(twin).current_effect == 'stiffening'


def test_the_acting_damper_of_a_linear_map_without_a_valve_gives_the_command():
    # F = c v on a linear map, the inverse exact beyond v_ref: F / v is c itself.
    mp = dm.linear_map(500.0, 2000.0, velocities=(-2.0, 0.0, 2.0))
    act = dm.ActingDamper(mp, dm.ValveParams(), 3, 1e-3)
    rng = np.random.default_rng(4)
    out = np.empty(3)
    for _ in range(50):
        v = rng.uniform(0.06, 1.5, 3) * rng.choice((-1.0, 1.0), 3)
        c = rng.uniform(500.0, 2000.0, 3)
        np.testing.assert_allclose(act.coefficients(v, c, out), c, rtol=1e-9)


@pytest.mark.parametrize('with_map', [True, False])
def test_the_acting_damper_follows_the_valve_delay_and_lag(with_map):
    # A step from the softest to the hardest command: d samples of the old damper, then
    # the exact first-order lag, c_k = c_max - (c_max - c_min) exp(-(k - d + 1) dt / tau).
    dt, tau, d = 1e-3, 0.01, 2
    valve = dm.ValveParams(valve_time_constant=tau, command_delay=d)
    mp = dm.linear_map(500.0, 2000.0, velocities=(-2.0, 0.0, 2.0)) if with_map else None
    act = dm.ActingDamper(mp, valve, 1, dt, None if with_map else 500.0)
    out = np.empty(1)
    got = [act.coefficients(np.array([0.5]), np.array([2000.0]), out)[0] for _ in range(40)]
    k = np.arange(40)
    want = np.where(k < d, 500.0, 2000.0 - 1500.0 * np.exp(-(k - d + 1) * dt / tau))
    np.testing.assert_allclose(got, want, rtol=1e-9)


def test_an_acting_damper_without_a_map_needs_its_initial_coefficient():
    with pytest.raises(ValueError, match='initial'):
        dm.ActingDamper(None, dm.ValveParams(), 1, 1e-3)
