"""Identification against independent truth: the virtual dyno's known damper and valve.

Round trips through sim_plant.dyno (10 ms valve, 2 ms delay, 2 % force noise, polytropic
gas force, 20 N friction, a 1 ms hysteresis lag: loops about 8 % of the peak force wide at
v = 0, temperature drift) for the shipped maps, a softening valve and an MR damper; the
fit against an independent convex solver; gas force and friction against the model's
closed form; the coil's overshoot against its closed form.
"""

import math

import numpy as np
import pytest
from scipy import optimize
import yaml

from damper_control.core.damper_map import (DamperMap, load_map, map_from_dict, map_to_dict,
                                            measured_range, share_beyond)
from damper_control.core.control_params import build_valve
from damper_control.core.paths import config_path
from damper_control.ident import characteristic as ch
from damper_control.ident import damper_file
from damper_control.ident.dynofile import data_from_record
from damper_control.ident.identify import identify, Options
from sim_plant import dyno


def _campaign(name, kind='map', seed=1, **damper):
    mp = load_map(config_path('dampers', f'{name}.yaml'))
    d = dyno.DynoDamper(dyno.Characteristic(mp, kind), **damper)
    proto = dyno.Protocol(gas_current=0.0 if kind == 'mr' else 0.3)
    recs = dyno.run_campaign(d, proto, np.random.default_rng(seed))
    return d, recs


def _identify(recs, **opts):
    return identify([data_from_record(recs['characteristic'])],
                    data_from_record(recs['gas']), [data_from_record(recs['steps'])],
                    Options(**opts))


def _map_error(ident, truth):
    """RMS error (% of the RMS true force) per current over the tested range, both sides."""
    out = {}
    for cur in [0.0] + list(ident.currents):
        e, f = [], []
        for a, b in (ident.velocity_range['compression'], ident.velocity_range['rebound']):
            v = np.linspace(a, b, 400)
            true = truth.force(v, np.full(v.size, cur))
            e.append(ident.force(v, cur) - true)
            f.append(true)
        e, f = np.concatenate(e), np.concatenate(f)
        out[cur] = 100 * math.sqrt(np.mean(e ** 2) / np.mean(f ** 2))
    return out


@pytest.fixture(scope='module', params=['quarter_car_cdc', 'truck_cab_cdc'])
def shipped(request):
    d, recs = _campaign(request.param)
    return request.param, d, recs, _identify(recs)


def test_round_trip_map_within_2_percent_of_the_true_forces(shipped):
    _, d, _, ident = shipped
    err = _map_error(ident, d.characteristic)
    assert max(err.values()) < 2.0, err
    assert ident.sign == 1
    # The tested range is the ladder's (0.01 .. 2 m/s), both sides.
    assert ident.velocity_range['rebound'][0] == pytest.approx(0.01, rel=0.02)
    assert ident.velocity_range['rebound'][1] == pytest.approx(2.0, rel=0.02)
    assert ident.velocity_range['compression'][0] == pytest.approx(-2.0, rel=0.02)


def test_round_trip_valve_and_hysteresis(shipped):
    _, d, _, ident = shipped
    assert ident.valve['time_constant_s'] == pytest.approx(d.time_constant, rel=0.10)
    assert abs(ident.valve['delay_ms'] - 1e3 * d.delay) < 1.0
    assert ident.valve['command_delay_samples'] == 2
    assert ident.hysteresis['lag_s'] == pytest.approx(d.lag, rel=0.2)
    # A first-order lag tau of F(v(t)): width at v = 0 about 2 tau F'(0) A w^2.
    assert 3 < ident.hysteresis['width_percent'] < 20


def test_gas_force_and_friction_against_the_model(shipped):
    _, d, _, ident = shipped
    x = np.linspace(-0.03, 0.03, 7)
    assert np.max(np.abs(ident.gas.gas(x) - d.gas(x))) < 0.5  # N, of ~150 N
    assert ident.gas.friction == pytest.approx(d.friction, abs=0.5)


