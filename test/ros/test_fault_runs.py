"""Runs that go wrong: a killed recorder, a crashed controller, a diverging plant, Ctrl-C.

Every run gets its own DDS domain. The truth is what the test itself published (the
recorder tests), the inproc run of the same scenario (divergence), and /proc (orphans: any
process of ours still holding the run's ROS_DOMAIN_ID).
"""

import json
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from conftest import pids_on_domain  # noqa: E402  (the shared /proc scan)
from damper_control.bag import BagReader, BagRecoveryWarning, read_series  # noqa: E402
from damper_control.ros import msgs as ros_msgs  # noqa: E402
from damper_control.ros import transport as ros_transport  # noqa: E402
from damper_control.tools.inproc import run_inproc  # noqa: E402
from sim_plant.scenario import Scenario  # noqa: E402

ROOT = Path(ros_transport.__file__).resolve().parents[2]


def _node_pid(domain, module):
    for pid, cmd in pids_on_domain(domain):
        if module in cmd:
            return pid
    return None


def _no_orphans(domain, timeout=5.0):
    end = time.monotonic() + timeout
    while pids_on_domain(domain) and time.monotonic() < end:
        time.sleep(0.1)
    return pids_on_domain(domain)


def _env(domain):
    env = dict(os.environ, PYTHONPATH=str(ROOT), ROS_DOMAIN_ID=str(domain),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    env.setdefault('AMENT_PREFIX_PATH', sys.prefix)
    return env


# ----------------------------------------------------------------------------- recorder

_FEEDER = '''
import sys, time
import rclpy
from geometry_msgs.msg import AccelStamped
from sensor_msgs.msg import JointState
from damper_control.ros import msgs as ros_msgs
from damper_control.bag.cdr import encode_accel_stamped
rate, seconds = float(sys.argv[1]), float(sys.argv[2])
rclpy.init()
node = rclpy.create_node('feeder', start_parameter_services=False)
qos = ros_msgs.qos_profile('reliable')
ride = node.create_publisher(JointState, ros_msgs.TOPIC_RIDE_HEIGHT, qos)
cmd = node.create_publisher(JointState, ros_msgs.TOPIC_DAMPING_CMD, qos)
acc = node.create_publisher(AccelStamped, ros_msgs.TOPIC_BODY_ACCEL, qos)
lr = ros_msgs.JointLayout(('fl', 'fr', 'rl', 'rr'))
lc = ros_msgs.JointLayout(('fl', 'fr', 'rl', 'rr'), 0, 0, -1)
while min(p.get_subscription_count() for p in (ride, cmd, acc)) < 1:
    time.sleep(0.01)
time.sleep(0.3)
print('started', flush=True)
t0 = time.perf_counter()
k = 0
while True:
    now = time.perf_counter()
    if now - t0 >= seconds:
        break
    while k <= (now - t0) * rate:
        stamp = k * 1000000
        ride.publish(lr.encode(stamp, [0.0] * 4, [0.001 * k] * 4))
        cmd.publish(lc.encode(stamp, (), (), [1000.0] * 4))
        acc.publish(encode_accel_stamped(stamp, 'base_link', (0.0, 0.0, 0.01 * (k % 7)),
                                         (0.0, 0.0, 0.0)))
        k += 1
    sys.stdout.write(f'{k}\\n')
    sys.stdout.flush()
    time.sleep(0.0005)
'''


def _run_recorder(tmp_path, sig, seconds, rate=1000.0):
    """Feed ride_height, damping_cmd, body_accel at ``rate`` for ``seconds``; ``sig`` the recorder.

    The signal goes while the feed runs (SIGKILL) or after it ended (SIGINT/SIGTERM).
    Returns (bag dir, samples published before the signal, recorder exit code, its stdout).
    """
    domain = ros_transport.pick_domain_id()
    env = _env(domain)
    bag = tmp_path / 'rec'
    rec = subprocess.Popen(
        [sys.executable, '-m', 'damper_control.ros.recorder_node', '--ros-args',
         '-p', f'bag:={bag}',
         '-p', f'topics:=[{ros_msgs.TOPIC_RIDE_HEIGHT},{ros_msgs.TOPIC_DAMPING_CMD},'
         f'{ros_msgs.TOPIC_BODY_ACCEL}]'],
        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, env=env)
    feed = None
    try:
        assert json.loads(rec.stdout.readline())['event'] == 'ready'
        feed = subprocess.Popen([sys.executable, '-c', _FEEDER, str(rate), str(seconds + 1)],
                                stdout=subprocess.PIPE, text=True, env=env)
        assert feed.stdout.readline().strip() == 'started'
        t0 = time.monotonic()
        published = 0
        for line in feed.stdout:
            published = int(line)
            if time.monotonic() - t0 >= seconds:
                break
        if sig == signal.SIGKILL:
            rec.send_signal(sig)  # in the middle of the feed
            feed.kill()
        else:
            for line in feed.stdout:  # to its end: every sample it published
                published = int(line)
            feed.wait(timeout=30)
            time.sleep(0.5)
            rec.send_signal(sig)
        code = rec.wait(timeout=30)
        out = rec.stdout.read()
    finally:
        for p in (rec, feed):
            if p is not None and p.poll() is None:
                p.kill()
                p.wait()
    return bag, published, code, out


def test_a_sigkilled_recorder_leaves_99_percent_of_the_messages_readable(tmp_path):
    bag, published, code, _ = _run_recorder(tmp_path, signal.SIGKILL, 6.0)
    assert code == -signal.SIGKILL
    assert not (bag / 'metadata.yaml').exists()  # never finalized
    with pytest.warns(BagRecoveryWarning):
        s = read_series(bag)
    assert not s['complete']
    n = s['t_ns'].size, s['cmd_stamp_ns'].size, s['accel_t'].size
    # Readable: a prefix of what was sent (nothing garbled, nothing out of order).
    np.testing.assert_array_equal(s['t_ns'], np.arange(n[0]) * 1_000_000)
    np.testing.assert_allclose(s['velocity'][:, 0], 0.001 * np.arange(n[0]))
    assert sum(n) >= 0.99 * 3 * published, (n, published)
    # analyze_bag reads the cut bag; --recover rewrites it whole, every message kept.
    cli = [sys.executable, '-m', 'damper_control.cli.analyze_bag', str(bag), '--json']
    out = subprocess.run(cli, capture_output=True, text=True, env=_env(0), timeout=60)
    assert out.returncode == 0, out.stderr
    m = json.loads(out.stdout)
    assert m['samples'] == n[2] and m['samples_missing'] == 0
    out = subprocess.run(cli + ['--recover', str(tmp_path / 'recovered')], capture_output=True,
                         text=True, env=_env(0), timeout=60)
    assert out.returncode == 0 and f'recovered {sum(n)} messages' in out.stderr, out.stderr
    r = read_series(tmp_path / 'recovered')
    assert r['complete'] and (tmp_path / 'recovered' / 'metadata.yaml').is_file()
    assert r['t_ns'].size == n[0]


def test_the_recorder_finalizes_on_sigint(tmp_path):
    # SIGTERM: test_closed_loop.py::test_recorder_finalizes_the_bag_on_sigterm
    bag, published, code, out = _run_recorder(tmp_path, signal.SIGINT, 0.5)
    assert code == 0
    done = json.loads(out.strip().splitlines()[-1])
    assert done['event'] == 'done'
    s = read_series(bag)
    assert s['complete'] and (bag / 'metadata.yaml').is_file()
    assert s['t_ns'].size == s['cmd_stamp_ns'].size == s['accel_t'].size == published
    meta = BagReader(bag).metadata
    assert meta['custom_data']['recorder.unanswered_samples'] == '0'


# ------------------------------------------------------------------------------ run_ros

def test_run_ros_names_a_crashed_controller_stops_everything_and_keeps_the_bag(tmp_path):
    domain = ros_transport.pick_domain_id()
    killed = []

    def kill_controller(k, n):
        if not killed and k >= 1000:
            pid = _node_pid(domain, 'damper_control.ros.controller_node')
            os.kill(pid, signal.SIGKILL)
            killed.append(k)
    with pytest.raises(ros_transport.RosRunError) as err:
        ros_transport.run_ros(Scenario(duration=60.0), tmp_path / 'bag', timeout=120,
                              domain_id=domain, progress=kill_controller)
    msg = str(err.value)
    assert 'controller_node was killed by SIGKILL' in msg and 'finalized' in msg, msg
    assert killed
    assert _no_orphans(domain) == []
    s = read_series(tmp_path / 'bag')  # finalized up to that point
    # The recorder trails the plant by the samples still in flight when the run stops
    # (16 of 1139 once under load), so the bag holds a gapless prefix of most of them.
    assert s['complete'] and s['t_ns'].size >= killed[0] // 2
    np.testing.assert_array_equal(s['t_ns'], np.arange(s['t_ns'].size) * 1_000_000)
    assert np.all((s['command'] >= 500.0) & (s['command'] <= 2000.0))


def test_a_diverging_plant_stops_the_run_and_the_bag_holds_it_up_to_then(tmp_path):
    # An override (honoured over DDS too) and a divergence injected at t = 1 s.
    scn = Scenario(duration=3.0, seed=4, plant_overrides=(('quarter_car.sprung_mass', 350.0),))
    domain = ros_transport.pick_domain_id()
    with pytest.raises(FloatingPointError, match=r'diverged at t = 1\.001') as err:
        ros_transport.run_ros(scn, tmp_path / 'bag', timeout=120, domain_id=domain,
                              node_params={'plant': {'inject_divergence_at': 1.0}})
    assert 'finalized' in str(err.value)
    assert _no_orphans(domain) == []
    s = read_series(tmp_path / 'bag')
    assert s['complete'] and s['t_ns'].size == 1001
    ref = run_inproc(scn).result
    # Up to the divergence the run is the inproc one (so the override reached the plant).
    assert np.max(np.abs(s['accel_linear'][:, 2] - ref.body_accel[0, :1001, 0])) <= 1e-9
    custom = BagReader(tmp_path / 'bag').metadata['custom_data']
    assert custom['plant.state'] == 'diverged'
    assert custom['plant.timeouts'] == '0' and custom['plant.missed'] == '0'
    assert custom['recorder.unanswered_samples'] == '0'


def test_realtime_late_and_missed_counts_are_in_the_summary_and_the_bag(tmp_path):
    summary = ros_transport.run_ros(Scenario(strategy='passive_min', duration=1.0),
                                    tmp_path / 'rt', pace='realtime', timeout=120)
    custom = BagReader(tmp_path / 'rt').metadata['custom_data']
    assert custom['plant.samples'] == '1000' == str(summary['samples'])
    assert custom['plant.late'] == str(summary['late'])
    assert custom['plant.missed'] == str(summary['missed'])
    assert custom['plant.overruns'] == str(summary['overruns'])
    assert summary['late'] >= summary['missed'] >= 0
    # The recorder's own count of samples without an answer in the bag agrees.
    s = read_series(tmp_path / 'rt')
    unanswered = np.setdiff1d(s['t_ns'], s['cmd_stamp_ns']).size
    assert custom['recorder.unanswered_samples'] == str(unanswered)
    line = ros_transport.summary_line(summary)
    assert f'late {summary["late"]}, missed {summary["missed"]}' in line


_CTRL_C = '''
import os, signal, sys
# A runner started in the background (make test &) ignores SIGINT, and Python keeps an
# inherited SIG_IGN: restore the default so that Ctrl-C raises KeyboardInterrupt here.
signal.signal(signal.SIGINT, signal.default_int_handler)
from damper_control.ros.transport import run_ros
from sim_plant.scenario import Scenario


def children():  # live child processes of this one (not counting zombies)
    out = []
    for d in os.listdir('/proc'):
        try:
            fields = open(f'/proc/{d}/stat').read().rsplit(')', 1)[1].split()
        except (OSError, IndexError):
            continue
        if int(fields[1]) == os.getpid() and fields[0] != 'Z':
            out.append(int(d))
    return out


try:
    run_ros(Scenario(duration=60.0), sys.argv[1], domain_id=int(sys.argv[2]),
            progress=lambda k, n: print(k, flush=True))
except KeyboardInterrupt:
    # Before this process exits (PR_SET_PDEATHSIG would stop the nodes then anyway).
    print('interrupted, children left', len(children()), flush=True)
    sys.exit(130)
'''


def test_ctrl_c_stops_every_child_and_finalizes_the_bag(tmp_path):
    domain = ros_transport.pick_domain_id()
    p = subprocess.Popen([sys.executable, '-c', _CTRL_C, str(tmp_path / 'bag'), str(domain)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env=_env(domain))
    try:
        for line in p.stdout:
            if line.strip().isdigit() and int(line) >= 500:
                break
        p.send_signal(signal.SIGINT)
        out, errs = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert p.returncode == 130 and 'interrupted, children left 0' in out, errs[-2000:]
    assert _no_orphans(domain) == []
    assert read_series(tmp_path / 'bag')['complete']
