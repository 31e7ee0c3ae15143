"""run_scenario --fault: the controller's guard answers injected faults, as the bag shows.

The truths are the fault's own times and the guard's documented parameters (config/
controller.yaml: sensor_timeout 20 ms, substitute_time 5 ms, recovery_samples 10,
latch_count 3 in 10 s, failsafe_c 1250 N s/m), not the code's own numbers: a dropout
from T gets failsafe_c from the last sample before T plus sensor_timeout, a NaN corner is
substituted for 5 ms and then in failsafe until recovery_samples after its end, the third
entry latches. Over DDS the real controller_node does the same. A curve set is scheduled
through the guard as the unfaulted drive schedules it (tools.drive, its own code path), and
the opt-in tyre load obeys the momentum balance in a faulted run too.
"""

import json

import numpy as np
import pytest

from damper_control.bag import read_series
from damper_control.cli import analyze_bag, errors, run_scenario

FAULTS = ['--fault', 'dropout@2+0.1', '--fault', 'nan:qc@3+0.5', '--fault', 'range@4.5+0.02']


def _stages(capsys, bag):
    capsys.readouterr()
    assert analyze_bag.main([str(bag), '--json']) == 0
    fs = json.loads(capsys.readouterr().out)['failsafe']
    return fs['dampers']['qc']


@pytest.fixture(scope='module')
def inproc(tmp_path_factory):
    out = tmp_path_factory.mktemp('faults') / 'bag'
    argv = ['--strategy', 'curve', '--transport', 'inproc', '--duration', '6', '--out',
            str(out)] + FAULTS
    assert run_scenario.main(argv) == 0
    return out


def test_inproc_faults_go_through_the_guard_and_into_the_bag(inproc, capsys):
    s = read_series(inproc)
    t_ride = s['t_ns'] / 1e9
    # the dropout's 100 samples were never sent, so the bag has none of them
    assert t_ride.size == 6000 - 100
    assert not np.any((t_ride >= 2.0 - 1e-9) & (t_ride < 2.1 - 1e-9))
    d = _stages(capsys, inproc)
    steps = [(round(t, 3), sg) for t, sg in d['stages']]
    # dropout from 2 s: the last sample at 1.999 s, failsafe 20 ms later
    assert ('failsafe', 2.019) in [(sg, t) for t, sg in steps]
    # NaN from 3 s: substitute at once, failsafe after substitute_time 5 ms
    assert (3.0, 'substitute') in steps and (3.005, 'failsafe') in steps
    # the third entry (range at 4.5 s) within latch_window latches
    assert (4.505, 'latched') in steps and d['stage'] == 'latched' and d['entries'] == 3
    # failsafe_c while in failsafe: samples 3.005 .. 3.5 + 10 recovery, then latched to 6 s
    c = s['command'][:, 0]  # the command in force at each step (1 kHz, 6000 rows)
    assert c.size == 6000
    assert np.all(c[[3100, 3400, 5000]] == 1250.0) and np.all(c[[1000, 2500]] != 1250.0)
    assert np.all(c[2019:2100] == 1250.0)  # the watchdog's failsafe_c in the dropout


def test_the_table_says_why_a_faulted_bag_has_no_travel_rms(inproc, capsys):
    # the NaN corner's samples are in the bag as sent: their deflection RMS is not finite
    assert np.isnan(read_series(inproc)['position']).any()
    capsys.readouterr()
    assert analyze_bag.main([str(inproc)]) == 0
    out = capsys.readouterr().out
    assert 'travel RMS: not finite' in out and '--fault' in out


def test_a_fault_that_does_not_fit_is_refused_before_any_work(tmp_path, capsys):
    for bad in ('nan:fl@1+1', 'nan@99+1', 'stuck@1', 'dropout:qc@1+1'):
        rc = run_scenario.main(['--transport', 'inproc', '--duration', '4', '--fault', bad,
                                '--out', str(tmp_path / 'x')])
        assert rc == errors.EXIT_USAGE, bad
        assert 'fault' in capsys.readouterr().err
    assert not (tmp_path / 'x').exists()


@pytest.mark.slow  # three DDS processes
def test_over_dds_the_controller_node_answers_the_same_faults(tmp_path, inproc, capsys):
    out = tmp_path / 'ros'
    argv = ['--strategy', 'curve', '--transport', 'ros', '--duration', '6', '--out',
            str(out)] + FAULTS
    assert run_scenario.main(argv) == 0
    s = read_series(out)
    assert s['t_ns'].size == 6000 - 100  # the plant did not send the dropout's samples
    d = _stages(capsys, out)
    # The node reports at 1 Hz on the simulation clock: the stages it saw, and the count
    # of samples answered with failsafe_c, which equals the guard's inproc count.
    assert {'failsafe', 'latched'} <= set(d['stages_seen']) and d['stage'] == 'latched'
    assert d['entries'] == 3
    assert d['samples'] == _stages(capsys, inproc)['samples']


