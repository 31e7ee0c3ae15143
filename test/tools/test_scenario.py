"""sim_plant.scenario, tools.inproc: one run described once, against Lyapunov, laws, seeds.

Truth, independent of the scenario code: the stationary covariance of the quarter car driven
by the ISO 8608 road filter of eq. 4 (scipy's Lyapunov solver), with a 4-sigma bound from
the same covariance (the variance of a time average of y^2 for a Gaussian process); the
control laws as the paper defines them (skyhook eq. 10, groundhook) evaluated on the
simulated states; the shipped curve and controller files read with yaml and interpolated
with numpy; and bit-for-bit equality for equal seeds.
"""

import dataclasses
import math

import numpy as np
import pytest
from scipy.linalg import solve_continuous_lyapunov
import yaml

from damper_control.core import laws
from damper_control.core.paths import config_path
from damper_control.tools.inproc import run_inproc
from sim_plant import scenario as sc
from sim_plant.road import build_road
from sim_plant.road import gq
from sim_plant.scenario import (load_scenario_plant, reference_for, Scenario, ScenarioError,
                                sensor_noise, strategy_law)


def _yaml(*parts, node='plant_node'):
    with open(config_path(*parts), encoding='utf-8') as fh:
        return yaml.safe_load(fh)[node]['ros__parameters']


QC = _yaml('quarter_car.yaml')
C_MIN, C_MAX = QC['quarter_car']['c_min'], QC['quarter_car']['c_max']
CURVE = _yaml('curves', 'quarter_car_D.yaml', node='controller_node')


# ------------------------------------------------------------------ stationary truth

def _stationary(plant, c, speed, grade):
    """Covariance of [x, z_r] and the augmented A for constant damping c (road eq. 4)."""
    n0, n00 = QC['road']['n0'], QC['road']['n00']
    n = plant.n_states
    big = np.zeros((n + 1, n + 1))
    big[:n, :n] = plant.closed_loop_A(c)
    big[:n, n] = plant.B_road[:, 0]
    big[n, n] = -2 * math.pi * n00 * speed
    g = np.zeros((n + 1, 1))
    g[n, 0] = 2 * math.pi * n0 * math.sqrt(gq(grade) * speed)
    # W has a one-sided PSD of 1: a two-sided intensity of 1/2.
    return big, solve_continuous_lyapunov(big, -0.5 * g @ g.T)


def _rms_and_sigma(big, cov, row, seconds):
    """Stationary RMS of y = row . [x, z_r] and the standard deviation of its estimate.

    For a Gaussian y, var(mean of y^2 over T) ~ (4 / T) int_0^inf R(tau)^2 dtau with
    R(tau) = row e^{A tau} cov row^T; that integral is s^T Q s, s = cov row,
    A^T Q + Q A = -row row^T.
    """
    var = row @ cov @ row
    s = cov @ row
    q = solve_continuous_lyapunov(big.T, -np.outer(row, row))
    sd_var = math.sqrt(4.0 / seconds * (s @ q @ s))
    return math.sqrt(var), 0.5 * sd_var / math.sqrt(var)


def test_a_passive_run_has_the_lyapunov_stationary_rms():
    scn = Scenario(strategy='passive', passive_c=1000.0, duration=600.0, seed=3)
    run = run_inproc(scn)
    plant, res = run.plant, run.result
    big, cov = _stationary(plant, 1000.0, scn.speed, scn.road_grade)
    skip = int(5.0 / run.scenario.dt)  # the start from static equilibrium decays in ~1 s
    seconds = scn.duration - 5.0
    outputs = {
        'sprung acceleration': (big[1], res.sprung_accel[0]),  # no direct road term
        'deflection': (np.r_[plant.C_defl[0], 0.0], res.deflection[0, :, 0]),
        'tyre load': (np.r_[plant.C_tyre[0], plant.D_tyre[0]], res.tyre_load[0, :, 0]),
    }
    for name, (row, series) in outputs.items():
        want, sigma = _rms_and_sigma(big, cov, row, seconds)
        got = math.sqrt(np.mean(series[skip:] ** 2))
        assert abs(got - want) <= 4 * sigma, (name, got, want, sigma)
        assert sigma / want < 0.03  # the bound is tight enough to mean something
    # The command of a passive run is the constant itself, every sample.
    np.testing.assert_array_equal(res.command, 1000.0)


# ------------------------------------------------------------------ strategies

@pytest.mark.parametrize('passive_c', [5000.0, 0.0])
def test_a_passive_c_outside_the_damper_is_refused_not_clamped(passive_c):
    with pytest.raises(ScenarioError, match='outside the damper of quarter_car'):
        load_scenario_plant(Scenario(strategy='passive', passive_c=passive_c))


