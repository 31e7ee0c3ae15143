"""The closed loop over DDS: three processes, a bag, the same series as inproc.

The truth is :func:`damper_control.tools.inproc.run_inproc` (the batched kernel in this process)
on the same scenario and seed. Every run gets its own free ROS_DOMAIN_ID from run_ros.
DDS runs are short (20 s simulated for the no-loss claim, 3 s otherwise) to keep this file
well under a minute on the shared 2-core machine.
"""

import json
import os
from pathlib import Path
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from conftest import pids_on_domain  # noqa: E402  (the shared /proc scan)
from damper_control.bag import BagReader, read_series  # noqa: E402
from damper_control.ros import msgs as ros_msgs  # noqa: E402
from damper_control.ros import transport as ros_transport  # noqa: E402
from damper_control.tools.inproc import run_inproc  # noqa: E402
from sim_plant.scenario import Scenario  # noqa: E402


@pytest.fixture(scope='module')
def curve_20s(tmp_path_factory):
    scn = Scenario(strategy='curve', duration=20.0, seed=7)
    out = tmp_path_factory.mktemp('ros') / 'curve_20s'
    ticks = []
    summary = ros_transport.run_ros(scn, out, progress=lambda k, n: ticks.append((k, n)),
                                    timeout=240)
    return scn, out, summary, ticks


def test_lockstep_over_dds_equals_inproc(curve_20s):
    scn, out, summary, _ = curve_20s
    ref = run_inproc(scn).result
    s = read_series(out)
    n = ref.t.size
    assert s['complete']
    assert s['accel_linear'].shape == (n, 3)
    assert np.max(np.abs(s['accel_linear'][:, 2] - ref.body_accel[0, :, 0])) <= 1e-9
    assert np.array_equal(s['command'], ref.command[0])
    assert np.max(np.abs(s['velocity'] - ref.v_d[0])) <= 1e-12
    np.testing.assert_array_equal(s['t_ns'], np.round(np.arange(n) * scn.with_defaults(
        0.001).dt * 1e9).astype(np.int64))


def test_a_20_s_lockstep_run_loses_no_sample(curve_20s):
    scn, out, summary, ticks = curve_20s
    n = int(round(scn.duration / 0.001))
    assert summary['samples'] == n and summary['timeouts'] == 0
    assert summary['commands'] == n
    s = read_series(out)
    # Every sample exactly one command: the command stamps are the sample stamps, once each.
    assert np.array_equal(s['cmd_stamp_ns'], s['t_ns'])
    assert np.unique(s['cmd_stamp_ns']).size == n
    for topic in (ros_msgs.TOPIC_RIDE_HEIGHT, ros_msgs.TOPIC_DAMPING_CMD,
                  ros_msgs.TOPIC_BODY_ACCEL, ros_msgs.TOPIC_BODY_MOTION, ros_msgs.TOPIC_CLOCK):
        assert summary['recorded'][topic] == n, topic
    assert summary['recorded'][ros_msgs.TOPIC_DIAGNOSTICS] >= 2
    assert ticks and ticks[-1] == (n, n)
    assert all(a[0] <= b[0] for a, b in zip(ticks, ticks[1:]))


def test_every_recorded_message_is_byte_identical_to_the_inproc_bag(curve_20s, tmp_path):
    from damper_control.tools.run_bag import write_run_bag
    scn, out, _, _ = curve_20s
    write_run_bag(tmp_path / 'inproc', run_inproc(scn))

    def messages(bag):
        return [(m.topic, m.log_time_ns, m.data) for m in BagReader(bag).messages()
                if m.topic != ros_msgs.TOPIC_DIAGNOSTICS]
    ros, inproc = messages(out), messages(tmp_path / 'inproc')
    assert len(ros) == len(inproc) == 5 * 20000
    bad = next((i for i, (a, b) in enumerate(zip(ros, inproc)) if a != b), None)
    assert bad is None, (ros[bad][:2], inproc[bad][:2])


