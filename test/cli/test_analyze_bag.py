"""analyze_bag on bags with known answers, damaged bags, and comparisons it must refuse.

Truths: ISO 2631-1 Table 3 (Wk at 4 Hz = 0.967), calculus (the jerk of A sin(2 pi f t) has
peak-to-peak 2 A 2 pi f), the t distribution's coverage (a 95 % interval covers the true
difference in 95 % of fresh draws), and what the test itself wrote into the bag.
"""

import json
import math
import os

import numpy as np
import pytest

from damper_control import bag
from damper_control.bag import cdr
from damper_control.cli import analyze_bag
from damper_control.tools import analysis
from damper_control.tools.inproc import run_inproc
from damper_control.tools.run_bag import write_run_bag
from sim_plant.scenario import Scenario

FS = 1000.0


def synthetic_bag(path, accel, command, *, names=('qc',), topics=None, custom=None):
    """Write a bag of n samples at 1 kHz: heave ``accel`` (n,), ``command`` (n, m), zero travel."""
    n = accel.shape[0]
    m = len(names)
    topics = topics or (bag.TOPIC_RIDE_HEIGHT, bag.TOPIC_DAMPING_CMD, bag.TOPIC_BODY_ACCEL)
    with bag.BagWriter(path, custom_data=custom) as w:
        for topic in topics:
            w.add_topic(topic, bag.SERIES_TOPICS[topic], 'reliable')
        for k in range(n):
            t = k * 1_000_000
            if bag.TOPIC_RIDE_HEIGHT in topics:
                w.write(bag.TOPIC_RIDE_HEIGHT, t, cdr.encode_joint_state(
                    t, 'base_link', names, np.zeros(m), np.zeros(m)))
            if bag.TOPIC_BODY_ACCEL in topics:
                w.write(bag.TOPIC_BODY_ACCEL, t, cdr.encode_accel_stamped(
                    t, 'base_link', (0.0, 0.0, accel[k]), (0.0, 0.0, 0.0)))
            if bag.TOPIC_DAMPING_CMD in topics:
                w.write(bag.TOPIC_DAMPING_CMD, t, cdr.encode_joint_state(
                    t, 'base_link', names, effort=command[k]))
    return path


def _sine(seconds=20.0, f=4.0, amp=1.0):
    t = np.arange(int(seconds * FS)) / FS
    return amp * np.sin(2 * np.pi * f * t)


def test_a_4_hz_sine_has_the_standards_weighted_rms_and_the_calculus_jerk(tmp_path):
    a = _sine()
    path = synthetic_bag(tmp_path / 'sine', a, np.full((a.size, 1), 1200.0))
    _, m = analyze_bag.bag_metrics(path, discard_s=5.0)
    assert m['weighted_rms'] == pytest.approx(0.967 / math.sqrt(2), rel=0.01)
    assert m['jerk_p2p'] == pytest.approx(2 * 2 * np.pi * 4, rel=0.01)
    assert m['rms'] == pytest.approx(1 / math.sqrt(2), rel=1e-3)
    # A constant command has no variation and never switches.
    assert m['cmd_total_variation_rate'] == 0.0
    assert m['complete'] is True and m['warnings'] == []


def test_a_stepping_command_has_its_total_variation(tmp_path):
    cmd = np.where(np.arange(2000) % 500 < 250, 500.0, 2000.0)[:, None]
    path = synthetic_bag(tmp_path / 'steps', _sine(2.0), cmd)
    _, m = analyze_bag.bag_metrics(path)
    # 7 jumps of 1500 N s/m over 1.999 s
    assert m['cmd_total_variation_rate'] == pytest.approx(7 * 1500 / 1.999)


def _run_bag(tmp_path, name, **scn):
    return write_run_bag(tmp_path / name, run_inproc(Scenario(duration=1.0, **scn)))


