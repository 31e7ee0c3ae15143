"""Scheduled drives: a curve set with the online estimate in the closed loop (inproc)."""

import importlib.util

import numpy as np
import pytest

from damper_control.cli import run_scenario
from damper_control.core import curve_set as cs_mod
from damper_control.core import curves
from damper_control.core.paths import config_path
from damper_control.tools import drive
from damper_control.tools.inproc import run_inproc
from sim_plant.scenario import default_curve_path, Scenario


@pytest.mark.parametrize('lag', [0.0, 0.01])
def test_a_one_cell_set_runs_exactly_like_its_curve(tmp_path, lag):
    path = default_curve_path('quarter_car', 'D')
    curve, _ = curves.load_curve(path)
    one = tmp_path / 'one.yaml'
    cs_mod.save_curve_set(str(one), cs_mod.CurveSet.single(curve))
    over = (('quarter_car.actuator_time_constant', lag),)
    scn = Scenario(strategy='curve', curve=str(one), duration=3.0, seed=2, plant_overrides=over)
    ref = run_inproc(Scenario(strategy='curve', curve=path, duration=3.0, seed=2,
                              plant_overrides=over)).result
    run, trace = drive.run_scheduled(scn)
    res = run.result
    assert np.array_equal(res.command, ref.command)
    np.testing.assert_allclose(res.applied, ref.applied, rtol=1e-12)
    assert np.max(np.abs(res.x - ref.x)) <= 1e-12
    assert np.max(np.abs(res.sprung_accel - ref.sprung_accel)) <= 1e-9
    assert trace.switches == 0 and set(trace.grade) == {'D'}


@pytest.mark.parametrize('model', ['quarter_car', 'truck'])
def test_a_one_cell_set_on_a_vehicle_file_steps_the_plant_the_file_describes(tmp_path, model):
    # The vehicle configuration (map, valve, delay, ADC, position-only v_d): the one-cell
    # set runs as its curve runs on that vehicle (run_inproc, sample by sample).
    path = default_curve_path(model, 'D')
    curve, _ = curves.load_curve(path)
    one = tmp_path / 'one.yaml'
    cs_mod.save_curve_set(str(one), cs_mod.CurveSet.single(curve))
    vehicle = str(config_path(f'{model}_vehicle.yaml'))
    kw = dict(model=model, strategy='curve', duration=1.0, seed=3, plant_config=vehicle)
    ref = run_inproc(Scenario(curve=path, **kw))
    run, trace = drive.run_scheduled(Scenario(curve=str(one), **kw))
    assert not run.plant.hardware.ideal
    assert np.array_equal(run.result.command, ref.result.command)
    assert np.array_equal(run.currents, ref.currents)
    assert np.array_equal(run.result.x, ref.result.x)
    assert np.array_equal(run.measured['v_estimate'], ref.measured['v_estimate'])
    assert run.description['road_damper'].startswith('acting')
    assert 'road_damper' not in drive.run_scheduled(Scenario(curve=str(one), **kw),
                                                    know_damper=False)[0].description


def _two_class_set(tmp_path):
    rows = tuple((curves.load_curve(default_curve_path('quarter_car', g))[0],)
                 for g in 'BCDE')
    path = tmp_path / 'bcde.yaml'
    cs_mod.save_curve_set(str(path), cs_mod.CurveSet(tuple('BCDE'), (50.0,), rows, 'E'))
    return path


@pytest.mark.slow
def test_the_schedule_follows_the_road_and_the_oracle_knows_it(tmp_path):
    path = _two_class_set(tmp_path)
    route = tmp_path / 'r.yaml'
    route.write_text('route: {segments: [{grade: B, speed_kmh: 50, duration_s: 12}, '
                     '{grade: E, speed_kmh: 50, duration_s: 12}]}\n')
    scn = Scenario(strategy='curve', curve=str(path), route=str(route), seed=8)
    run, trace = drive.run_scheduled(scn)
    cmd = run.result.command[0]
    assert np.all((cmd >= 500.0) & (cmd <= 2000.0))
    # After the warm-up window, class B; 6 s after the change, class E.
    assert set(trace.grade[(trace.t > 6.0) & (trace.t < 12.0)]) == {'B'}
    assert set(trace.grade[trace.t > 18.0]) == {'E'}
    assert trace.switches >= 2 and run.description['schedule'] == 'estimate'
    # Beyond the set's ends (B and E) the end cells serve: reported, not a fallback curve.
    assert set(trace.fallback[trace.t > 6.0]) <= {'none', 'below_set', 'above_set'}
    orun, otrace = drive.run_scheduled(scn, oracle=True)
    assert set(otrace.grade[(otrace.t > 0.5) & (otrace.t < 12.0)]) == {'B'}
    # From the default curve (E) to B at the start, then to E at the boundary: the class
    # reported is the rate-limited scheduling variable's, through C and D (4 changes).
    assert otrace.switches == 4 and orun.description['schedule'] == 'oracle'
    assert set(otrace.grade[otrace.t > 14.0]) == {'E'}


@pytest.mark.slow
def test_run_scenario_runs_a_set_inproc_and_over_dds_to_the_same_messages(tmp_path):
    # No route: the speed is speed_kmh for both (the controller's parameter over DDS).
    path = _two_class_set(tmp_path)
    out = tmp_path / 'bag'
    assert run_scenario.main(['--transport', 'inproc', '--curve', str(path), '--duration',
                              '2', '--out', str(out)]) == 0
    assert (out / 'metadata.yaml').exists()
    if importlib.util.find_spec('rclpy') is None:
        pytest.skip('rclpy is not installed: no DDS run')
    assert run_scenario.main(['--transport', 'ros', '--curve', str(path), '--duration', '2',
                              '--out', str(tmp_path / 'ros')]) == 0
    from damper_control.bag import BagReader

    def messages(bag):
        return [(m.topic, m.log_time_ns, m.data) for m in BagReader(bag).messages()
                if m.topic != '/diagnostics']
    ros, inproc = messages(tmp_path / 'ros'), messages(out)
    assert len(ros) == len(inproc) == 5 * 2000 and ros == inproc


def test_a_set_beyond_the_damper_range_is_refused(tmp_path):
    c = curves.MultipointCurve(500.0, 2500.0, curves.STANDARD_VELOCITIES, [2400.0] * 8)
    path = tmp_path / 'wide.yaml'
    cs_mod.save_curve_set(str(path), cs_mod.CurveSet(('C', 'D'), (50.0,), ((c,), (c,))))
    with pytest.raises(ValueError, match='exceed'):
        drive.run_scheduled(Scenario(strategy='curve', curve=str(path), duration=1.0))