@pytest.mark.parametrize('strategy, passive_c, want', [
    ('passive', 1000.0, 1000.0), ('passive', C_MAX, C_MAX), ('passive', C_MIN, C_MIN),
    ('passive_min', None, C_MIN), ('passive_max', None, C_MAX)])
def test_passive_strategies_take_the_damper_of_the_config(strategy, passive_c, want):
    scn = Scenario(strategy=strategy, passive_c=passive_c)
    plant, scn = load_scenario_plant(scn)
    law, params, desc = strategy_law(scn, plant)
    assert law == laws.PASSIVE
    assert params.tolist() == [want]
    assert desc == {'mode': 'passive', 'passive_c': want}


def test_the_default_curve_is_the_shipped_class_d_curve():
    plant, scn = load_scenario_plant(Scenario())
    law, params, desc = strategy_law(scn, plant)
    assert desc['mode'] == 'curve' and desc['curve_file'].endswith('quarter_car_D.yaml')
    vel, coef = CURVE['curve']['velocities'], CURVE['curve']['coefficients']
    v = np.linspace(-0.6, 0.6, 241)
    got = laws.evaluate(law, params, v, c_min=plant.c_min, c_max=plant.c_max)
    np.testing.assert_allclose(got, np.interp(v, vel, coef), rtol=0, atol=1e-9)


def test_a_curve_beyond_the_damper_of_the_model_is_refused(tmp_path):
    doc = {'controller_node': {'ros__parameters': dict(
        CURVE, c_max=2500.0, curve=dict(CURVE['curve'], coefficients=[2500.0] * 8))}}
    path = tmp_path / 'hard.yaml'
    path.write_text(yaml.safe_dump(doc), encoding='utf-8')
    plant, scn = load_scenario_plant(Scenario(curve=str(path)))
    with pytest.raises(ValueError, match=r'exceed the damper of quarter_car \[500.0, 2000.0\]'):
        strategy_law(scn, plant)


def test_sh_add_takes_its_frequency_selector_from_the_controller_config():
    alpha = _yaml('controller.yaml', node='controller_node')['sh_add_alpha']
    plant, scn = load_scenario_plant(Scenario(strategy='sh_add'))
    law, params, desc = strategy_law(scn, plant)
    assert law == laws.SH_ADD and params.tolist() == [alpha]
    assert desc == {'mode': 'sh_add', 'sh_add_alpha': alpha}


def _measured(run):
    p, x = run.plant, run.result.x[0]
    return x @ p.C_vd[0], x @ p.C_zs_vel[0], x @ p.C_zu_vel[0]


def test_a_skyhook_run_commands_what_eq_10_says_of_its_own_states():
    run = run_inproc(Scenario(strategy='skyhook', duration=5.0, seed=2))
    v_d, zs_dot, _ = _measured(run)
    want = np.where(v_d * zs_dot > 0, C_MAX, C_MIN)
    np.testing.assert_array_equal(run.result.command[0, :, 0], want)
    assert 0.2 < np.mean(want == C_MAX) < 0.8  # both branches taken


def test_a_groundhook_run_commands_c_max_when_the_wheel_moves_against_the_damper():
    run = run_inproc(Scenario(strategy='groundhook', duration=5.0, seed=2))
    v_d, _, zu_dot = _measured(run)
    want = np.where(v_d * zu_dot < 0, C_MAX, C_MIN)
    np.testing.assert_array_equal(run.result.command[0, :, 0], want)


def test_a_curve_run_with_sensor_noise_commands_the_curve_at_the_noisy_velocity():
    scn = Scenario(duration=2.0, seed=5,
                   plant_overrides=(('quarter_car.velocity_noise_std', 0.02),))
    run = run_inproc(scn)
    v_d, _, _ = _measured(run)
    vel, coef = CURVE['curve']['velocities'], CURVE['curve']['coefficients']
    want = np.clip(np.interp(v_d + run.v_noise[:, 0], vel, coef), C_MIN, C_MAX)
    np.testing.assert_allclose(run.result.command[0, :, 0], want, rtol=0, atol=1e-9)
    clean = np.clip(np.interp(v_d, vel, coef), C_MIN, C_MAX)
    assert np.any(np.abs(clean - want) > 1.0)  # the noise did reach the law


# ------------------------------------------------------------------ reference and plant

def test_the_reference_damping_is_the_passive_value_else_mid_range():
    plant, _ = load_scenario_plant(Scenario(model='truck', strategy='skyhook'))
    np.testing.assert_array_equal(reference_for(plant, laws.PASSIVE, np.array([777.0])),
                                  np.full((1, 4), 777.0))
    truck = _yaml('truck.yaml')['truck']
    ref = reference_for(plant, laws.SKYHOOK, np.zeros(1))
    np.testing.assert_array_equal(ref, np.full((1, 4), 0.5 * (truck['c_min'] + truck['c_max'])))


