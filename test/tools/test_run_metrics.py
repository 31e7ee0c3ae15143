"""A run's metrics part by part (RunMetrics): series_metrics' bits, bounded memory."""

import math

import numpy as np
import pytest

from damper_control.bag import read_series
from damper_control.core import metrics
from damper_control.tools import analysis
from damper_control.tools.inproc import run_inproc
from damper_control.tools.run_bag import write_run_bag
from sim_plant.scenario import Scenario

ROW_KEYS = ('accel_stamp_ns', 'accel_linear', 'accel_angular', 'position', 'command')


@pytest.fixture(scope='module')
def truck_series(tmp_path_factory):
    run = run_inproc(Scenario(model='truck', strategy='skyhook', duration=9.0, seed=7))
    path = tmp_path_factory.mktemp('truck') / 'bag'
    write_run_bag(path, run)
    return read_series(str(path)), (run.plant.c_min, run.plant.c_max), run


@pytest.mark.parametrize('sizes', [[1, 2, 701], [4095, 4097], [metrics.SUM_BLOCK], [9000]])
@pytest.mark.parametrize('discard_s', [0.0, 2.5])
def test_parts_give_the_single_pass_metrics_bit_for_bit(truck_series, sizes, discard_s):
    series, limits, _ = truck_series
    whole = analysis.series_metrics(series, discard_s, limits)
    acc = analysis.RunMetrics(1000.0, series['names'], discard_s, limits)
    k, i = 0, 0
    while k < series['t'].size:
        step = sizes[i % len(sizes)]
        acc.add({key: series[key][k:k + step] for key in ROW_KEYS})
        k, i = k + step, i + 1
    assert acc.result() == whole
    assert whole['samples'] == 9000 and whole['samples_missing'] == 0
    assert 'we_roll_rms' in whole and whole['cmd_switching_rate'] > 0


def test_metrics_agree_with_the_numpy_definitions(truck_series):
    # Independent of the block sums: numpy's one-shot functions at the sample rate of the
    # stamps (1 kHz), the seat factors of ISO 2631-1 8.2.3 by hand.
    series, limits, run = truck_series
    m = analysis.series_metrics(series, 2.0, limits)
    fs = 1000.0
    acc = run.result.body_accel[0]
    wk, roll, pitch = (metrics.weighted_rms(acc[:, i], fs, kind, 2.0)
                       for i, kind in ((0, 'Wk'), (1, 'We'), (2, 'We')))
    pos, cmd = series['position'], series['command']
    want = {'wk_rms': wk, 'we_roll_rms': roll, 'we_pitch_rms': pitch,
            'weighted_rms': math.sqrt(wk ** 2 + (0.63 * roll) ** 2 + (0.4 * pitch) ** 2),
            'vdv': metrics.vdv(acc[:, 0], fs, 'Wk', 2.0),
            'cmd_total_variation_rate': np.mean(np.sum(np.abs(np.diff(cmd, axis=0)), axis=0)
                                                / (8999 / fs))}
    for key, value in want.items():
        assert m[key] == pytest.approx(float(value), rel=1e-11), key
    for name, value in zip(series['names'], np.sqrt(np.mean(pos ** 2, axis=0))):
        assert m['travel_rms'][name] == pytest.approx(value, rel=1e-11)
    assert m['duration_s'] == 9.0 and m['samples'] == 9000


def test_stamp_stats_median_and_holes_in_parts():
    # Steps of 1 ms with two holes (3 and 2 samples missing) and one step of 1.5 ms.
    stamps = np.cumsum([0] + [10 ** 6] * 20 + [4 * 10 ** 6, 3 * 10 ** 6, 1500000])
    whole = analysis.StampStats().add(stamps)
    parts = analysis.StampStats()
    for a, b in ((0, 1), (1, 2), (2, 17), (17, stamps.size)):
        parts.add(stamps[a:b])
    for st in (whole, parts):
        assert (st.n, st.first, st.last) == (stamps.size, 0, int(stamps[-1]))
        assert st.rate() == 1000.0
        # 1.5 ms rounds to 2 steps: one more missing sample (as rint of the step does).
        assert st.missing(1000.0) == 3 + 2 + 1
    # An even number of steps: the mean of the two middle ones.
    assert analysis.StampStats().add([0, 10, 30]).rate() == 1e9 / 15.0
    with pytest.raises(ValueError, match='at least 3'):
        analysis.StampStats().add([0, 1]).rate()
    with pytest.raises(ValueError, match='do not increase'):
        analysis.StampStats().add([5, 5, 5]).rate()


def test_metrics_set_up_for_another_rate_are_refused(truck_series):
    series, limits, _ = truck_series
    acc = analysis.RunMetrics(500.0, series['names'], c_limits=limits)
    acc.add({key: series[key] for key in ROW_KEYS})
    with pytest.raises(ValueError, match='500.0 Hz'):
        acc.result()


def test_the_context_of_a_route_through_a_set_names_the_set_and_the_route():
    import json
    meta = {'custom_data': {
        'damper_control.scenario': json.dumps({'road': 'iso', 'road_grade': 'C',
                                               'route': '/x/config/routes/mixed_drive.yaml',
                                               'seed': 3, 'speed_kmh': 50.0,
                                               'duration': 240.0}),
        'damper_control.law': json.dumps({'mode': 'curve', 'curve_set_id': 'ab12',
                                          'curve_set_grades': 'BCDE',
                                          'curve_set_speeds_kmh': [30.0, 90.0],
                                          'schedule': 'estimate'}),
        'damper_control.model': 'quarter_car'}}
    ctx = analysis.run_context(meta)
    assert ctx['strategy'] == 'curve set ab12 (BCDE x [30.0, 90.0] km/h, estimate)'
    assert ctx['road'] == 'route mixed_drive.yaml'
    # the table's run line: the route's speeds, not the scenario's unused 50 km/h
    from damper_control.cli.analyze_bag import format_metrics
    head = format_metrics('runs/mixed', ctx, {'comfort': '', 'metric': '',
                                              'weighted_rms': 1.0}).splitlines()[1]
    assert head.endswith("seed 3, the route's speeds") and 'km/h' not in head.split('),')[1]