def test_a_bag_cut_in_half_is_reported_incomplete(tmp_path, capsys):
    path = _run_bag(tmp_path, 'cut', seed=2)
    mcap = next(path.glob('*.mcap'))
    with open(mcap, 'r+b') as f:
        f.truncate(os.path.getsize(mcap) // 2)
    assert analyze_bag.main([str(path), '--json']) == 0
    out = capsys.readouterr()
    doc = json.loads(out.out)
    assert doc['complete'] is False
    assert doc['samples'] < 1000
    assert any('of the 1000 ride_height samples' in w for w in doc['warnings'])
    assert 'cut short' in out.err and 'Traceback' not in out.err
    assert analyze_bag.main([str(path)]) == 0
    assert 'INCOMPLETE' in capsys.readouterr().out


def test_different_models_and_road_classes_are_not_compared(tmp_path, capsys):
    qc = _run_bag(tmp_path, 'qc', strategy='passive_min', seed=1)
    qc_c = _run_bag(tmp_path, 'qc_c', strategy='passive_min', seed=1, road_grade='C')
    truck = _run_bag(tmp_path, 'truck', strategy='passive_min', seed=1, model='truck')
    assert analyze_bag.main([str(qc), str(truck), str(qc_c)]) == 0
    out = capsys.readouterr().out
    assert '%' not in out.splitlines()[3] and 'n/a' in out.splitlines()[3]
    assert 'metric: Wk RMS' in out and 'model: quarter_car vs truck' in out
    assert 'road: iso D vs iso C' in out
    assert analyze_bag.main([str(qc), str(truck), '--compare', '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [g['strategy'] for g in doc['groups']] == ['c_min']
    assert len(doc['not_compared']) == 1 and 'truck' in doc['not_compared'][0]


@pytest.mark.parametrize('text', ['', 'rosbag2_bagfile_information: [1, 2\n',
                                  '{a: 1}\n', 'rosbag2_bagfile_information: 3\n'])
def test_an_empty_or_invalid_metadata_yaml_is_one_line_and_the_bag_is_read(
        tmp_path, capsys, text):
    path = _run_bag(tmp_path, 'meta', seed=3)
    (path / 'metadata.yaml').write_text(text)
    assert analyze_bag.main([str(path), '--json']) == 0
    out = capsys.readouterr()
    doc = json.loads(out.out)
    assert doc['samples'] == 1000
    assert doc['complete'] is False
    lines = [ln for ln in out.err.splitlines() if 'metadata.yaml' in ln]
    assert len(lines) == 1 and 'reading the .mcap files without it' in lines[0]
    assert 'Traceback' not in out.err and '0x' not in out.err


def test_a_missing_topic_is_named_with_the_topics_the_bag_has(tmp_path, capsys):
    path = synthetic_bag(tmp_path / 'noacc', _sine(1.0), np.full((1000, 1), 900.0),
                         topics=(bag.TOPIC_RIDE_HEIGHT, bag.TOPIC_DAMPING_CMD))
    assert analyze_bag.main([str(path)]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert 'no /suspension/body_accel messages' in err
    assert '/suspension/damping_cmd, /suspension/ride_height' in err


def test_every_use_of_a_bag_without_a_needed_topic_is_one_line_naming_it(tmp_path, capsys):
    noacc = synthetic_bag(tmp_path / 'noacc', _sine(1.0), np.full((1000, 1), 900.0),
                          topics=(bag.TOPIC_RIDE_HEIGHT, bag.TOPIC_DAMPING_CMD))
    noride = synthetic_bag(tmp_path / 'noride', _sine(1.0), np.full((1000, 1), 900.0),
                           topics=(bag.TOPIC_BODY_ACCEL, bag.TOPIC_DAMPING_CMD,
                                   bag.TOPIC_CLOCK))
    cases = [([noacc, '--plot', tmp_path / 'figs'], bag.TOPIC_BODY_ACCEL),
             ([noride, '--plot', tmp_path / 'figs'], bag.TOPIC_RIDE_HEIGHT),
             ([noacc, '--compare'], bag.TOPIC_BODY_ACCEL),
             ([noride, '--replay'], bag.TOPIC_RIDE_HEIGHT),
             ([noacc, '--replay', '--mode', 'skyhook'], bag.topics.TOPIC_BODY_MOTION)]
    for args, topic in cases:
        assert analyze_bag.main([str(a) for a in args]) == 1, args
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1, err
        assert f'no {topic} messages (it has: ' in err, err
        assert 'Traceback' not in err
    assert not (tmp_path / 'figs').exists()  # checked before any figure is drawn
    # A topic declared without a message is not one the bag has.
    assert '/clock (no messages)' in analysis.topic_missing('b', bag.BagReader(noride),
                                                            bag.TOPIC_RIDE_HEIGHT)


def test_recover_exits_0_when_the_recovery_succeeded_whatever_the_analysis_finds(
        tmp_path, capsys):
    # A bag without body acceleration: the recovery succeeds, the analysis cannot.
    path = synthetic_bag(tmp_path / 'noacc', _sine(1.0), np.full((1000, 1), 900.0),
                         topics=(bag.TOPIC_RIDE_HEIGHT, bag.TOPIC_DAMPING_CMD))
    (path / 'metadata.yaml').unlink()
    out = tmp_path / 'rec'
    assert analyze_bag.main([str(path), '--recover', str(out)]) == 0
    err = capsys.readouterr().err
    assert 'recovered 2000 messages' in err
    assert 'no /suspension/body_accel' in err and 'the recovery into' in err
    # A destination that is taken is refused before any work (exit 2, as every --out).
    assert analyze_bag.main([str(path), '--recover', str(out)]) == 2


def test_a_recovery_that_fails_part_way_leaves_no_half_bag(tmp_path, capsys, monkeypatch):
    path = _run_bag(tmp_path, 'src', seed=3)
    real = bag.BagReader.messages

    def broken(self, topics=None):
        for k, msg in enumerate(real(self, topics)):
            if k == 500:
                raise OSError('No space left on device')
            yield msg
    monkeypatch.setattr(bag.BagReader, 'messages', broken)
    out = tmp_path / 'rec'
    assert analyze_bag.main([str(path), '--recover', str(out)]) == 1
    assert 'No space left on device' in capsys.readouterr().err
    assert not out.exists()
    # Into an empty directory that was there: it stays, empty (no half bag closed in it).
    out.mkdir()
    assert analyze_bag.main([str(path), '--recover', str(out)]) == 1
    assert out.is_dir() and not any(out.iterdir())


def test_recover_exits_0_even_when_the_analysis_breaks_unexpectedly(tmp_path, capsys,
                                                                    monkeypatch):
    path = _run_bag(tmp_path, 'src', seed=3)

    def bug(*args, **kwargs):
        raise RuntimeError('a bug in the analysis')
    monkeypatch.setattr(analysis, 'bag_metrics', bug)
    out = tmp_path / 'rec'
    assert analyze_bag.main([str(path), '--recover', str(out)]) == 0
    err = capsys.readouterr().err
    assert 'analysis of' in err and 'RuntimeError: a bug in the analysis' in err
    assert f'the recovery into {out} succeeded' in err
    monkeypatch.undo()  # the recovered bag is whole
    assert json.loads(_json_of(capsys, [str(out), '--json']))['samples'] == 1000


def _json_of(capsys, args):
    capsys.readouterr()
    assert analyze_bag.main(args) == 0
    return capsys.readouterr().out


def test_the_paired_interval_covers_a_known_difference_95_percent_of_the_time():
    rng = np.random.default_rng(7)
    true_pct = -3.0
    n_seeds, trials, covered = 10, 2000, 0
    for _ in range(trials):
        ref = rng.uniform(0.8, 1.2, n_seeds)  # the road seeds differ a lot...
        # ...and each strategy run differs from its reference by a noisy -3 %
        val = ref * (1 + (true_pct + rng.normal(0, 0.5, n_seeds)) / 100)
        mean, lo, hi, n = analysis.paired_change(val, ref)
        assert n == n_seeds and lo < mean < hi
        covered += lo <= true_pct <= hi
    assert 0.93 < covered / trials < 0.97
    # Without pairing the seed-to-seed spread would swamp a 3 % change; paired it is clear.
    assert hi < 0.0


def test_compare_groups_seeds_and_reports_intervals(tmp_path, capsys):
    bags = [str(_run_bag(tmp_path, f'{s}_{seed}', strategy=s, seed=seed))
            for s in ('passive_min', 'passive_max', 'skyhook') for seed in (1, 2, 3)]
    assert analyze_bag.main(bags + ['--compare', '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['references'] == ['c_min', 'c_max']
    sky = next(g for g in doc['groups'] if g['strategy'] == 'skyhook')
    assert sky['n'] == 3 and sky['seeds'] == [1, 2, 3]
    ch = sky['changes']['c_min']['weighted_rms']
    lo, hi = ch['ci95_pct']
    assert lo < ch['mean_pct'] < hi and ch['n'] == 3
    assert analyze_bag.main(bags + ['--compare']) == 0
    out = capsys.readouterr().out
    assert 'vs c_min [95 % CI]' in out and 'skyhook' in out


def test_run_scenario_seeds_makes_a_paired_set(tmp_path, capsys):
    from damper_control.cli import run_scenario
    for strategy in ('passive_min', 'groundhook'):
        assert run_scenario.main(['--transport', 'inproc', '--strategy', strategy,
                                  '--duration', '0.5', '--seeds', '11-12',
                                  '--out', str(tmp_path / strategy)]) == 0
    bags = sorted(str(p) for p in tmp_path.glob('*/seed_*'))
    assert [p.rsplit('/', 2)[1:] for p in bags] == [
        ['groundhook', 'seed_11'], ['groundhook', 'seed_12'], ['passive_min', 'seed_11'],
        ['passive_min', 'seed_12']]
    capsys.readouterr()
    assert analyze_bag.main(bags + ['--compare', '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    gh = next(g for g in doc['groups'] if g['strategy'] == 'groundhook')
    assert gh['seeds'] == [11, 12] and gh['changes']['c_min']['weighted_rms']['n'] == 2
    for bad in ('5-3', 'x', '1,1'):
        assert run_scenario.main(['--transport', 'inproc', '--seeds', bad,
                                  '--out', str(tmp_path / 'bad')]) == 2
        assert '--seeds' in capsys.readouterr().err


def test_compare_against_ref_bags(tmp_path, capsys):
    sky = [str(_run_bag(tmp_path, f'sky_{s}', strategy='skyhook', seed=s)) for s in (1, 2)]
    gh = [str(_run_bag(tmp_path, f'gh_{s}', strategy='groundhook', seed=s)) for s in (1, 2)]
    args = sky + ['--compare', '--json']
    for g in gh:
        args += ['--ref', g]
    assert analyze_bag.main(args) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['references'] == ['groundhook']
    (entry,) = doc['groups']
    assert entry['strategy'] == 'skyhook'
    ch = entry['changes']['groundhook']['weighted_rms']
    sky_m = [analyze_bag.bag_metrics(p)[1]['weighted_rms'] for p in sky]
    gh_m = [analyze_bag.bag_metrics(p)[1]['weighted_rms'] for p in gh]
    expect = np.mean([100 * (a - b) / b for a, b in zip(sky_m, gh_m)])
    assert ch['mean_pct'] == pytest.approx(expect, rel=1e-12) and ch['n'] == 2
    # Several bags after one --ref (a shell glob) are the same references.
    assert analyze_bag.main(sky + ['--compare', '--json', '--ref'] + gh) == 0
    assert json.loads(capsys.readouterr().out) == doc
    assert analyze_bag.main(sky + ['--ref', gh[0]]) == 2  # --ref needs --compare


# ------------------------------------------------------------------ tyre load (opt-in)

def _tyre_run(tmp_path, name, *extra, model='quarter_car'):
    from damper_control.cli import run_scenario
    out = tmp_path / name
    assert run_scenario.main(['--model', model, '--strategy', 'skyhook', '--duration', '2',
                              '--seed', '4', '--transport', 'inproc', '--out', str(out),
                              *extra]) == 0
    return out


def test_tyre_load_is_opt_in_and_leaves_the_default_bag_as_it_was(tmp_path, capsys):
    plain = _tyre_run(tmp_path, 'plain')
    tyre = _tyre_run(tmp_path, 'tyre', '--record-tyre-load')
    assert bag.topics.TOPIC_TYRE_LOAD not in bag.BagReader(plain).topics

    def messages(path, drop=()):
        return [(m.topic, m.log_time_ns, m.data) for m in bag.read_messages(path)
                if m.topic not in drop]
    # Every other message is the default bag's, byte for byte, in the same order.
    assert messages(tyre, (bag.topics.TOPIC_TYRE_LOAD,)) == messages(plain)
    capsys.readouterr()
    assert analyze_bag.main([str(plain)]) == 0
    assert 'tyre load: not recorded' in capsys.readouterr().out
    assert analyze_bag.main([str(tyre)]) == 0
    assert 'tyre load RMS qc (N, dynamic)' in capsys.readouterr().out


def test_tyre_load_rms_is_the_plants_and_obeys_newtons_second_law(tmp_path, capsys):
    """Truths: the plant's own tyre load of the same run, and the momentum balance.

    For the quarter car the dynamic tyre load is the only external force on the two masses
    besides gravity (balanced by the static load): F_t = m_s a_s + m_u a_u, with a_s and
    a_u as the bag records them on other topics (body_accel, body_motion).
    """
    import yaml
    from damper_control.core import metrics
    from damper_control.core.paths import config_path
    path = _tyre_run(tmp_path, 'qc', '--record-tyre-load')
    capsys.readouterr()
    assert analyze_bag.main([str(path), '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    res = run_inproc(Scenario(strategy='skyhook', duration=2.0, seed=4)).result
    assert doc['tyre_load_rms']['qc'] == pytest.approx(
        float(metrics.rms(res.tyre_load[0, :, 0])), rel=1e-12)
    load = bag.read_joint_topic(path, bag.topics.TOPIC_TYRE_LOAD)
    motion = bag.read_joint_topic(path, bag.topics.TOPIC_BODY_MOTION)
    s = bag.read_series(path)
    cfg = yaml.safe_load(open(config_path('quarter_car.yaml')))['plant_node'][
        'ros__parameters']['quarter_car']
    a_s, a_u = s['accel_linear'][:, 2], motion.effort[:, 1]
    force = cfg['sprung_mass'] * a_s + cfg['unsprung_mass'] * a_u
    np.testing.assert_array_equal(load.stamp_ns, s['t_ns'])
    assert np.max(np.abs(load.effort[:, 0] - force)) <= 1e-9 * np.max(np.abs(force))
    assert np.max(np.abs(force)) > 100.0  # a real load, not a vacuous zero


def test_a_vehicle_configuration_records_its_tyre_load_too(tmp_path, capsys):
    """The real damper's run (stepwise) with the opt-in topic: the momentum balance holds.

    The damper force is internal to the two masses whatever its map, lag or sensors, so
    F_t = m_s a_s + m_u a_u still holds with the true accelerations the bag records.
    """
    import yaml
    from damper_control.core.paths import config_path
    cfg_file = str(config_path('quarter_car_vehicle.yaml'))
    path = _tyre_run(tmp_path, 'veh', '--record-tyre-load', '--plant-config', cfg_file)
    capsys.readouterr()
    assert analyze_bag.main([str(path), '--json']) == 0
    assert json.loads(capsys.readouterr().out)['tyre_load_rms']['qc'] > 100.0
    load = bag.read_joint_topic(path, bag.topics.TOPIC_TYRE_LOAD)
    motion = bag.read_joint_topic(path, bag.topics.TOPIC_BODY_MOTION)
    s = bag.read_series(path)
    cfg = yaml.safe_load(open(config_path('quarter_car.yaml')))['plant_node'][
        'ros__parameters']['quarter_car']
    force = cfg['sprung_mass'] * s['accel_linear'][:, 2] + cfg['unsprung_mass'] * \
        motion.effort[:, 1]
    assert np.max(np.abs(load.effort[:, 0] - force)) <= 1e-9 * np.max(np.abs(force))


def test_truck_tyre_load_rms_per_wheel_and_ros_runs_refuse_it(tmp_path, capsys):
    from damper_control.cli import run_scenario
    from damper_control.core import metrics
    path = _tyre_run(tmp_path, 'truck', '--record-tyre-load', '--json', model='truck')
    printed = json.loads(capsys.readouterr().out)['metrics']['tyre_load_rms']
    assert analyze_bag.main([str(path), '--json']) == 0
    got = json.loads(capsys.readouterr().out)['tyre_load_rms']
    assert printed == got  # run_scenario --json reports what the bag holds
    res = run_inproc(Scenario(model='truck', strategy='skyhook', duration=2.0, seed=4)).result
    want = metrics.rms(np.moveaxis(res.tyre_load[0], 1, 0))
    assert list(got) == ['w1l', 'w1r', 'w2l', 'w2r', 'w3l', 'w3r']
    np.testing.assert_allclose(list(got.values()), want, rtol=1e-12)
    assert run_scenario.main(['--record-tyre-load', '--duration', '1', '--out',
                              str(tmp_path / 'ros')]) == 2
    assert '--record-tyre-load: only with --transport inproc' in capsys.readouterr().err
    assert not (tmp_path / 'ros').exists()
