"""The road schedule on a guard's law and the estimator's plant data from config/ (ROS-free)."""

import math

import numpy as np
import pytest

from damper_control.core import control_params as cp, curves, road_estimate as re
from damper_control.core import road_schedule as rs
from damper_control.core.curve_set import CurveSet, load_curve_set, save_curve_set
from damper_control.core.paths import config_path


def _law(mode='curve', dampers=('qc',), c_min=500.0, c_max=2000.0):
    curve = curves.load_curve(config_path('curves', 'quarter_car_D.yaml'))[0]
    vals = dict(cp.default_values(), mode=mode, dampers=list(dampers), c_min=c_min,
                c_max=c_max, **{f'curve.{k}': v for k, v in curve.to_params().items()})
    # A flat 1000 N s/m curve: a valid law for any limits the cases give.
    vals['curve.coefficients'] = [1000.0] * len(vals['curve.coefficients'])
    return cp.build_law(vals)


def _set_file(tmp_path):
    rows = tuple((curves.load_curve(config_path('curves', f'quarter_car_{g}.yaml'))[0],)
                 for g in 'BC')
    path = tmp_path / 'bc.yaml'
    save_curve_set(str(path), CurveSet(('B', 'C'), (50.0,), rows, 'C'))
    return path, rows


def _random_table(rng, m=2):
    c = np.geomspace(300.0, 3000.0, 5)
    u = np.geomspace(2.0, 40.0, 4)
    return re.ResponseTable(c, u, rng.lognormal(size=(5, 4, m)) * 1e-3,
                            rng.lognormal(size=(5, 4, m)), block_s=0.25,
                            cv2=rng.uniform(0.2, 0.8, size=(5, 4)))


def test_a_written_table_reads_back_bit_for_bit(tmp_path):
    # Random doubles of every magnitude: the shortest exact form must round-trip each one.
    table = _random_table(np.random.default_rng(4))
    path = tmp_path / 'quarter_car.yaml'
    rs.write_response_table(path, 'quarter_car', table)
    back = rs.load_response_table('quarter_car', path)
    for k in ('c', 'u', 'k_defl', 'k_vd', 'cv2'):
        assert np.array_equal(getattr(back, k), getattr(table, k))
    assert back.block_s == table.block_s


def test_a_bad_table_file_is_one_line_naming_the_file(tmp_path):
    table = _random_table(np.random.default_rng(1))
    path = tmp_path / 't.yaml'
    rs.write_response_table(path, 'truck', table)
    with pytest.raises(ValueError, match="t.yaml: holds model 'truck'"):
        rs.load_response_table('quarter_car', path)
    with pytest.raises(ValueError, match='road_response --model quarter_car'):
        rs.load_response_table('quarter_car', tmp_path / 'missing.yaml')
    path.write_text(path.read_text().replace('n_dampers: 2', 'n_dampers: 3'))
    with pytest.raises(ValueError, match='k_defl: shape'):
        rs.load_response_table('truck', path)


def test_the_shipped_tables_hold_every_model_damper():
    assert rs.load_response_table('quarter_car').k_vd.shape[2] == 1
    assert rs.load_response_table('truck').k_vd.shape[2] == 4
    assert rs.model_sample_time('quarter_car') == 0.001


def test_the_schedule_writes_its_live_blend_into_the_law(tmp_path):
    path, rows = _set_file(tmp_path)
    law = _law()
    sched = rs.GuardSchedule.from_file(path, law, 'quarter_car', 50.0)
    sched.attach(law)
    # The law's parameters are the scheduler's array itself (updated in place), and the
    # set's default cell (C) is what it starts on.
    assert law.params is sched.scheduler.packed
    np.testing.assert_array_equal(law.params, rows[1][0].packed)
    st = sched.status()
    # Before the first sample the fallback says so (no_sample), whatever the speed.
    assert st == {'road_class': 'C', 'road_gq': 'nan', 'road_switches': '0',
                  'road_fallback': 'no_sample', 'road_cell': 'C 50 km/h', 'curve_set': str(path),
                  'road_q': 'nan', 'road_events': '0', 'road_jolts': '0',
                  'road_fault.speed_nonfinite': '0', 'road_fault.speed_negative': '0',
                  'road_fault.speed_above_set': '0'}


def test_the_speed_parameter_serves_until_a_measured_speed_arrives(tmp_path):
    path, _ = _set_file(tmp_path)
    sched = rs.GuardSchedule.from_file(path, _law(), 'quarter_car', 36.0)
    z, out = np.zeros(1), np.full(1, 1000.0)
    sched.observe(1_000_000, z, z, out)
    assert sched.scheduler.speed_now(1e-3) == (10.0, 'none')  # 36 km/h
    sched.set_speed(2_000_000, math.nan)  # a broken measured speed: a fallback, not 10 m/s
    sched.observe(2_000_000, z, z, out)
    st = sched.status()
    assert sched.speed_seen and st['road_fallback'] == 'speed_missing'
    assert st['road_fault.speed_nonfinite'] == '1'