def test_written_file_is_a_valid_measured_map(shipped, tmp_path):
    name, d, recs, ident = shipped
    files = []
    for role, rec in recs.items():
        p = tmp_path / f'{role}.csv'
        p.write_text('x')  # the hash is of the bytes given, whatever they are
        files.append((role, str(p)))
    out = tmp_path / f'{name}_id.yaml'
    damper_file.write_map(ident, files, out)
    mp = load_map(out)
    assert np.array_equal(mp.currents, d.characteristic.currents)
    # The run-time check of the tested range reads it back from the file.
    lo, hi = measured_range(out)
    assert (lo, hi) == pytest.approx((ident.velocity_range['compression'][0],
                                      ident.velocity_range['rebound'][1]), abs=1e-3)
    assert share_beyond(np.array([[lo - 0.1, 0.0], [hi - 0.1, hi + 0.1]]), (lo, hi)) == 0.5
    assert measured_range(config_path('dampers', f'{name}.yaml')) is None  # not measured
    # The controller's valve takes it (damper_map parameter), and its inverse exists:
    # inside the achievable range the current found gives exactly the demanded force.
    valve = build_valve({'damper_map': str(out), 'failsafe_current': 1.1})
    v = np.array([-0.8, -0.2, -0.06, 0.06, 0.3, 1.0])
    lo, hi = mp.coefficient_range(v)
    c = lo + 0.37 * (hi - lo)
    cur = valve.currents(v, c, np.empty(v.size))
    assert np.allclose(mp.force(v, cur), c * v, rtol=1e-9)
    text = out.read_text()
    assert 'measured: true' in text and 'quality: good' in text
    assert damper_file.file_hash(files[0][1]) in text
    # Beyond the tested range the map goes on with its last slope (not clamped).
    v_hi = ident.velocity_range['rebound'][1]
    f1, f2 = mp.force([v_hi, 2 * v_hi], mp.current_max)
    assert f2 > 1.5 * f1


@pytest.mark.parametrize('kind', ['softening', 'mr'])
def test_softening_valve_and_mr_damper_identified_as_well(kind):
    d, recs = _campaign('quarter_car_cdc', kind)
    # An MR damper's yield at 0 A (remanence) looks like friction: declared from a seal test.
    ident = _identify(recs, friction=d.friction if kind == 'mr' else None)
    err = _map_error(ident, d.characteristic)
    assert max(err.values()) < 2.0, err
    assert ident.sign == (-1 if kind == 'softening' else 1)
    assert ident.valve['time_constant_s'] == pytest.approx(d.time_constant, rel=0.10)
    assert abs(ident.valve['delay_ms'] - 1e3 * d.delay) < 1.0
    # The direction goes into the file, and the file is the identified damper.
    text = damper_file.map_text(ident, [])
    effect = 'softening' if kind == 'softening' else 'stiffening'
    assert f'current_effect: {effect}' in text
    mp = map_from_dict(yaml.safe_load(text)['damper_map'], 'written')
    assert mp.current_effect == ident.current_effect == effect
    v = np.linspace(-1.5, 1.5, 301)
    for cur in (0.0, 0.3, 0.8, 1.6):
        np.testing.assert_allclose(mp.force(v, cur), ident.force(v, cur), rtol=2e-3, atol=0.02)


def test_coil_overshoot_from_the_measured_current():
    d, recs = _campaign('quarter_car_cdc', coil_frequency=60.0, coil_damping=0.5)
    ident = _identify(recs)
    coil = ident.valve['coil']
    expected = 100 * math.exp(-math.pi * 0.5 / math.sqrt(1 - 0.25))  # 16.3 %
    assert coil['overshoot_percent'] == pytest.approx(expected, abs=2.0)
    assert coil['natural_frequency_hz'] == pytest.approx(60.0, rel=0.05)
    assert abs(coil['delay_ms'] - 1e3 * d.delay) < 0.5
    # The hydraulic part apart: the 10 ms lag after the coil, no delay of its own.
    assert coil['hydraulic_time_constant_s'] == pytest.approx(d.time_constant, rel=0.10)
    assert coil['hydraulic_delay_ms'] < 0.5


def test_zero_phase_velocity_does_not_shift_a_loop():
    t = np.arange(0, 4, 1e-3)
    w = 2 * math.pi * 3.0
    x = 0.02 * np.sin(w * t)
    v = ch.velocity(t, x, 40.0)
    true = 0.02 * w * np.cos(w * t)
    core = slice(500, -500)
    # A causal filter would delay the peaks; zero phase keeps them (error < 0.1 %).
    assert np.max(np.abs(v[core] - true[core])) < 1e-3 * 0.02 * w