def test_the_dds_bag_gives_each_dampers_failsafe_time_from_diagnostics(curve_20s):
    from damper_control.tools.analysis import bag_metrics
    _, out, summary, _ = curve_20s
    fs = bag_metrics(out)[1]['failsafe']
    # A clean run: the controller's per-damper status says ok (stale before the first
    # sample), no failsafe sample.
    seen = fs['dampers']['qc'].pop('stages_seen')
    assert set(seen) <= {'stale', 'ok'} and 'ok' in seen
    # The stages over time: each change once, in time order, ending in ok.
    steps = fs['dampers']['qc'].pop('stages')
    assert [sg for _, sg in steps][-1] == 'ok' and {sg for _, sg in steps} == set(seen)
    assert [t for t, _ in steps] == sorted(t for t, _ in steps)
    assert fs['dampers'] == {'qc': {'time_s': 0.0, 'samples': 0, 'entries': 0, 'stage': 'ok'}}
    assert 0.0 < fs['report_t_s'] <= 20.0


def test_provenance_keys_are_the_same_in_inproc_and_dds_bags(curve_20s, tmp_path):
    from damper_control.tools.run_bag import write_run_bag
    scn, out, _, _ = curve_20s
    ros = BagReader(out).metadata['custom_data']
    inproc = BagReader(write_run_bag(tmp_path / 'inproc', run_inproc(scn))).metadata[
        'custom_data']
    ours = {k: v for k, v in ros.items() if k.startswith('damper_control.')}
    assert set(ours) == set(inproc) | {'damper_control.pace'}
    assert ours['damper_control.pace'] == 'lockstep'
    for key in inproc:
        if key != 'damper_control.transport':
            assert ours[key] == inproc[key], key
    assert (ours['damper_control.transport'], inproc['damper_control.transport']) == (
        'ros', 'inproc')


def test_bag_is_rosbag2_mcap_in_stamp_order_with_sim_time_log_times(curve_20s):
    _, out, summary, _ = curve_20s
    reader = BagReader(out)
    meta = reader.metadata
    assert meta['storage_identifier'] == 'mcap' and reader.metadata_source == 'metadata.yaml'
    assert meta['custom_data']['damper_control.transport'] == 'ros'
    assert set(reader.topics) == {t for t, _ in ros_msgs.RUN_TOPICS}
    last = -1
    order = 0
    for msg in reader.messages():
        if msg.topic != ros_msgs.TOPIC_DIAGNOSTICS:
            assert msg.log_time_ns == ros_msgs.stamp_of(msg.data)
        assert msg.log_time_ns >= last
        last = msg.log_time_ns
        order += 1
    assert order == meta['message_count']
    assert summary['recorder']['out_of_order'] == 0


def test_body_mode_pairs_body_motion_by_stamp_and_equals_inproc(tmp_path):
    scn = Scenario(strategy='sh_add', duration=3.0, seed=2)
    summary = ros_transport.run_ros(scn, tmp_path / 'bag', timeout=120)
    ref = run_inproc(scn).result
    s = read_series(tmp_path / 'bag')
    assert summary['timeouts'] == 0
    assert np.max(np.abs(s['accel_linear'][:, 2] - ref.body_accel[0, :, 0])) <= 1e-9
    assert np.array_equal(s['command'], ref.command[0])
    assert summary['controller']['body_stale'] == '0'


