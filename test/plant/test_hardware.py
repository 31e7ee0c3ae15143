"""The plant with the real damper and sensors (vehicle configurations) against the ideal one."""

from dataclasses import replace

import numpy as np
import pytest
import yaml

from damper_control.core import damper_map as dm, laws
from damper_control.core.paths import config_path
from damper_control.tools.inproc import run_inproc
from sim_plant.hardware import HardwareStepper, make_stepper
from sim_plant.models import Hardware, load_plant
from sim_plant.scenario import Scenario
from sim_plant.simulate import PlantStepper

VEHICLES = {'quarter_car': 'quarter_car_vehicle.yaml', 'truck': 'truck_vehicle.yaml'}


def _linear_map_file(tmp_path, c_min, c_max):
    mp = dm.linear_map(c_min, c_max, currents=(0.3, 1.6), velocities=(-2.0, 0.0, 2.0))
    doc = {'damper_map': {
        'name': 'linear', 'units': {'velocity': 'm/s', 'current': 'A', 'force': 'N'},
        'velocities': mp.velocities.tolist(), 'currents': mp.currents.tolist(),
        'forces': mp.forces.tolist(), 'deenergized': mp.deenergized.tolist(),
        'inverse': {'reference_velocity': 0.05}}}
    path = tmp_path / 'linear.yaml'
    path.write_text(yaml.safe_dump(doc))
    return path


def _vehicle_file(tmp_path, model, damper=None, sensors=None):
    params = {'base': f'{model}.yaml'}
    if damper:
        params['damper'] = damper
    if sensors:
        params['sensors'] = sensors
    path = tmp_path / f'{model}_test_vehicle.yaml'
    path.write_text(yaml.safe_dump({'plant_node': {'ros__parameters': params}}))
    return str(path)