def _random_rows(rng, n_rows, knots):
    """Noisy points of a random map that is monotone in v and I (the fit's structure)."""
    base = np.cumsum(rng.uniform(20, 2000, knots.size) * np.diff(np.r_[0, knots]))
    rows = []
    gap = np.zeros(knots.size)
    for _ in range(n_rows):
        v = np.sort(rng.uniform(knots[0], knots[-1], 12))
        f = np.interp(v, np.r_[0, knots], np.r_[0, base + gap])
        rows.append((v, f * (1 + 0.03 * rng.standard_normal(v.size))))
        gap = gap + np.cumsum(rng.uniform(0, 300, knots.size) * np.diff(np.r_[0, knots]))
    return rows


@pytest.mark.parametrize('seed', range(6))
def test_fit_is_monotone_and_is_the_convex_optimum(seed):
    """The increments' lsq_linear fit against the same problem on the forces, SLSQP."""
    rng = np.random.default_rng(seed)
    knots = np.array([0.01, 0.03, 0.1, 0.3, 1.0])
    rows = _random_rows(rng, 3, knots)
    fit = ch.fit_rows(knots, rows)
    F = fit.magnitude
    assert np.all(np.diff(np.c_[np.zeros(3), F], axis=1) > 0)
    assert np.all(np.diff(F, axis=0) > 0)
    # A valid map, both sides.
    vel = np.r_[-knots[::-1], 0, knots]
    DamperMap('r', vel, np.array([0.3, 0.9, 1.5]), np.hstack([-F[:, ::-1], np.zeros((3, 1)), F]),
              np.r_[-F[0, ::-1], 0, F[0]], 0.01)
    # The same objective written on F directly, with the bounds as linear constraints on F.
    J, K = F.shape
    M = ch.cumulative_operator(J, K)
    Minv = np.linalg.inv(M)
    lb = ch.increment_bounds(knots, J, 10.0, 0.05).ravel()
    scale = max(float(np.max(r[1])) for r in rows)
    A_rows, b_rows = [], []
    for j, (v, f) in enumerate(rows):
        P = np.zeros((v.size, J * K))
        P[:, j * K:(j + 1) * K] = ch.interpolation_matrix(knots, v)
        w = 1 / (np.abs(f) + 0.02 * scale)
        A_rows.append(w[:, None] * P)
        b_rows.append(w * f)
    A = np.vstack(A_rows + [ch.slope_penalty(knots, J) * (3e-3 / scale)])
    b = np.concatenate(b_rows + [np.zeros(A.shape[0] - sum(len(x) for x in b_rows))])
    res = optimize.minimize(
        lambda z: 0.5 * np.sum((A @ z - b) ** 2), F.ravel() * 1.05,
        jac=lambda z: A.T @ (A @ z - b), method='SLSQP',
        constraints=[{'type': 'ineq', 'fun': lambda z: Minv @ z - lb, 'jac': lambda z: Minv}],
        options={'maxiter': 500, 'ftol': 1e-14})
    cost_ref = 0.5 * np.sum((A @ res.x - b) ** 2)
    cost = 0.5 * np.sum((A @ F.ravel() - b) ** 2)
    assert cost <= cost_ref * (1 + 1e-6) + 1e-12
    # The optimum's forces at the data (not always its knots: flat directions) agree.
    n = sum(len(x) for x in b_rows)
    assert np.max(np.abs(A[:n] @ (res.x - F.ravel()) / A[:n].sum(axis=1))) < 1e-3 * scale


def test_a_poor_fit_is_written_with_a_warning_and_says_so(shipped):
    _, _, recs, _ = shipped
    ident = _identify(recs, poor_fit_percent=0.2)  # below the 2 % noise's scatter
    assert ident.poor and any('poor fit' in w for w in ident.warnings)
    text = damper_file.map_text(ident, [])
    assert 'quality: poor' in text and 'WARNING: a poor fit' in text
    assert 'rms_percent' in text


def test_steps_up_and_down_differ_and_are_told_apart():
    d, recs = _campaign('quarter_car_cdc', time_constant=0.008, time_constant_down=0.016)
    ident = _identify(recs)
    v = ident.valve
    assert v['time_constant_up_s'] == pytest.approx(0.008, rel=0.10)
    assert v['time_constant_down_s'] == pytest.approx(0.016, rel=0.10)
    # Each kind of step at both stroke directions (the protocol's up, down, hold pattern).
    for sgn in (1, -1):
        assert {np.sign(s.velocity) for s in ident.steps if s.direction == sgn} == {1, -1}


