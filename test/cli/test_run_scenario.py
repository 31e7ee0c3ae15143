"""run_scenario --transport inproc and analyze_bag, end to end, through real bag files."""

import json
import math

import numpy as np
import pytest

from damper_control.cli import analyze_bag as analyze_bag_cli, run_scenario as run_scenario_cli
from damper_control.core import metrics
from damper_control.bag import read_series


def _run(tmp_path, name, *extra):
    out = tmp_path / name
    argv = ['--transport', 'inproc', '--duration', '4', '--seed', '3', '--out', str(out),
            *extra]
    assert run_scenario_cli.main(argv) == 0
    return out


def _mcap_bytes(bag):
    return b''.join(p.read_bytes() for p in sorted(bag.glob('*.mcap')))


def test_same_seed_gives_bit_identical_bags(tmp_path):
    # rosbag2 names the MCAP file after the bag directory: compare runs at the same path.
    a = _run(tmp_path, 'a', '--strategy', 'skyhook')
    first = _mcap_bytes(a), (a / 'metadata.yaml').read_bytes()
    _run(tmp_path, 'a', '--strategy', 'skyhook', '--overwrite')
    assert (_mcap_bytes(a), (a / 'metadata.yaml').read_bytes()) == first
    _run(tmp_path, 'a', '--strategy', 'skyhook', '--seed', '4', '--overwrite')
    assert _mcap_bytes(a) != first[0]


def test_bag_holds_every_sample_with_commands_stamped_like_their_samples(tmp_path):
    bag = _run(tmp_path, 'curve', '--strategy', 'curve')
    s = read_series(bag)
    n = 4000
    assert s['position'].shape == (n, 1) and s['command'].shape == (n, 1)
    assert np.array_equal(s['cmd_stamp_ns'], np.arange(n) * 1_000_000)
    assert np.allclose(s['t'], np.arange(n) * 1e-3)
    assert np.all((s['command'] >= 500.0) & (s['command'] <= 2000.0))


def test_rosbags_reads_the_bag(tmp_path):
    rosbags = pytest.importorskip('rosbags.rosbag2')
    from rosbags.typesys import get_typestore, Stores
    bag = _run(tmp_path, 'sh', '--strategy', 'skyhook')
    store = get_typestore(Stores.ROS2_JAZZY)
    counts = {}
    with rosbags.Reader(bag) as reader:
        for conn, _, raw in reader.messages():
            msg = store.deserialize_cdr(raw, conn.msgtype)
            counts[conn.topic] = counts.get(conn.topic, 0) + 1
            if conn.topic == '/suspension/damping_cmd':
                assert list(msg.name) == ['qc'] and 500.0 <= msg.effort[0] <= 2000.0
    assert counts['/suspension/ride_height'] == 4000
    assert counts['/suspension/body_accel'] == 4000


