"""A long inproc run in parts streamed into the bag: the single pass's bag, byte for byte."""

import os

import numpy as np
import pytest

from damper_control.bag import read_series
from damper_control.bag.run_bag import write_run_bag, write_stream_bag
from damper_control.cli import run_scenario
from damper_control.tools import analysis
from damper_control.tools.scenario import prepare_inproc, run_inproc, Scenario


def _files(path):
    path = str(path)
    return {name: open(os.path.join(path, name), 'rb').read()
            for name in sorted(os.listdir(path))}


@pytest.mark.parametrize('scn', [
    # Sensor noise on: the parts must also cut the noise where the kernel does.
    Scenario(duration=3.0, seed=5, plant_overrides=(('quarter_car.velocity_noise_std', 0.01),
                                                    ('quarter_car.position_noise_std', 1e-4))),
    Scenario(model='truck', strategy='skyhook', duration=1.5, seed=2),
], ids=['quarter_car_curve_noisy', 'truck_skyhook'])
def test_parts_give_the_single_pass_bag_and_metrics(tmp_path, scn):
    # The same directory name: the MCAP file is named after it.
    single = tmp_path / 'single' / 'bag'
    write_run_bag(single, run_inproc(scn))
    stream = prepare_inproc(scn)
    # 701 does not divide the run: parts of 701 and a short last one.
    parts = tmp_path / 'parts' / 'bag'
    _, series = write_stream_bag(parts, stream, n_steps=701, series=True)
    a, b = _files(single), _files(parts)
    assert list(a) == list(b) and len(a) >= 2
    for name in a:
        assert a[name] == b[name], name
    # The series kept for the metrics are what the bag reads back, exactly.
    back = read_series(str(parts))
    assert sorted(series) == sorted(back)
    for key, value in back.items():
        assert np.asarray(series[key]).tobytes() == np.asarray(value).tobytes(), key
        assert np.asarray(series[key]).shape == np.asarray(value).shape, key
    # run_scenario's inproc path streams too, and scores the same bag the same.
    metrics, _ = run_scenario.run(scn, str(tmp_path / 'cli'))
    limits = (stream.plant.c_min, stream.plant.c_max)
    assert metrics == analysis.series_metrics(read_series(str(single)), c_limits=limits)
    assert np.isfinite(metrics['weighted_rms'])


def test_a_failing_part_leaves_no_half_bag(tmp_path):
    stream = prepare_inproc(Scenario(duration=1.0))

    def parts():
        yield from stream.parts(300)
        raise KeyboardInterrupt

    from damper_control.bag.run_bag import write_parts_bag
    out = tmp_path / 'bag'
    with pytest.raises(KeyboardInterrupt):
        write_parts_bag(out, stream, parts())
    assert not out.exists()
    with pytest.raises(ValueError, match='n_steps'):
        next(stream.parts(0))