def _random_digressive_map(rng):
    """Return a random digressive valve (the shipped maps' formula, random constants)."""
    vel = np.array([-1.5, -1.0, -0.5, -0.3, -0.15, -0.08, -0.04, -0.02, 0.0, 0.02, 0.04, 0.08,
                    0.15, 0.3, 0.5, 1.0, 1.5])
    cur = np.array([0.3, 0.7, 1.1, 1.6])
    r, p = rng.uniform(0.2, 0.6), rng.uniform(1.0, 2.0)
    v_k = np.where(vel > 0, rng.uniform(0.08, 0.3), rng.uniform(0.05, 0.25))
    c_lo, c_hi = rng.uniform(300, 800), rng.uniform(1500, 3500)

    def row(c0):
        return c0 * ((1 - r) * v_k * np.tanh(vel / v_k) + r * vel)
    u = (cur - cur[0]) / (cur[-1] - cur[0])
    forces = np.array([row(c_lo + (c_hi - c_lo) * x ** p) for x in u])
    return DamperMap('random', vel, cur, forces, row(rng.uniform(c_lo, c_hi)), 0.04)


@pytest.mark.parametrize('seed', [11, 12, 13])
def test_round_trip_of_random_maps(seed):
    rng = np.random.default_rng(seed)
    mp = _random_digressive_map(rng)
    d = dyno.DynoDamper(dyno.Characteristic(mp), time_constant=rng.uniform(0.005, 0.02),
                        delay=rng.uniform(0.001, 0.004))
    proto = dyno.Protocol(currents=(0.0, 0.3, 0.7, 1.1, 1.6), cycles=3,
                          peak_velocities=(0.01, 0.02, 0.035, 0.05, 0.075, 0.1, 0.15, 0.2,
                                           0.3, 0.5, 0.8, 1.2))
    recs = dyno.run_campaign(d, proto, rng)
    ident = _identify(recs)
    err = _map_error(ident, d.characteristic)
    assert max(err.values()) < 2.0, err
    assert ident.valve['time_constant_s'] == pytest.approx(d.time_constant, rel=0.10)
    assert abs(ident.valve['delay_ms'] - 1e3 * d.delay) < 1.0


def test_temperature_correction_to_a_reference():
    # A campaign that heats the oil by ~8 K at -0.5 %/K: uncorrected, the map is the mean
    # temperature's; corrected with the known coefficient, the reference temperature's.
    d, recs = _campaign('quarter_car_cdc', heating=0.02, temperature_coefficient=-0.005)
    plain = _identify(recs)
    fixed = _identify(recs, temperature_coefficient=-0.005, reference_temperature=40.0)
    assert any('condition the damper' in w for w in plain.warnings)
    assert fixed.temperature['corrected_to_degC'] == 40.0
    err_plain = max(_map_error(plain, d.characteristic).values())
    err_fixed = max(_map_error(fixed, d.characteristic).values())
    assert err_fixed < 2.0 < err_plain


def _comfort(model, plant_config, seed, duration=20.0):
    """Return the shipped D curve's comfort (the optimizer's figure) on a configuration."""
    from damper_control.core import metrics
    from damper_control.optim.objective import DISCARD_S_BY_MODEL, has_rotation
    from sim_plant.road import build_road
    from sim_plant.scenario import load_scenario_plant, reference_for, Scenario, strategy_law
    from sim_plant.hardware import simulate_batch_hw
    plant, scn = load_scenario_plant(Scenario(
        model=model, strategy='curve', curve=str(config_path('curves', f'{model}_D.yaml')),
        duration=duration, seed=seed, plant_config=str(plant_config)))
    law, params, _ = strategy_law(scn, plant)
    res = simulate_batch_hw(plant, scn.dt, build_road(scn, plant), law, params[None],
                            seed=seed, c_ref=reference_for(plant, law, params))[0]
    drop = DISCARD_S_BY_MODEL[model]
    if has_rotation(plant):  # the truck: the cabin's overall VTV
        b = res.body_accel[0]
        return metrics.body_vtv(b[:, 0], b[:, 1], b[:, 2], 1.0 / scn.dt, drop)[0]
    return metrics.weighted_rms(res.sprung_accel[0], 1.0 / scn.dt, 'Wk', drop)