@pytest.mark.parametrize('grades, speeds, words', [
    ('BD', (50.0,), r'grades BD leave a gap in Gq \(no cell for C\)'),
    ('BC', (30.0, 70.0), r'speeds 30 -> 70 km/h leave a gap'),
])
def test_a_set_with_a_gap_is_refused_at_load(tmp_path, grades, speeds, words):
    curve = curves.load_curve(config_path('curves', 'quarter_car_D.yaml'))[0]
    rows = tuple(tuple(curve for _ in speeds) for _ in grades)
    path = tmp_path / 'gap.yaml'
    save_curve_set(str(path), CurveSet(tuple(grades), speeds, rows, grades[-1]))
    with pytest.raises(ValueError, match='curve_set_file: .*' + words):
        rs.GuardSchedule.from_file(path, _law(), 'quarter_car')


def test_a_set_of_mixed_forms_is_refused_at_load(tmp_path):
    mp = curves.load_curve(config_path('curves', 'quarter_car_D.yaml'))[0]
    poly = curves.PolynomialCurve(500.0, 2000.0, [1000.0, 0, 0, 0], [1000.0, 0, 0, 0])
    path = tmp_path / 'mixed.yaml'
    save_curve_set(str(path), CurveSet(('C', 'D'), (50.0,), ((mp,), (poly,))))
    with pytest.raises(ValueError, match=r"different forms \['multipoint', 'polynomial'\]"):
        rs.GuardSchedule.from_file(path, _law(), 'quarter_car')


@pytest.mark.parametrize('change, words', [
    ({'mode': 'skyhook'}, 'needs mode curve, not skyhook'),
    ({'dampers': ('fl', 'fr')}, 'the model has 1 dampers, the node 2'),
    ({'c_min': 600.0}, r'limits \[500.0, 2000.0\] outside \[600.0, 2000.0\]'),
])
def test_a_set_the_law_cannot_take_is_refused_naming_why(tmp_path, change, words):
    path, _ = _set_file(tmp_path)
    with pytest.raises(ValueError, match=words):
        rs.GuardSchedule.from_file(path, _law(**change), 'quarter_car')


def test_a_polynomial_set_is_refused(tmp_path):
    poly = curves.PolynomialCurve(500.0, 2000.0, [1000.0, 0, 0, 0], [1000.0, 0, 0, 0])
    path = tmp_path / 'poly.yaml'
    save_curve_set(str(path), CurveSet(('C', 'D'), (50.0,), ((poly,), (poly,))))
    assert not load_curve_set(str(path)).coefficient_blend
    with pytest.raises(ValueError, match='curve_set_file: .*multipoint'):
        rs.GuardSchedule.from_file(path, _law(), 'quarter_car')


def test_a_vehicle_response_file_replaces_the_models(tmp_path):
    path, _ = _set_file(tmp_path)
    mine = _random_table(np.random.default_rng(2), m=1)
    table_file = tmp_path / 'mine.yaml'
    rs.write_response_table(table_file, 'quarter_car', mine, (('quarter_car.sprung_mass', 480.0),))
    sched = rs.GuardSchedule.from_file(path, _law(), 'quarter_car', 50.0, str(table_file))
    assert sched.scheduler.estimator.table.k_vd.tobytes() == mine.k_vd.tobytes()
    with pytest.raises(ValueError, match='road_response_file: .*no_such.yaml'):
        rs.GuardSchedule.from_file(path, _law(), 'quarter_car', 50.0,
                                   str(tmp_path / 'no_such.yaml'))
    # A table without the block scatter (written before block_clip) is refused in one line.
    old = re.ResponseTable(mine.c, mine.u, mine.k_defl, mine.k_vd)
    rs.write_response_table(table_file, 'quarter_car', old)
    with pytest.raises(ValueError, match='curve_set_file: road_schedule.block_clip: .*no '
                       'cv2 for blocks of 0.25 s.*road_response'):
        rs.GuardSchedule.from_file(path, _law(), 'quarter_car', 50.0, str(table_file))


def test_with_a_damper_map_the_estimate_takes_the_valve_of_the_settings(tmp_path):
    # The node's valve (a map): the scheduler predicts the damper that acts with the
    # road_schedule valve settings; the delay holds the softest current for its samples.
    path, _ = _set_file(tmp_path)
    valve = cp.build_valve({'damper_map': 'dampers/quarter_car_cdc.yaml'}, (500.0, 2000.0))
    sched = rs.GuardSchedule.from_file(path, _law(), 'quarter_car', 50.0, valve=valve)
    act = sched.scheduler.damper
    p = rs.schedule_params()
    assert act.valve.buf.shape == (int(p.valve_delay), 1) and p.valve_delay >= 1
    assert act.valve.alpha == pytest.approx(1.0 - math.exp(-1e-3 / p.valve_time_constant))
    soft = valve.map.force(0.5, valve.map.softest_current) / 0.5
    got = act.coefficients(np.array([0.5]), np.array([2000.0]), np.empty(1))[0]
    assert got == pytest.approx(soft)
    assert rs.GuardSchedule.from_file(path, _law(), 'quarter_car', 50.0).scheduler.damper \
        is None