def test_analyze_bag_json_matches_metrics_of_the_series(tmp_path, capsys):
    bag = _run(tmp_path, 'pmin', '--strategy', 'passive_min')
    capsys.readouterr()
    assert analyze_bag_cli.main([str(bag), '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    for key in ('weighted_rms', 'rms', 'vdv', 'jerk_p2p', 'duration_s', 'samples'):
        assert key in doc
    assert doc['samples'] == 4000 and doc['duration_s'] == pytest.approx(4.0)
    az = read_series(bag)['accel_linear'][:, 2]
    assert doc['weighted_rms'] == pytest.approx(float(metrics.weighted_rms(az, 1000.0)))
    # The passive damper never switches.
    assert doc['cmd_switching_rate'] == 0.0 and doc['cmd_total_variation_rate'] == 0.0


def test_comparison_table_lists_changes_against_the_first_bag(tmp_path, capsys):
    a = _run(tmp_path, 'pmin', '--strategy', 'passive_min')
    b = _run(tmp_path, 'pmax', '--strategy', 'passive_max')
    capsys.readouterr()
    assert analyze_bag_cli.main([str(a), str(b)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert '+0.0%' in lines[2] and len(lines) == 5
    # the metric and the convention are named (a run of 1 s is scored whole)
    assert lines[4] == 'comfort = Wk RMS of the heave (m/s^2), the whole run (nothing left out)'


def test_bad_arguments_are_refused_before_any_work(tmp_path, capsys):
    out = tmp_path / 'x'
    out.mkdir()
    (out / 'notes.txt').write_text('mine')
    assert run_scenario_cli.main(['--strategy', 'skyhook', '--out', str(out)]) == 2
    assert 'exists' in capsys.readouterr().err
    assert run_scenario_cli.main(['--strategy', 'passive', '--out', str(tmp_path / 'y')]) == 2
    assert 'passive_c' in capsys.readouterr().err
    assert run_scenario_cli.main(['--road-grade', 'Q', '--out', str(tmp_path / 'z')]) == 2
    assert not (tmp_path / 'y').exists() and not (tmp_path / 'z').exists()
    # a missing directory above --out is created (test_output_places.py), a file is no
    # directory
    assert run_scenario_cli.main(['--out', str(tmp_path / 'x' / 'notes.txt' / 'b')]) == 2


def test_sweep_road_runs_and_passive_max_beats_min_at_body_resonance(tmp_path):
    a = _run(tmp_path, 'smin', '--strategy', 'passive_min', '--road', 'sweep',
             '--sweep-f-start', '0.8', '--sweep-f-end', '1.5')
    b = _run(tmp_path, 'smax', '--strategy', 'passive_max', '--road', 'sweep',
             '--sweep-f-start', '0.8', '--sweep-f-end', '1.5')
    rms = [math.sqrt(np.mean(read_series(x)['accel_linear'][:, 2] ** 2)) for x in (a, b)]
    # Near the 1.1 Hz body mode more damping means less body acceleration.
    assert rms[1] < rms[0]


def test_sensor_noise_and_plant_overrides(tmp_path):
    quiet = _run(tmp_path, 'q', '--strategy', 'passive_min')
    noisy = _run(tmp_path, 'n', '--strategy', 'passive_min', '--set',
                 'quarter_car.velocity_noise_std=0.02', '--set',
                 'quarter_car.position_noise_std=0.001')
    a, b = read_series(quiet), read_series(noisy)
    # Same road and plant (a passive law ignores the noise): only the measurement differs.
    assert np.array_equal(a['accel_linear'], b['accel_linear'])
    dv = (b['velocity'] - a['velocity'])[:, 0]
    dp = (b['position'] - a['position'])[:, 0]
    assert np.std(dv) == pytest.approx(0.02, rel=0.05)
    assert np.std(dp) == pytest.approx(0.001, rel=0.05)
    assert abs(np.corrcoef(dv[1:], dv[:-1])[0, 1]) < 0.05  # white
    assert run_scenario_cli.main(['--set', 'quarter_car.bogus=1', '--out',
                                  str(tmp_path / 'bad')]) == 2


def test_killed_bag_is_analysed_and_recovered_whole(tmp_path, capsys):
    import warnings
    bag = _run(tmp_path, 'k', '--strategy', 'skyhook')
    mcap = next(bag.glob('*.mcap'))
    data = mcap.read_bytes()
    cut = int(len(data) * 0.6)
    # A writer killed mid-run: no metadata.yaml, the file ends inside a chunk.
    (bag / 'metadata.yaml').unlink()
    mcap.write_bytes(data[:cut])
    capsys.readouterr()
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')
        assert analyze_bag_cli.main([str(bag), '--json']) == 0
    partial = json.loads(capsys.readouterr().out)
    # 60 % of the bytes hold about 60 % of the 4000 samples; nearly all must come back.
    assert 0.99 * 0.6 * 4000 * 0.95 < partial['samples'] < 4000
    out = tmp_path / 'recovered'
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')
        assert analyze_bag_cli.main([str(bag), '--recover', str(out), '--json']) == 0
    assert json.loads(capsys.readouterr().out)['samples'] == partial['samples']
    rosbags = pytest.importorskip('rosbags.rosbag2')
    with rosbags.Reader(out) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
    assert counts['/suspension/body_accel'] == partial['samples']