def test_the_shipped_curve_rides_the_identified_damper_as_the_true_one(shipped, tmp_path):
    """The whole loop: identified map and valve into --plant-config, comfort within 0.3 %."""
    name, _, _, ident = shipped
    model = 'quarter_car' if name.startswith('quarter_car') else 'truck'
    out = tmp_path / 'id.yaml'
    damper_file.write_map(ident, [], out)
    plant = tmp_path / 'id_vehicle.yaml'
    plant.write_text(damper_file.plant_text(ident, out, f'{model}_vehicle.yaml'))
    true_cfg = config_path(f'{model}_vehicle.yaml')
    for seed in (301, 302):
        a = _comfort(model, true_cfg, seed)
        b = _comfort(model, plant, seed)
        assert abs(b / a - 1) < 0.003, (seed, a, b)


def _vehicle_with_map(tmp_path, name, mp):
    """Write mp and the quarter car's vehicle configuration with it: ``-> config path``."""
    path = tmp_path / f'{name}.yaml'
    path.write_text(yaml.safe_dump({'damper_map': map_to_dict(mp)}))
    with open(config_path('quarter_car_vehicle.yaml'), encoding='utf-8') as fh:
        vehicle = yaml.safe_load(fh)
    vehicle['plant_node']['ros__parameters']['damper']['map'] = str(path)
    cfg = tmp_path / f'{name}_vehicle.yaml'
    cfg.write_text(yaml.safe_dump(vehicle))
    return cfg


def test_the_whole_loop_on_an_identified_softening_damper(tmp_path, capsys):
    """Softening valve: dyno, identify, file, run_scenario, the node's inverse, comfort."""
    import json
    from damper_control.bag import read_series
    from damper_control.cli import run_scenario
    d, recs = _campaign('quarter_car_cdc', 'softening')
    ident = _identify(recs)
    out = tmp_path / 'soft_id.yaml'
    damper_file.write_map(ident, [], out)
    plant = tmp_path / 'soft_id_vehicle.yaml'
    plant.write_text(damper_file.plant_text(ident, out, 'quarter_car_vehicle.yaml'))
    mp = load_map(out)
    assert mp.softening and mp.softest_current == mp.current_max
    # run_scenario on the generated configuration: the valve currents in range, softening
    # (the hard end, I_min, taken when the curve asks for much damping).
    code = run_scenario.main(['--plant-config', str(plant), '--strategy', 'curve',
                              '--transport', 'inproc', '--duration', '2', '--out',
                              str(tmp_path / 'bag'), '--json'])
    assert code == 0
    metrics = json.loads(capsys.readouterr().out)['metrics']
    series = read_series(tmp_path / 'bag')
    cur = series['current']
    assert np.all((cur >= mp.current_min) & (cur <= mp.current_max)) and np.ptp(cur) > 0.5
    assert metrics['current_mean']['qc'] == pytest.approx(cur.mean(), rel=1e-12)
    # The controller's inverse (damper_map parameter): the commanded force, exactly, on the
    # table evaluated independently (np.interp along v, then along I).
    valve = build_valve({'damper_map': str(out), 'failsafe_current': 0.6})
    v = np.array([-0.8, -0.2, -0.06, 0.06, 0.3, 1.0])
    soft, hard = mp.coefficient_range(v)
    assert np.all(hard > soft)
    c = soft + 0.37 * (hard - soft)
    got = valve.currents(v, c, np.empty(v.size), failsafe=[5])
    assert got[5] == 0.6
    for vi, ci, ii in zip(v[:5], c[:5], got[:5]):
        col = [np.interp(vi, mp.velocities, row) for row in mp.forces]
        assert np.interp(ii, mp.currents, col) == pytest.approx(ci * vi, rel=1e-9)
    # The shipped curve on the identified damper against the true one, paired on fresh
    # roads and sensors: within 0.3 %, as for the stiffening valves.
    true_cfg = _vehicle_with_map(tmp_path, 'soft_true', d.characteristic.as_map())
    for seed in (301, 302, 303):
        a = _comfort('quarter_car', true_cfg, seed)
        b = _comfort('quarter_car', plant, seed)
        assert abs(b / a - 1) < 0.003, (seed, a, b)