def _relative(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


@pytest.mark.parametrize('model,strategy', [('quarter_car', 'curve'),
                                            ('quarter_car', 'skyhook'),
                                            ('truck', 'add')])
def test_linear_map_without_lag_reproduces_the_ideal_damper(tmp_path, model, strategy):
    plant, _ = load_plant(model)
    mp = _linear_map_file(tmp_path, plant.c_min, plant.c_max)
    cfg = _vehicle_file(tmp_path, model, damper={'map': str(mp)})
    base = Scenario(model=model, strategy=strategy, duration=3.0, seed=4)
    ideal = run_inproc(base)
    real = run_inproc(replace(base, plant_config=cfg))
    assert real.currents is not None and ideal.currents is None
    for key in ('x', 'xdot', 'command'):
        assert _relative(getattr(real.result, key), getattr(ideal.result, key)) < 1e-9
    # The valve current makes exactly the commanded coefficient on the linear map.
    c = plant.c_min + (plant.c_max - plant.c_min) * (real.currents - 0.3) / 1.3
    np.testing.assert_allclose(c, real.result.command[0], rtol=1e-12)


def test_valve_lag_on_the_coefficient_equals_the_ideal_actuator_lag():
    # Without a map the valve lags the coefficient; the ideal plant's actuator lag is the
    # same first-order law: the two plants agree.
    plant, dt = load_plant('quarter_car')
    road = np.sin(np.linspace(0, 20, 2001))[:, None] * 0.01
    lagged = replace(plant, actuator_time_constant=0.01)
    hw = replace(plant, hardware=Hardware(valve=dm.ValveParams(valve_time_constant=0.01)))
    a = PlantStepper(lagged, dt, road)
    b = HardwareStepper(hw, dt, road)
    rng = np.random.default_rng(2)
    for _ in range(2000):
        cmd = rng.uniform(plant.c_min, plant.c_max, 1)
        sa, sb = a.sample(), b.sample()
        a.step(cmd)
        b.step(cmd)
    assert _relative(b.x, a.x) < 1e-9
    assert sb.v_d is not None and np.isfinite(sa.v_d).all()


def test_command_delay_applies_whole_samples_later():
    plant, dt = load_plant('quarter_car')
    hw = replace(plant, hardware=Hardware(valve=dm.ValveParams(command_delay=3)))
    st = HardwareStepper(hw, dt, np.zeros(101))
    cmds = np.random.default_rng(1).uniform(plant.c_min, plant.c_max, 100)
    applied = []
    for c in cmds:
        st.sample()
        st.step([c])
        applied.append(st.applied[0])
    np.testing.assert_array_equal(applied[3:], cmds[:-3])
    np.testing.assert_array_equal(applied[:3], plant.c_min)


def test_ride_height_adc_readings_on_the_grid_and_held():
    plant, dt = load_plant('quarter_car')
    adc = dm.AdcParams(bits=10, lo=-0.1, hi=0.1, sample_period=4)
    hw = replace(plant, hardware=Hardware(ride_height=adc, ride_height_velocity=False))
    road = 0.02 * np.sin(np.linspace(0, 30, 401))
    st = HardwareStepper(hw, dt, road)
    readings, true = [], []
    for _ in range(400):
        s = st.sample()
        assert s.v_d is None
        readings.append(s.deflection[0])
        true.append((plant.C_defl @ st.x)[0])
        st.step([1000.0])
    r = np.array(readings)
    codes = (r - adc.lo) / adc.resolution
    np.testing.assert_allclose(codes, np.round(codes), atol=1e-6)
    held = r.reshape(-1, 4)
    assert np.all(held == held[:, :1])
    assert np.max(np.abs(held[:, 0] - np.array(true)[::4])) <= adc.resolution / 2 + 1e-15


def test_deenergized_current_gives_the_deenergized_force():
    plant, dt = load_plant(path=config_path('quarter_car_vehicle.yaml'),
                           overrides={'damper.command_delay': 0.0,
                                      'damper.valve_time_constant': 0.0})
    mp = plant.hardware.damper_map
    st = HardwareStepper(plant, dt, 0.01 * np.sin(np.linspace(0, 10, 302)))
    for _ in range(300):
        st.sample()
        st.step([0.0])                        # a dead controller: no current
    st.sample()
    v = st.v_d
    np.testing.assert_allclose(st.force, mp.force(v, 0.0), rtol=1e-12)
    np.testing.assert_allclose(st.applied, 0.0)


@pytest.mark.parametrize('model', sorted(VEHICLES))
def test_vehicle_configurations_run_with_currents_in_range(model):
    path = str(config_path(VEHICLES[model]))
    plant, _ = load_plant(model, path=path)
    assert not plant.hardware.ideal and plant.hardware.damper_map is not None
    run = run_inproc(Scenario(model=model, strategy='skyhook', duration=2.0,
                              plant_config=path))
    mp = plant.hardware.damper_map
    assert np.all((run.currents >= mp.current_min) & (run.currents <= mp.current_max))
    assert np.all(np.isfinite(run.result.x))
    # The ADC reading is within noise + half a step of the true deflection.
    err = run.measured['position'] - run.result.deflection[0]
    adc = plant.hardware.ride_height
    assert np.max(np.abs(err)) < 6 * adc.noise_std + adc.resolution
    # The valve lags the command: the effective current is not the command.
    assert np.max(np.abs(run.result.applied[0] - run.currents)) > 0.01


def test_ideal_configuration_uses_the_ideal_stepper(tmp_path):
    plant, dt = load_plant('quarter_car')
    assert plant.hardware.ideal
    assert isinstance(make_stepper(plant, dt, np.zeros(3)), PlantStepper)
    # A vehicle file that only restates the defaults is the ideal configuration too.
    cfg = _vehicle_file(tmp_path, 'quarter_car', damper={'map': '', 'command_delay': 0},
                        sensors={'adc_bits': 0, 'ride_height_velocity': True})
    p2, _ = load_plant('quarter_car', path=cfg, overrides={'damper.valve_time_constant': 0})
    assert p2.hardware.ideal and np.array_equal(p2.A, plant.A)


def test_vehicle_config_errors_name_the_parameter(tmp_path):
    bad = _vehicle_file(tmp_path, 'quarter_car', damper={'valve_lag': 0.01})
    with pytest.raises(ValueError, match=r'damper: unknown parameters \[.valve_lag.\]'):
        load_plant('quarter_car', path=bad)
    bad = _vehicle_file(tmp_path, 'quarter_car', damper={'map': 'dampers/none.yaml'})
    with pytest.raises(ValueError, match='damper.map: file not found'):
        load_plant('quarter_car', path=bad)
    bad = _vehicle_file(tmp_path, 'quarter_car', damper={'command_delay': 1.5})
    with pytest.raises(ValueError, match='command_delay'):
        load_plant('quarter_car', path=bad)
    with pytest.raises(ValueError, match='actuator_time_constant: must be 0 with a real'):
        load_plant('quarter_car', path=config_path('quarter_car_vehicle.yaml'),
                   overrides={'quarter_car.actuator_time_constant': 0.01})
    with pytest.raises(ValueError, match="model is 'quarter_car', expected 'truck'"):
        load_plant('truck', path=config_path('quarter_car_vehicle.yaml'))


def test_laws_see_the_accelerometer_bias():
    plant, dt = load_plant('quarter_car')
    hw = replace(plant, hardware=Hardware(accel_bias=0.5))
    st = HardwareStepper(hw, dt, np.zeros(3))
    s = st.sample()
    assert s.zs_ddot[0] == pytest.approx(0.5, abs=1e-12)   # at rest: the bias alone
    assert laws.NEEDS_BODY['add']


@pytest.mark.parametrize('model,strategy', [('quarter_car', 'skyhook'), ('truck', 'curve')])
@pytest.mark.slow
def test_batch_kernel_equals_the_stepwise_run_bit_for_bit(model, strategy):
    from sim_plant.road import build_road
    from sim_plant.scenario import load_scenario_plant, reference_for, strategy_law
    from sim_plant.hardware import simulate_batch_hw
    scn = Scenario(model=model, strategy=strategy, duration=1.0, seed=4,
                   plant_config=str(config_path(VEHICLES[model])))
    ref = run_inproc(scn)
    plant, scn = load_scenario_plant(scn)
    law, params, _ = strategy_law(scn, plant)
    road = build_road(scn, plant)
    # Two copies of the same law in one batch: each is the stepwise run.
    res, cur = simulate_batch_hw(plant, scn.dt, road, law, np.stack((params, params)),
                                 seed=scn.seed, c_ref=np.repeat(
                                     reference_for(plant, law, params), 2, axis=0))
    for p in range(2):
        assert np.array_equal(res.x[p], ref.result.x[0])
        assert np.array_equal(res.command[p], ref.result.command[0])
        assert np.array_equal(res.applied[p], ref.result.applied[0])
        assert np.array_equal(cur[p], ref.currents)


def test_objective_on_a_linear_map_equals_the_ideal_objective(tmp_path):
    from damper_control.optim.objective import build_evaluator, CurveProblem
    plant, _ = load_plant('quarter_car')
    cfg = _vehicle_file(tmp_path, 'quarter_car',
                        damper={'map': str(_linear_map_file(tmp_path, plant.c_min,
                                                            plant.c_max))})
    kw = dict(duration=4.0, road_seeds=(3, 4), discard_s=1.0)
    ideal = build_evaluator(CurveProblem(**kw))
    real = build_evaluator(CurveProblem(plant_config=cfg, **kw))
    x = np.random.default_rng(0).uniform(plant.c_min, plant.c_max, (3, 8))
    a, b = ideal.evaluate(x), real.evaluate(x)
    for key in ('comfort', 'travel_rms', 'tyre_load_rms'):
        np.testing.assert_allclose(getattr(b, key), getattr(a, key), rtol=1e-9)
    # The vehicle configuration is another problem: the valve lag changes the figures.
    veh = build_evaluator(CurveProblem(plant_config=str(config_path(VEHICLES['quarter_car'])),
                                       **kw)).evaluate(x)
    assert np.all(np.isfinite(veh.comfort)) and np.all(np.abs(veh.comfort / a.comfort - 1)
                                                       > 1e-4)


def test_run_scenario_takes_a_plant_config_and_keeps_its_metrics(tmp_path, capsys):
    import json
    from damper_control.cli import run_scenario
    cfg = str(config_path('truck_vehicle.yaml'))
    code = run_scenario.main(['--plant-config', cfg, '--strategy', 'add', '--duration', '1',
                              '--transport', 'inproc', '--out', str(tmp_path / 'bag'),
                              '--set', 'damper.valve_time_constant=0.02', '--json'])
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    assert out['metrics']['jerk_p2p'] > 0 and out['metrics']['samples'] == 1000
    assert 0 < out['run']['v_estimate_rms_error'] < 1.0
    assert set(out['metrics']['travel_rms']) == {'cab_fl', 'cab_fr', 'cab_rl', 'cab_rr'}
    # The valve currents are in the bag and analysed: read_series returns them as commanded.
    from damper_control.bag import read_series
    series = read_series(tmp_path / 'bag')
    mp = load_plant('truck', path=cfg)[0].hardware.damper_map
    assert series['current'].shape == (1000, 4)
    assert np.all((series['current'] >= mp.current_min) & (series['current'] <= mp.current_max))
    means = out['metrics']['current_mean']
    np.testing.assert_allclose([means[n] for n in series['names']],
                               series['current'].mean(axis=0), rtol=1e-12)
    assert out['metrics']['current_total_variation_rate'] > 0
    code = run_scenario.main(['--plant-config', str(tmp_path / 'none.yaml'), '--transport',
                              'inproc', '--out', str(tmp_path / 'bag2')])
    assert code == 2 and not (tmp_path / 'bag2').exists()
    assert 'none.yaml' in capsys.readouterr().err


def test_velocity_estimate_noise_of_quantized_noisy_positions_is_the_closed_form():
    # At rest on a flat road the true v_d is 0: the estimate is the ADC's error (white noise
    # sigma plus the quantization's q^2 / 12, dithered by that noise) through the Tustin
    # differentiator H(z) = g (1 - z^-1) / (1 - a z^-1), g = 2 / (2 tau + T),
    # a = (2 tau - T) / (2 tau + T), whose noise gain sum h_n^2 = g^2 2 / (1 + a)
    # = 2 / (tau (2 tau + T)).
    from damper_control.core.estimator import VelocityEstimator
    plant, dt = load_plant('quarter_car', path=config_path('quarter_car_vehicle.yaml'))
    adc = plant.hardware.ride_height
    n = 40000
    st = make_stepper(plant, dt, np.zeros(n + 1), seed=3)
    cutoff = 100.0
    est = VelocityEstimator(1, cutoff)
    v, out = np.empty(1), np.empty(n)
    for k in range(n):
        s = st.sample()
        assert s.v_d is None
        out[k] = est.update(s.deflection, k * 1_000_000, v)[0]
        st.step([1.1])
    tau = 1.0 / (2 * np.pi * cutoff)
    sigma2 = adc.noise_std ** 2 + adc.resolution ** 2 / 12
    expected = np.sqrt(sigma2 * 2 / (tau * (2 * tau + dt)))
    assert np.std(out[100:]) == pytest.approx(expected, rel=0.03)
    assert abs(np.mean(out[100:])) < 0.02 * expected


def test_an_ideal_vehicle_file_writes_the_bag_of_the_model_file(tmp_path):
    # The ideal configuration through the vehicle-configuration machinery (a file extending
    # quarter_car.yaml with every hardware value at its ideal default) takes the ideal
    # kernel: the same messages byte for byte; only the provenance names the file, and a
    # run without plant_config has no such key (so today's bags keep their bytes).
    import json
    from damper_control.bag import BagReader
    from damper_control.cli.run_scenario import run
    cfg = _vehicle_file(tmp_path, 'quarter_car', damper={'map': '', 'command_delay': 0},
                        sensors={'adc_bits': 0, 'ride_height_velocity': True})
    base = Scenario(model='quarter_car', strategy='skyhook', duration=1.0, seed=2)
    m0, _ = run(base, str(tmp_path / 'a'))
    m1, _ = run(replace(base, plant_config=cfg), str(tmp_path / 'b'))
    assert m0 == m1

    def messages(path):
        return [(m.topic, m.log_time_ns, m.data) for m in BagReader(path).messages()]
    assert messages(tmp_path / 'a') == messages(tmp_path / 'b')

    def scenario(path):
        return json.loads(BagReader(path).metadata['custom_data']['damper_control.scenario'])
    assert 'plant_config' not in scenario(tmp_path / 'a')
    assert scenario(tmp_path / 'b')['plant_config'] == cfg


_PLAIN = '''
import numpy as np, sys
from damper_control.core.paths import config_path
from damper_control.optim import objective as ob
model = sys.argv[1]
ev = ob.build_evaluator(ob.CurveProblem(
    model=model, duration=0.3, discard_s=0.1,
    plant_config=str(config_path(model + '_vehicle.yaml'))))
lo, hi = ev.bounds
f = ev.evaluate(np.random.default_rng(3).uniform(lo, hi, (3, lo.size)))
print(repr([f.comfort.tolist(), f.travel_rms.tolist(), f.tyre_load_rms.tolist()]))
'''


@pytest.mark.parametrize('model', sorted(VEHICLES))
@pytest.mark.slow
def test_plain_python_runs_the_vehicle_kernel_to_the_same_bits(model):
    # DAMPER_CONTROL_JIT=0 runs the compiled vehicle kernel's source as plain Python.
    import os
    import subprocess
    import sys

    def run(jit):
        env = dict(os.environ, DAMPER_CONTROL_JIT=jit)
        return subprocess.run([sys.executable, '-c', _PLAIN, model], env=env, check=True,
                              capture_output=True, text=True, timeout=900).stdout
    plain, jitted = run('0'), run('1')
    assert plain.strip() and plain == jitted


def test_a_softening_twin_rides_as_its_stiffening_map(tmp_path):
    """The map mirrored in current (softening) gives the same car, at mirrored currents."""
    from sim_plant.road import build_road
    from sim_plant.scenario import load_scenario_plant, reference_for, strategy_law
    from sim_plant.hardware import simulate_batch_hw
    cfg = str(config_path(VEHICLES['quarter_car']))
    stiff = load_plant('quarter_car', path=cfg)[0].hardware.damper_map
    top = stiff.currents[0] + stiff.currents[-1]
    # The twin written by hand: F_soft(v, I) = F_stiff(v, I_min + I_max - I).
    doc = {'damper_map': {
        'name': 'soft', 'units': {'velocity': 'm/s', 'current': 'A', 'force': 'N'},
        'current_effect': 'softening', 'velocities': stiff.velocities.tolist(),
        'currents': (top - stiff.currents[::-1]).tolist(),
        'forces': stiff.forces[::-1].tolist(), 'deenergized': stiff.deenergized.tolist(),
        'inverse': {'reference_velocity': stiff.v_ref}}}
    path = tmp_path / 'soft.yaml'
    path.write_text(yaml.safe_dump(doc))
    with open(cfg, encoding='utf-8') as fh:
        vehicle = yaml.safe_load(fh)
    vehicle['plant_node']['ros__parameters']['damper']['map'] = str(path)
    soft_cfg = tmp_path / 'soft_vehicle.yaml'
    soft_cfg.write_text(yaml.safe_dump(vehicle))
    base = Scenario(model='quarter_car', strategy='curve', duration=3.0, seed=5,
                    plant_config=cfg)
    soft_scn = replace(base, plant_config=str(soft_cfg))
    a, b = run_inproc(base), run_inproc(soft_scn)
    assert b.plant.hardware.damper_map.softening
    assert _relative(b.result.x, a.result.x) < 1e-9
    np.testing.assert_allclose(b.currents, top - a.currents, rtol=0, atol=1e-9)
    np.testing.assert_allclose(b.result.applied, top - a.result.applied, rtol=0, atol=1e-9)
    assert np.ptp(b.currents) > 0.5  # the valve works across its range
    # The compiled batch twin gives the stepwise softening run bit for bit.
    plant, scn = load_scenario_plant(soft_scn)
    law, params, _ = strategy_law(scn, plant)
    res, cur = simulate_batch_hw(plant, scn.dt, build_road(scn, plant), law, params[None],
                                 seed=scn.seed, c_ref=reference_for(plant, law, params))
    assert np.array_equal(res.x[0], b.result.x[0])
    assert np.array_equal(cur[0], b.currents)


def test_the_optimizer_sees_a_softening_twin_as_its_stiffening_map(tmp_path):
    """optimize_curve's objective on the mirrored (softening) map: the same figures."""
    from damper_control.optim.objective import build_evaluator, CurveProblem
    cfg = str(config_path(VEHICLES['quarter_car']))
    stiff = load_plant('quarter_car', path=cfg)[0].hardware.damper_map
    path = tmp_path / 'soft.yaml'
    path.write_text(yaml.safe_dump({'damper_map': dm.map_to_dict(dm.mirrored(stiff))}))
    with open(cfg, encoding='utf-8') as fh:
        vehicle = yaml.safe_load(fh)
    vehicle['plant_node']['ros__parameters']['damper']['map'] = str(path)
    soft_cfg = tmp_path / 'soft_vehicle.yaml'
    soft_cfg.write_text(yaml.safe_dump(vehicle))
    kw = dict(duration=3.0, road_seeds=(3,), discard_s=1.0)
    x = np.random.default_rng(1).uniform(500.0, 2000.0, (3, 8))
    a = build_evaluator(CurveProblem(plant_config=cfg, **kw)).evaluate(x)
    b = build_evaluator(CurveProblem(plant_config=str(soft_cfg), **kw)).evaluate(x)
    for key in ('comfort', 'travel_rms', 'tyre_load_rms'):
        np.testing.assert_allclose(getattr(b, key), getattr(a, key), rtol=1e-9)
