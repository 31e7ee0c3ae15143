"""analyze_bag --replay: recorded runs reproduce their commands, other curves their values.

The truth is what the run recorded (the simulation kernel's commands, computed inside the
closed loop, not by the replay), and for another curve numpy.interp of its breakpoints
clipped to its limits.
"""

import json
from pathlib import Path
import shutil

import numpy as np
import pytest
import yaml

from damper_control import bag
from damper_control.cli import analyze_bag
from damper_control.tools import replay
from damper_control.tools.inproc import run_inproc
from damper_control.tools.run_bag import write_run_bag
from sim_plant.scenario import default_curve_path, Scenario

STRATEGIES = ('curve', 'passive_min', 'passive_max', 'skyhook', 'add', 'sh_add',
              'groundhook')


def _bag(tmp_path, name, **scn):
    run = run_inproc(Scenario(duration=1.0, seed=7, **scn))
    return write_run_bag(tmp_path / name, run)


@pytest.mark.parametrize('strategy', STRATEGIES)
def test_replay_of_a_recorded_run_reproduces_its_commands(tmp_path, strategy):
    path = _bag(tmp_path, strategy, strategy=strategy)
    res = replay.replay_bag(path)
    series = bag.read_series(path)
    assert res.paired == series['command'].shape[0] == 1000
    assert res.unpaired_recorded == res.unpaired_replayed == 0
    assert res.max_command_diff <= 1e-12
    np.testing.assert_array_equal(res.stamps, series['cmd_stamp_ns'])
    # A replay through another law is not the recording (the comparison can fail).
    other = 'skyhook' if strategy != 'skyhook' else 'groundhook'
    assert replay.replay_bag(path, mode=other).max_command_diff > 100.0


def test_a_clipped_lq_bag_replays_its_commands_exactly(tmp_path):
    # A law with a state (its Kalman filter): the replay runs it from rest on the recorded
    # deflection, v_d and body acceleration, as the run did.
    path = _bag(tmp_path, 'lq', strategy='clipped_lq')
    res = replay.replay_bag(path)
    assert res.paired == 1000 and res.unpaired_recorded == res.unpaired_replayed == 0
    assert res.max_command_diff == 0.0
    assert replay.replay_bag(path, mode='sh_add').max_command_diff > 100.0


@pytest.mark.parametrize('strategy', STRATEGIES)
def test_truck_bags_replay_their_commands_exactly(tmp_path, strategy):
    # Four cabin dampers whose v_d sums many state terms: the bag records v_d (and the body
    # motion) as the kernel summed it for the law, so the replay gives the very same bits.
    path = _bag(tmp_path, strategy, strategy=strategy, model='truck')
    res = replay.replay_bag(path)
    assert res.names == ('cab_fl', 'cab_fr', 'cab_rl', 'cab_rr')
    assert res.paired == 1000 and res.unpaired_recorded == res.unpaired_replayed == 0
    assert res.max_command_diff == 0.0
    assert res.failsafe_entries == 0


def _curve_copy(tmp_path, name, scale=None):
    doc = yaml.safe_load(Path(default_curve_path('quarter_car')).read_text())
    cur = doc['controller_node']['ros__parameters']['curve']
    if scale is not None:
        cur['coefficients'] = [float(np.clip(c * scale, 500.0, 2000.0))
                               for c in cur['coefficients']]
    out = tmp_path / name
    out.write_text(yaml.safe_dump(doc))
    return out, np.array(cur['velocities']), np.array(cur['coefficients'])


def test_a_curve_file_changed_after_recording(tmp_path):
    path_a, _, _ = _curve_copy(tmp_path, 'a.yaml')
    keep = tmp_path / 'a_as_recorded.yaml'
    shutil.copy(path_a, keep)
    rec = _bag(tmp_path, 'run', strategy='curve', curve=str(path_a))
    assert replay.replay_bag(rec).max_command_diff <= 1e-12
    # The file is edited after the recording: the replay says so, and differs.
    _, v_b, c_b = _curve_copy(tmp_path, 'a.yaml', scale=0.8)
    res = replay.replay_bag(rec)
    assert any('changed since the recording' in n for n in res.notes)
    assert res.max_command_diff > 1.0
    # The replayed commands are the new curve's values on the recorded v_d.
    v = bag.read_series(rec)['velocity'][:, 0]
    np.testing.assert_allclose(res.commands[:, 0], np.clip(np.interp(v, v_b, c_b), 500, 2000),
                               rtol=0, atol=1e-9)
    # The curve as it was recorded reproduces the run.
    assert replay.replay_bag(rec, curve_file=keep).max_command_diff <= 1e-12