def test_the_plant_of_a_scenario_fills_dt_from_the_config_and_applies_overrides():
    given = Scenario(plant_overrides=(('quarter_car.sprung_mass', 350.0),))
    plant, scn = load_scenario_plant(given)
    assert given.dt is None and scn.dt == QC['dt']  # a filled copy, the input unchanged
    assert scn == dataclasses.replace(given, dt=QC['dt'])
    ks = QC['quarter_car']['spring_stiffness']
    assert plant.A[1, 0] == pytest.approx(-ks / 350.0)
    _, scn = load_scenario_plant(Scenario(dt=0.0005))
    assert scn.dt == 0.0005


def test_the_default_curve_path_names_the_model_and_grade():
    assert sc.default_curve_path('truck', 'b').name == 'truck_B.yaml'
    with pytest.raises(FileNotFoundError, match='quarter_car_Z.yaml'):
        sc.default_curve_path('quarter_car', 'Z')


# ------------------------------------------------------------------ road, noise, seeds

def test_the_road_has_one_row_per_step_and_starts_stationary():
    plant, scn = load_scenario_plant(Scenario(duration=2.5))
    z = build_road(scn, plant)
    assert z.shape == (2501, 1)
    assert np.all(np.isfinite(z))


def test_the_sweep_road_starts_flat_and_stays_within_its_amplitude():
    plant, scn = load_scenario_plant(Scenario(road='sweep', duration=20.0,
                                              sweep_amplitude=0.02))
    z = build_road(scn, plant)[:, 0]
    assert abs(z[0]) < 1e-12
    assert np.max(np.abs(z)) <= 0.02 + 1e-12
    assert np.max(np.abs(z)) > 0.0199


def test_same_seed_same_run_bit_for_bit_and_another_seed_differs():
    a = run_inproc(Scenario(duration=3.0, seed=7))
    b = run_inproc(Scenario(duration=3.0, seed=7))
    c = run_inproc(Scenario(duration=3.0, seed=8))
    for name in ('x', 'xdot', 'command', 'applied', 'road'):
        assert np.array_equal(getattr(a.result, name), getattr(b.result, name)), name
    assert not np.array_equal(a.result.road, c.result.road)
    assert not np.array_equal(a.result.command, c.result.command)


def test_sensor_noise_has_its_standard_deviation_and_leaves_the_road_alone():
    over = (('quarter_car.velocity_noise_std', 0.01), ('quarter_car.position_noise_std', 0.002))
    plant, scn = load_scenario_plant(Scenario(duration=20.0, seed=4, plant_overrides=over))
    n = 20000
    v, p = sensor_noise(scn, plant, n)
    assert v.shape == p.shape == (n, 1)
    # Sample standard deviations within 4 of their own standard errors (1 / sqrt(2 n)).
    for arr, std in ((v, 0.01), (p, 0.002)):
        assert abs(arr.std() / std - 1) <= 4 / math.sqrt(2 * n)
        assert abs(arr.mean()) <= 4 * std / math.sqrt(n)
    assert abs(np.corrcoef(v[:, 0], p[:, 0])[0, 1]) <= 4 / math.sqrt(n)
    v2, p2 = sensor_noise(scn, plant, n)
    assert np.array_equal(v, v2) and np.array_equal(p, p2)
    # The noise has a generator of its own: the road is the one of the noiseless scenario,
    # and the noise is uncorrelated with the road's own innovations.
    plant0, scn0 = load_scenario_plant(Scenario(duration=20.0, seed=4))
    z = build_road(scn, plant)
    assert np.array_equal(z, build_road(scn0, plant0))
    assert abs(np.corrcoef(v[:, 0], np.diff(z[:, 0])[:n])[0, 1]) <= 4 / math.sqrt(n)
    v0, p0 = sensor_noise(scn0, plant0, n)
    assert not v0.any() and not p0.any()


def test_run_inproc_returns_the_filled_scenario_and_what_the_law_saw():
    run = run_inproc(Scenario(strategy='passive_max', duration=1.0))
    assert run.scenario.dt == QC['dt'] and run.law == laws.PASSIVE
    assert run.result.x.shape == (1, 1000, 4)
    assert run.v_noise.shape == run.p_noise.shape == (1000, 1)
    np.testing.assert_array_equal(run.result.applied, C_MAX)