@pytest.mark.parametrize('route', [None, 'mixed_drive.yaml'])
def test_a_curve_set_is_scheduled_through_the_guard_as_without_the_fault(route):
    """Truth: the unfaulted drive (tools.drive's RoadScheduler loop) up to the fault."""
    from damper_control.core.faults import parse_fault
    from damper_control.core.paths import config_path
    from damper_control.tools.drive import run_scheduled
    from damper_control.tools.faulted import run_faulted
    from sim_plant.scenario import Scenario
    kw = {'route': str(config_path('routes', route))} if route else {}
    scn = Scenario(strategy='curve', curve=str(config_path('curves', 'quarter_car_set.yaml')),
                   duration=5.0, seed=3, **kw)
    faulted = run_faulted(scn, (parse_fault('nan:qc@4+0.5'),)).result.command[0, :, 0]
    plain = run_scheduled(scn)[0].result.command[0, :, 0]
    np.testing.assert_array_equal(faulted[:4000], plain[:4000])
    assert np.unique(plain[:4000]).size > 100  # the blend moves: not a constant
    assert np.all(faulted[4005:4500] == 1250.0)  # failsafe_c after substitute_time
    assert not np.all(plain[4005:4500] == 1250.0)


def test_a_faulted_curve_set_run_records_the_set_and_its_tyre_load(tmp_path, capsys):
    """Truths: the set in the bag's provenance; F_t = m_s a_s + m_u a_u (the plant's)."""
    import yaml
    from damper_control.bag import BagReader, read_joint_topic, topics
    from damper_control.core.paths import config_path
    out = tmp_path / 'set'
    cset = str(config_path('curves', 'quarter_car_set.yaml'))
    assert run_scenario.main(['--strategy', 'curve', '--curve', cset,
                              '--transport', 'inproc', '--duration', '4', '--seed', '2',
                              '--record-tyre-load', '--fault', 'nan:qc@2+0.5',
                              '--out', str(out)]) == 0
    capsys.readouterr()
    assert analyze_bag.main([str(out)]) == 0
    text = capsys.readouterr().out
    assert 'curve set ' in text and 'tyre load RMS qc' in text
    assert 'substitute from 2.000 s, failsafe from 2.005 s' in text
    assert topics.TOPIC_TYRE_LOAD in BagReader(out).topics
    load = read_joint_topic(out, topics.TOPIC_TYRE_LOAD)
    motion = read_joint_topic(out, topics.TOPIC_BODY_MOTION)
    s = read_series(out)
    cfg = yaml.safe_load(open(config_path('quarter_car.yaml')))['plant_node'][
        'ros__parameters']['quarter_car']
    force = cfg['sprung_mass'] * s['accel_linear'][:, 2] + cfg['unsprung_mass'] * \
        motion.effort[:, 1]
    np.testing.assert_array_equal(load.stamp_ns, s['t_ns'])
    assert np.max(np.abs(load.effort[:, 0] - force)) <= 1e-9 * np.max(np.abs(force))
    assert np.max(np.abs(force)) > 100.0


@pytest.mark.slow  # three DDS processes
def test_over_dds_a_faulted_curve_set_commands_what_the_inproc_guard_commands(tmp_path):
    """Truth: the real controller_node's scheduler and guard, against the inproc run's.

    At every sample stamp the same command (the DDS bag also holds the watchdog's repeats,
    on the stamps of samples too: docs/faults.md says why the bags differ).
    """
    from damper_control.core.paths import config_path
    cset = str(config_path('curves', 'quarter_car_set.yaml'))
    bags = {}
    for transport in ('inproc', 'ros'):
        bags[transport] = tmp_path / transport
        assert run_scenario.main(['--strategy', 'curve', '--curve', cset, '--transport',
                                  transport, '--duration', '3', '--seed', '2', '--fault',
                                  'nan:qc@1.5+0.3', '--out', str(bags[transport])]) == 0
    a, b = read_series(bags['inproc']), read_series(bags['ros'])
    sa, sb = a['cmd_stamp_ns'], b['cmd_stamp_ns']
    assert sa.size == 3000 and np.array_equal(np.unique(sb), np.unique(np.concatenate([sa, sb])))
    for k in range(0, 3000, 7):  # each sample's answer is among the DDS bag's at its stamp
        got = b['command'][sb == sa[k], 0]
        assert a['command'][k, 0] in got, (k, a['command'][k, 0], got)
    assert np.unique(a['command'][:1500, 0]).size > 100  # the set's blend, not a constant