def test_clipped_lq_over_dds_is_byte_identical_to_inproc_and_to_its_replay(tmp_path):
    # The clipped-LQ law keeps a Kalman filter per damper: the node runs it in its guard,
    # inproc runs the guard sample by sample, a replay of the DDS bag feeds the guard the
    # recorded messages; all three give the same commands, bit for bit. Noisy ride-height
    # sensors: the filter's inputs differ from the plant's states, as on a vehicle.
    from damper_control.tools import replay
    from damper_control.tools.run_bag import write_run_bag
    scn = Scenario(strategy='clipped_lq', duration=3.0, seed=2, plant_overrides=(
        ('quarter_car.velocity_noise_std', 0.002), ('quarter_car.position_noise_std', 2e-4)))
    summary = ros_transport.run_ros(scn, tmp_path / 'ros', timeout=180)
    assert summary['timeouts'] == 0 and summary['controller']['body_stale'] == '0'
    ros = _messages(tmp_path / 'ros')
    inproc = _messages(write_run_bag(tmp_path / 'inproc', run_inproc(scn)))
    assert len(ros) == len(inproc) == 5 * 3000
    bad = next((i for i, (a, b) in enumerate(zip(ros, inproc)) if a != b), None)
    assert bad is None, (ros[bad][:2], inproc[bad][:2])
    res = replay.replay_bag(tmp_path / 'ros')
    assert res.paired == 3000 and res.unpaired_recorded == res.unpaired_replayed == 0
    assert res.max_command_diff == 0.0
    assert replay.replay_bag(tmp_path / 'ros', mode='sh_add').max_command_diff > 100.0
    cmd = read_series(tmp_path / 'ros')['command']
    assert 0.05 < np.mean(cmd == 500.0) < 0.95  # it switches


def test_truck_skyhook_over_dds_equals_inproc(tmp_path):
    # Four cabin dampers, six wheels on two tracks: the same nodes, the model from config.
    scn = Scenario(model='truck', strategy='skyhook', duration=2.0, seed=3)
    summary = ros_transport.run_ros(scn, tmp_path / 'truck', timeout=180)
    ref = run_inproc(scn).result
    s = read_series(tmp_path / 'truck')
    assert summary['timeouts'] == 0 and summary['samples'] == 2000
    assert list(s['names']) == ['cab_fl', 'cab_fr', 'cab_rl', 'cab_rr']
    assert np.max(np.abs(s['accel_linear'][:, 2] - ref.body_accel[0, :, 0])) <= 1e-9
    assert np.max(np.abs(s['accel_angular'][:, :2] - ref.body_accel[0, :, 1:])) <= 1e-9
    assert np.array_equal(s['command'], ref.command[0])
    # Byte for byte the inproc bag too: both record what the law saw, summed alike.
    from damper_control.tools.run_bag import write_run_bag

    def messages(path):
        return [(m.topic, m.log_time_ns, m.data) for m in BagReader(path).messages()
                if m.topic != ros_msgs.TOPIC_DIAGNOSTICS]
    ros = messages(tmp_path / 'truck')
    inproc = messages(write_run_bag(tmp_path / 'inproc', run_inproc(scn)))
    assert len(ros) == len(inproc) == 5 * 2000
    bad = next((i for i, (a, b) in enumerate(zip(ros, inproc)) if a != b), None)
    assert bad is None, (ros[bad][:2], inproc[bad][:2])


def test_realtime_pace_keeps_the_wall_clock(tmp_path):
    scn = Scenario(strategy='passive_min', duration=1.0)
    summary = ros_transport.run_ros(scn, tmp_path / 'rt', pace='realtime', timeout=120)
    assert summary['samples'] == 1000
    assert summary['loop_time'] >= 0.99
    # Late answers are counted, not fatal. How many depends on the machine's load (744 of
    # 1000 were seen with both cores busy), so only the bookkeeping is checked here; the
    # latency itself is measured in bench/bench_controller.py.
    assert 0 <= summary['late'] <= summary['samples']
    assert summary['recorded'][ros_msgs.TOPIC_RIDE_HEIGHT] == 1000