@pytest.mark.parametrize('scn, words', [
    (dict(model='truck'), "not 'truck'; clipped_lq is built for the quarter car only"),
    (dict(dt=0.0005), 'dt = 0.001 s (1000 Hz), the samples come every 0.0005 s'),
    (dict(plant_overrides=(('quarter_car.sprung_mass', 480.0),)), 'sprung_mass = 400'),
])
def test_clipped_lq_is_refused_where_its_file_is_not_the_plants(scn, words):
    plant, filled = load_scenario_plant(Scenario(strategy='clipped_lq', duration=1.0, **scn))
    with pytest.raises(ScenarioError, match='strategy') as exc:
        strategy_law(filled, plant)
    assert words in str(exc.value)


def test_a_clipped_lq_run_is_sample_by_sample_and_the_batched_kernel_refuses_it():
    from damper_control.tools.inproc import prepare_inproc
    scn = Scenario(strategy='clipped_lq', duration=0.5, seed=3)
    run = run_inproc(scn)
    assert run.description['mode'] == 'clipped_lq'
    assert run.description['lq_file'].endswith('quarter_car_clipped_lq_D.yaml')
    assert np.all((run.result.command >= 500.0) & (run.result.command <= 2000.0))
    with pytest.raises(ValueError, match='sample by sample'):
        next(prepare_inproc(scn).parts())


def test_a_clipped_lq_run_takes_its_own_lq_file_and_the_node_gets_it(tmp_path):
    from damper_control.ros.transport import node_parameters
    doc = yaml.safe_load(config_path('limit', 'quarter_car_clipped_lq_D.yaml').read_text())
    doc['gain'] = [0.5 * g for g in doc['gain']]   # another law of the same model and rate
    path = tmp_path / 'lq_half.yaml'
    path.write_text(yaml.safe_dump(doc))
    scn = Scenario(strategy='clipped_lq', duration=0.2, lq_file=str(path))
    plant, filled = load_scenario_plant(scn)
    assert strategy_law(filled, plant)[2]['lq_file'] == str(path)
    ctrl = node_parameters(filled, plant, 'lockstep', tmp_path / 'bag')[1]
    assert ctrl['mode'] == 'clipped_lq' and ctrl['lq_file'] == str(path)
    assert run_inproc(scn).description['lq_id'] != run_inproc(
        dataclasses.replace(scn, lq_file=None)).description['lq_id']
    with pytest.raises(ScenarioError, match='only used with strategy clipped_lq'):
        Scenario(strategy='sh_add', lq_file=str(path))


def test_a_clipped_lq_run_without_its_accelerometer_takes_the_guards_fallback():
    # body@0.5+0.5: no body_motion for 0.5 s. Every sample is still answered, one sample
    # late, with the held body data (guard's body_stale), never failsafe; the run is the
    # clean one's until the fault and stays close to it (the filter's estimate holds).
    from damper_control.tools.faulted import run_faulted
    clean = run_inproc(Scenario(strategy='clipped_lq', duration=2.0, seed=4))
    lost = run_faulted(Scenario(strategy='clipped_lq', duration=2.0, seed=4,
                                faults=('body@0.5+0.5',)))
    c0, c1 = clean.result.command[0, :, 0], lost.result.command[0, :, 0]
    assert np.array_equal(c0[:500], c1[:500]) and not np.array_equal(c0, c1)
    assert np.all((c1 >= 500.0) & (c1 <= 2000.0))
    assert int(np.sum(~lost.measured['body_sent'])) == 500
    sent = lost.measured['body_sent']
    assert sent[:500].all() and not sent[500:1000].any()
    from damper_control.bag.cdr import decode_diagnostic_array
    stages = {dict(st.values).get('stage') for _, data in lost.measured['diagnostics']
              for st in decode_diagnostic_array(data)[1]}
    assert stages == {None, 'ok'}  # the node's own status has no stage; the damper's: ok
    tr0, tr1 = (float(np.sqrt(np.mean((r.result.x[0, 500:, 0] - r.result.x[0, 500:, 2]) ** 2)))
                for r in (clean, lost))
    assert tr1 == pytest.approx(tr0, rel=0.3)


def test_clipped_lq_over_can_is_refused_not_run_stateless(tmp_path, capsys):
    # The CAN loops call the stateless laws.commands: clipped_lq would be c_min throughout.
    from damper_control.cli import run_scenario
    assert run_scenario.main(['--strategy', 'clipped_lq', '--transport', 'can',
                              '--plant-config', str(config_path('quarter_car_vehicle.yaml')),
                              '--duration', '1', '--out', str(tmp_path / 'c')]) == 2
    assert 'clipped_lq runs in controller_node' in capsys.readouterr().err
    assert not (tmp_path / 'c').exists()
