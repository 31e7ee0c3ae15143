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