def test_run_scenario_prints_the_dds_counts(tmp_path, capsys):
    from damper_control.cli import run_scenario as run_scenario_cli
    out = tmp_path / 'cli'
    assert run_scenario_cli.main(['--strategy', 'passive_min', '--duration', '1',
                                  '--out', str(out)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith('lockstep run over DDS: 1000 samples, 1000 commands; '
                               'lockstep timeouts 0, late 0, missed 0, overruns 0; wall ')
    assert lines[1].startswith('passive_min: weighted RMS ') and str(out) in lines[1]


def _our_node_pids(domain):
    return [pid for pid, cmd in pids_on_domain(domain) if '_node' in cmd]


def test_a_timeout_stops_every_process(tmp_path):
    domain = ros_transport.pick_domain_id()
    with pytest.raises(ros_transport.RosRunTimeout, match='timeout'):
        ros_transport.run_ros(Scenario(duration=50.0), tmp_path / 'bag', timeout=4.0,
                              domain_id=domain)
    assert _our_node_pids(domain) == []


def test_pick_domain_id_skips_a_domain_in_use():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        d = next(d for d in ros_transport.DOMAIN_RANGE if not ros_transport.domain_in_use(d))
        s.bind(('0.0.0.0', 7410 + 250 * d))
        assert ros_transport.domain_in_use(d)
    finally:
        s.close()
    assert not ros_transport.domain_in_use(d)


def test_recorder_finalizes_the_bag_on_sigterm(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(Path(ros_transport.__file__).resolve().parents[2]))
    env['ROS_DOMAIN_ID'] = str(ros_transport.pick_domain_id())
    bag = tmp_path / 'rec'
    p = subprocess.Popen([sys.executable, '-m', 'damper_control.ros.recorder_node', '--ros-args',
                          '-p', f'bag:={bag}'], stdout=subprocess.PIPE, text=True, env=env)
    try:
        assert json.loads(p.stdout.readline())['event'] == 'ready'
        code = ('import rclpy, time\n'
                'from sensor_msgs.msg import JointState\n'
                'from damper_control.ros import msgs as ros_msgs\n'
                'rclpy.init(); n = rclpy.create_node("feeder")\n'
                'pub = n.create_publisher(JointState, ros_msgs.TOPIC_RIDE_HEIGHT,'
                ' ros_msgs.qos_profile("reliable"))\n'
                'lay = ros_msgs.JointLayout(("qc",))\n'
                'while pub.get_subscription_count() < 1: time.sleep(0.02)\n'
                'for k in range(200): pub.publish(lay.encode(k * 1000000, [0.0], [0.1 * k]))\n'
                'pub.wait_for_all_acked(rclpy.duration.Duration(seconds=5))\n')
        subprocess.run([sys.executable, '-c', code], env=env, timeout=60, check=True)
        p.send_signal(signal.SIGTERM)
        assert p.wait(timeout=20) == 0
        done = json.loads(p.stdout.readline())
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert done['event'] == 'done'
    assert done['counts'][ros_msgs.TOPIC_RIDE_HEIGHT] == 200
    s = read_series(bag)
    assert s['complete'] and (bag / 'metadata.yaml').is_file()
    np.testing.assert_allclose(s['velocity'][:, 0], 0.1 * np.arange(200))


def test_plant_stops_on_divergence_with_a_clear_error():
    from rclpy.parameter import Parameter

    from damper_control.ros.plant_node import PlantNode
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = None
    try:
        node = PlantNode(context=ctx, parameter_overrides=[
            Parameter('duration', value=0.05),
            Parameter('wait_ride_height_subscribers', value=0),
            Parameter('pace', value='realtime')])
        node.stepper.x[:] = [5e3, 0.0, 0.0, 0.0]  # an absurd state: 5 km of travel
        ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        t0 = time.monotonic()
        with pytest.raises(FloatingPointError, match='diverged at t = 0.001'):
            node.run(ex, ros_msgs.StopFlag(signals=()))
        assert node.summary()['state'] == 'diverged'
        assert time.monotonic() - t0 < 10
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.shutdown(context=ctx)


def test_a_late_diagnostics_message_keeps_the_bag_in_log_time_order(tmp_path):
    # Its publisher's clock lags the streams: logged at the time already written, with its
    # own header stamp kept in the message.
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.parameter import Parameter
    from rclpy.serialization import serialize_message
    from damper_control.ros.recorder_node import RecorderNode
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = RecorderNode(context=ctx, parameter_overrides=[
            Parameter('bag', value=str(tmp_path / 'bag')), Parameter('flush_period', value=0.0),
            Parameter('topics', value=[ros_msgs.TOPIC_RIDE_HEIGHT, ros_msgs.TOPIC_DIAGNOSTICS])])
        ride = node._callback(ros_msgs.TOPIC_RIDE_HEIGHT)
        diag = node._callback(ros_msgs.TOPIC_DIAGNOSTICS)
        for k in (1, 2):
            ride(serialize_message(ros_msgs.joint_state_msg(k * 10**9, ('qc',), [0.0], [0.0])))
        late = DiagnosticArray()
        late.header.stamp.sec, late.header.stamp.nanosec = 0, 500_000_000
        diag(serialize_message(late))
        summary = node.close()
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)
    assert (summary['retimed'], summary['out_of_order']) == (1, 0)
    msgs = list(BagReader(tmp_path / 'bag').messages())
    assert [m.log_time_ns for m in msgs] == [10**9, 2 * 10**9, 2 * 10**9]
    assert msgs[-1].topic == ros_msgs.TOPIC_DIAGNOSTICS
    assert ros_msgs.stamp_of(msgs[-1].data) == 500_000_000


def _messages(bag):
    """Every message of a bag but the diagnostics: (topic, log time, bytes)."""
    return [(m.topic, m.log_time_ns, m.data) for m in BagReader(bag).messages()
            if m.topic != ros_msgs.TOPIC_DIAGNOSTICS]


def test_a_curve_set_on_a_route_over_dds_is_byte_identical_to_inproc(tmp_path):
    """The quarter car set scheduled over DDS: speed from /vehicle/twist, same bag as inproc.

    The truth is drive.run_scheduled (the scheduler in this process, the route's speed);
    the route (E at 30 km/h, then B at 90) makes the scheduler switch classes inproc (twice
    with the shipped set and its rise window), so equal commands mean an equal schedule,
    switch for switch.
    """
    from damper_control.tools.run_bag import write_run_bag
    from damper_control.core.paths import config_path
    from damper_control.tools import drive
    path = tmp_path / 'e_then_b.yaml'
    path.write_text('route: {segments: [{grade: E, speed_kmh: 30, duration_s: 6}, '
                    '{grade: B, speed_kmh: 90, duration_s: 6}]}\n')
    scn = Scenario(strategy='curve', curve=str(config_path('curves', 'quarter_car_set.yaml')),
                   route=str(path), seed=3)
    summary = ros_transport.run_ros(scn, tmp_path / 'ros', timeout=300)
    run, trace = drive.run_scheduled(scn)
    write_run_bag(tmp_path / 'inproc', run)
    ros, inproc = _messages(tmp_path / 'ros'), _messages(tmp_path / 'inproc')
    assert summary['timeouts'] == 0
    assert len(ros) == len(inproc) == 5 * 12000
    bad = next((i for i, (a, b) in enumerate(zip(ros, inproc)) if a != b), None)
    assert bad is None, (ros[bad][:2], inproc[bad][:2])
    assert trace.switches >= 2  # into E's class, then down to B's: a schedule that moved
    assert int(summary['controller']['road_switches']) == trace.switches


def test_vehicle_configuration_over_dds_is_byte_identical_to_inproc(tmp_path):
    # The real damper (map, valve lag and delay), a position-only ADC ride-height sensor and
    # noisy accelerometers: every recorded message equals the inproc bag's, the valve
    # currents on /suspension/damper_current included.
    from damper_control.tools.run_bag import write_run_bag
    from damper_control.core.paths import config_path
    scn = Scenario(strategy='skyhook', duration=2.0, seed=5,
                   plant_config=str(config_path('quarter_car_vehicle.yaml')))
    summary = ros_transport.run_ros(scn, tmp_path / 'ros', timeout=180)
    assert summary['timeouts'] == 0
    write_run_bag(tmp_path / 'inproc', run_inproc(scn))
    ros, inproc = _messages(tmp_path / 'ros'), _messages(tmp_path / 'inproc')
    assert len(ros) == len(inproc) == 6 * 2000
    assert sum(t == ros_msgs.TOPIC_DAMPER_CURRENT for t, _, _ in ros) == 2000
    bad = next((i for i, (a, b) in enumerate(zip(ros, inproc)) if a != b), None)
    assert bad is None, (ros[bad][:2], inproc[bad][:2])