def test_cli_json_and_the_replay_bag(tmp_path, capsys):
    rec = _bag(tmp_path, 'run', strategy='skyhook')
    out = tmp_path / 'replayed'
    assert analyze_bag.main([str(rec), '--replay', '--json', '--out', str(out)]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['max_command_diff'] == 0.0
    assert doc['commands'] == 1000
    assert doc['failsafe_entries'] == 0
    series = bag.read_series(rec)
    got = [bag.cdr.decode_joint_state(m.data) for m in bag.read_messages(
        out, [bag.topics.TOPIC_REPLAY_CMD])]
    assert len(got) == 1000
    np.testing.assert_array_equal([g.effort for g in got], series['command'])
    # Every recorded message is in the replay bag too.
    n_src = sum(1 for _ in bag.read_messages(rec))
    assert sum(1 for _ in bag.read_messages(out)) == n_src + 1000
    # An existing --out is refused before any work (exit 2), and left as it was.
    before = sorted(p.name for p in out.iterdir())
    assert analyze_bag.main([str(rec), '--replay', '--out', str(out)]) == 2
    assert 'already exists' in capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == before


def test_a_failed_replay_leaves_no_half_bag(tmp_path, capsys):
    rec = _bag(tmp_path, 'run', strategy='curve')
    bad = tmp_path / 'bad.yaml'
    bad.write_text('controller_node:\n  ros__parameters:\n    c_min: 500.0\n    c_max: 2000.0\n'
                   '    curve: {form: multipoint, velocities: [0.1, 0.0], '
                   'coefficients: [600.0, 700.0]}\n')
    out = tmp_path / 'replayed'
    assert analyze_bag.main([str(rec), '--replay', '--curve', str(bad), '--out',
                             str(out)]) == 1
    err = capsys.readouterr().err
    assert 'strictly increasing' in err and 'Traceback' not in err
    assert not out.exists()


def test_replay_options_without_replay_are_a_usage_error(tmp_path, capsys):
    assert analyze_bag.main([str(tmp_path), '--curve', 'x.yaml']) == 2
    assert '--curve needs --replay' in capsys.readouterr().err


def test_pairing_by_stamp():
    a_t = np.array([1, 2, 2, 3, 5])
    a = np.array([[1.0], [2.0], [2.5], [3.0], [5.0]])
    b_t = np.array([2, 1, 2, 4])
    b = np.array([[2.0], [1.5], [3.0], [4.0]])
    diff, paired, ua, ub = replay.compare_commands(a_t, a, b_t, b)
    # pairs: (1: 1.0 vs 1.5), (2#0: 2.0 vs 2.0), (2#1: 2.5 vs 3.0)
    assert (paired, ua, ub) == (3, 2, 1)
    assert diff == 0.5


# ------------------------------------------------------------------ --resimulate

def test_resimulate_drives_the_recorded_road_again(tmp_path, capsys):
    rec = _bag(tmp_path, 'run', strategy='curve')
    sky = _bag(tmp_path, 'sky', strategy='skyhook')  # the same road (seed 7) under skyhook
    assert analyze_bag.main([str(rec), '--resimulate', '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['resimulated']['weighted_rms'] == doc['recorded']['weighted_rms']
    assert doc['change_pct']['weighted_rms'] == 0.0
    out = tmp_path / 'again'
    assert analyze_bag.main([str(rec), '--resimulate', '--mode', 'skyhook', '--json',
                             '--out', str(out)]) == 0
    doc = json.loads(capsys.readouterr().out)
    np.testing.assert_array_equal(bag.read_series(out)['command'],
                                  bag.read_series(sky)['command'])
    assert doc['resimulated']['weighted_rms'] == analyze_bag.bag_metrics(sky)[1][
        'weighted_rms'] != doc['recorded']['weighted_rms']


def test_resimulate_says_when_a_bag_is_not_from_the_simulator(tmp_path, capsys):
    rec = _bag(tmp_path, 'run', strategy='curve')
    meta = rec / 'metadata.yaml'
    doc = yaml.safe_load(meta.read_text())
    del doc['rosbag2_bagfile_information']['custom_data']['damper_control.scenario']
    meta.write_text(yaml.safe_dump(doc))
    assert analyze_bag.main([str(rec), '--resimulate']) == 1
    err = capsys.readouterr().err
    assert 'did not come from the simulator' in err and len(err.splitlines()) == 1


# ------------------------------------------------------------------ a run with faults

def _node_recording(tmp_path, corrupt, diagnostics_every=0):
    """Record controller_node's answers to a clean run's damaged ride heights.

    ``corrupt(k, pos, vel, stamp, msgs)`` damages sample k in place and returns its stamp;
    the node runs in this process. ``-> (bag, node status)``. ``diagnostics_every``:
    publish the node's /diagnostics every that many samples and at the end (as its timer
    would), into the bag (0: none). The status dict holds ``failsafe_entries`` and the
    per-damper ``failsafe_samples`` of the node itself.
    """
    rclpy = pytest.importorskip('rclpy')
    from rclpy.parameter import Parameter
    from rclpy.serialization import serialize_message
    from damper_control.bag import BagWriter, cdr
    from damper_control.ros import controller_node as cn
    src = _bag(tmp_path, 'clean', strategy='curve')
    meta = bag.BagReader(src).metadata
    msgs = [m for m in bag.read_messages(src, [bag.TOPIC_RIDE_HEIGHT])]
    accel = [m.data for m in bag.read_messages(src, [bag.TOPIC_BODY_ACCEL])]
    fed = []
    for k, m in enumerate(msgs):
        s = cdr.decode_joint_state(m.data)
        pos, vel, stamp = s.position.copy(), s.velocity.copy(), s.stamp_ns
        stamp = corrupt(k, pos, vel, stamp, msgs)
        fed.append((m.log_time_ns, cdr.encode_joint_state(stamp, s.frame_id, s.names, pos,
                                                          vel)))
    ctx = rclpy.Context()
    rclpy.init(context=ctx)

    class Pub:
        def __init__(self):
            self.sent = []

        def publish(self, data):
            self.sent.append(data if isinstance(data, bytes) else serialize_message(data))

        def get_subscription_count(self):
            return 1

    try:
        node = cn.ControllerNode(context=ctx, parameter_overrides=[
            Parameter('dampers', value=['qc'])])
        node._cmd_pub, node._diag_pub = Pub(), Pub()
        rec = tmp_path / 'faulty'
        with BagWriter(rec, custom_data=meta['custom_data']) as w:
            w.add_topic(bag.TOPIC_RIDE_HEIGHT, bag.JOINT_STATE, 'sensor')
            w.add_topic(bag.TOPIC_DAMPING_CMD, bag.JOINT_STATE, 'reliable')
            w.add_topic(bag.TOPIC_BODY_ACCEL, bag.ACCEL_STAMPED, 'sensor')
            w.add_topic(bag.topics.TOPIC_DIAGNOSTICS, bag.topics.DIAGNOSTIC_ARRAY, 'reliable')
            for k, (t, data) in enumerate(fed):
                w.write(bag.TOPIC_RIDE_HEIGHT, t, data)
                w.write(bag.TOPIC_BODY_ACCEL, t, accel[k])
                node._on_ride(data)
                if diagnostics_every and (k % diagnostics_every == diagnostics_every - 1
                                          or k == len(fed) - 1):
                    node.publish_diagnostics()
                for topic, pub in ((bag.TOPIC_DAMPING_CMD, node._cmd_pub),
                                   (bag.topics.TOPIC_DIAGNOSTICS, node._diag_pub)):
                    for out in pub.sent:
                        w.write(topic, t, out)
                    pub.sent.clear()
        status = {'failsafe_entries': int(node.status()['failsafe_entries']),
                  'failsafe_samples': int(node._guard.failsafe_samples[0])}
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)
    return rec, status


def test_a_run_with_injected_faults_replays_the_nodes_commands_and_failsafes(tmp_path):
    """Replay the node's answers to damaged samples: NaN, out of range, a repeated stamp.

    The truth: controller_node itself, in this process as test_faults runs it.
    """
    def corrupt(k, pos, vel, stamp, msgs):
        if 200 <= k < 205 or 640 <= k < 650:
            vel[0] = float('nan')
        elif k == 400:
            vel[0] = 7.0                      # beyond max_velocity
        elif k == 600:
            pos[0] = 0.8                      # beyond max_deflection
        elif k == 700:
            return bag.cdr.decode_joint_state(msgs[699].data).stamp_ns  # a repeated stamp
        return stamp
    rec, node = _node_recording(tmp_path, corrupt)
    recorded = bag.read_series(rec)
    assert np.sum(recorded['command'][:, 0] == 1250.0) >= 10  # the node did go to failsafe
    assert node['failsafe_entries'] >= 1
    res = replay.replay_bag(rec)
    assert res.paired == recorded['command'].shape[0] and res.unpaired_replayed == 0
    assert res.max_command_diff <= 1e-12
    assert res.failsafe_entries == node['failsafe_entries']
    # per damper: the samples the node answered with failsafe_c (the recording's count)
    assert res.failsafe_samples == {'qc': node['failsafe_samples']}


def test_failsafe_time_of_a_run_with_injected_faults(tmp_path, capsys):
    """Two sensor faults of known length; the failsafe time follows from docs/faults.md.

    A damper invalid for L samples at 1 kHz is substituted while its last valid sample is at
    most substitute_time (5 ms) old, so in failsafe for the other L - 5 samples, and the
    recovery answers recovery_samples (10) valid samples more with failsafe_c: L + 5
    samples. Faults of 30 and 12 samples: 35 + 17 = 52 ms in 2 entries.
    """
    def corrupt(k, pos, vel, stamp, msgs):
        if 300 <= k < 330 or 600 <= k < 612:
            vel[0] = float('nan')
        return stamp
    rec, node = _node_recording(tmp_path, corrupt, diagnostics_every=100)
    capsys.readouterr()  # the node's status lines
    assert analyze_bag.main([str(rec), '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    fs = doc['failsafe']['dampers']['qc']
    assert fs['samples'] == 52 == node['failsafe_samples']
    assert fs['time_s'] == pytest.approx(0.052, abs=1e-12)
    assert fs['entries'] == 2 and fs['stage'] == 'ok'
    assert doc['failsafe']['report_t_s'] == pytest.approx(0.999)
    assert analyze_bag.main([str(rec)]) == 0
    out = capsys.readouterr().out
    assert 'failsafe time qc (s, 2 entries, now ok)' in out and '0.052' in out
    # A clean run recorded the same way has none.
    clean, _ = _node_recording(tmp_path / 'c', lambda k, p, v, s, m: s, diagnostics_every=100)
    capsys.readouterr()
    assert analyze_bag.main([str(clean), '--json']) == 0
    assert json.loads(capsys.readouterr().out)['failsafe']['dampers']['qc']['time_s'] == 0.0


def test_a_vehicle_configuration_bag_replays_its_commands_and_valve_currents(tmp_path):
    # A real damper, a position-only ADC sensor, noisy accelerometers: the guard replayed
    # on the recorded (quantized) positions reproduces the coefficients and, through the
    # map of the bag's plant_config, the recorded damper_current exactly.
    from damper_control.core.paths import config_path
    cfg = str(config_path('quarter_car_vehicle.yaml'))
    path = _bag(tmp_path, 'vehicle', strategy='skyhook', plant_config=cfg)
    res = replay.replay_bag(path)
    assert res.paired == 1000 and res.max_command_diff == 0.0
    assert res.currents.shape == (1000, 1) and res.max_current_diff == 0.0
    assert any('valve currents' in n for n in res.notes)
    assert res.to_json()['max_current_diff'] == 0.0
    # Another law's currents are not the recording's (the comparison can fail).
    assert replay.replay_bag(path, mode='passive').max_current_diff > 0.05
