"""Bench controller_node: four dampers in one message at 1 kHz, both rclpy executors.

For each executor (SingleThreadedExecutor, rclpy.experimental.EventsExecutor) the same run:
a controller_node process (curve mode, dampers fl/fr/rl/rr, its default sensor QoS) on a
fresh ROS_DOMAIN_ID; this process sends ride_height samples on the wall clock at 1 kHz for
``--duration`` s (default 60, after 2 s of warm-up) and receives the commands. Printed side
by side:

- callback p50/p99: receive-to-publish inside the controller's callback (its own ring of
  latencies, reported at exit), target p99 <= 200 us;
- round trip p50/p99: publish of the sample to arrival of its command here, target
  p99 <= 1 ms;
- CPU: the controller process (utime + stime from /proc) over the measured interval, % of
  one core, target <= 30 %;
- dropped: samples without a command at the end (target 0), and stop: whether SIGINT ends
  the process within 10 s;
- a probe of the failure reported for EventsExecutor: a node blocked in ``executor.spin()``
  (as ``rclpy.spin`` does) echoing 100 messages, then SIGTERM. The package's nodes never
  block in the executor (``spin_once(timeout_sec=0.1)`` loops, own signal handling).

``--modes curve,sh_add,clipped_lq`` runs each law in turn (one column each; default curve):
a body mode (skyhook, add, sh_add, groundhook, clipped_lq) also gets a body_motion
message (body velocities and accelerations) before each ride_height sample, as the plant
sends them; ride height then carries a deflection too (the clipped-LQ filter reads it).

Usage: ``python bench/bench_controller.py [--duration 60] [--executors single,events]
[--modes curve] [--before DIR]``; ``--before`` runs the controller of another checkout
first, in the same call (columns ``<executor> (before)``).
"""

import argparse
import json
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from damper_control.core.laws import NEEDS_BODY  # noqa: E402
from damper_control.ros import msgs as ros_msgs  # noqa: E402
from damper_control.ros import transport as ros_transport  # noqa: E402

DAMPERS = ('fl', 'fr', 'rl', 'rr')
RATE = 1000.0


def _cpu_seconds(pid):
    fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def _run(executor, duration, warmup, extra=(), root=ROOT, during=None, mode='curve'):
    """One run of law ``mode``: ``during()`` (optional) starts something beside the samples.

    ``during`` is called before the first sample (its start-up is no pause of the 1 kHz
    stream) and returns a ``stop() -> dict``, called when the samples end; its dict joins
    the result.
    """
    domain = ros_transport.pick_domain_id()
    env = ros_transport._env(domain)
    env['PYTHONPATH'] = str(root)
    os.environ['ROS_DOMAIN_ID'] = str(domain)
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    # cwd too: ``python -m`` puts it on sys.path before PYTHONPATH.
    ctrl = subprocess.Popen(
        [sys.executable, '-m', 'damper_control.ros.controller_node', '--executor', executor,
         '--ros-args', '--log-level', 'warn', '-p', f'dampers:=[{",".join(DAMPERS)}]',
         '-p', f'mode:={mode}'] + [a for kv in extra for a in ('-p', kv)],
        stdout=subprocess.PIPE, text=True, env=env, cwd=str(root), start_new_session=True)
    import rclpy
    from sensor_msgs.msg import JointState
    rclpy.init()
    node = rclpy.create_node('bench_sender', start_parameter_services=False)
    ex = None
    try:
        assert json.loads(ctrl.stdout.readline())['event'] == 'ready'
        pub = node.create_publisher(JointState, ros_msgs.TOPIC_RIDE_HEIGHT,
                                    ros_msgs.qos_profile('reliable'))
        body_pub = node.create_publisher(JointState, ros_msgs.TOPIC_BODY_MOTION,
                                         ros_msgs.qos_profile('reliable'))
        n_total = int((warmup + duration) * RATE)
        n_warm = int(warmup * RATE)
        sent = np.zeros(n_total, dtype=np.int64)
        got = np.zeros(n_total, dtype=np.int64)
        cmd = ros_msgs.JointLayout(DAMPERS, 0, 0, -1)

        def on_cmd(data):
            r = cmd.unpack(data)
            if r is not None:
                k = r[0] // 1_000_000
                if 0 <= k < n_total and got[k] == 0:
                    got[k] = time.perf_counter_ns()
        node.create_subscription(JointState, ros_msgs.TOPIC_DAMPING_CMD, on_cmd,
                                 ros_msgs.qos_profile('reliable'), raw=True)
        ex = ros_msgs.make_executor('events')
        ex.add_node(node)
        end = time.monotonic() + 20
        body = NEEDS_BODY[mode]
        while pub.get_subscription_count() < 1 or node.count_publishers(
                ros_msgs.TOPIC_DAMPING_CMD) < 1 or (body and body_pub.get_subscription_count()
                                                    < 1):
            assert time.monotonic() < end, 'controller did not match'
            ex.spin_once(timeout_sec=0.05)
        time.sleep(0.5)
        ros_msgs.settle_heap()
        ride = ros_msgs.JointLayout(DAMPERS)
        rng = np.random.default_rng(0)
        v = rng.uniform(-0.4, 0.4, (n_total, len(DAMPERS)))
        pos = [0.0] * len(DAMPERS)
        if body:
            motion = ros_msgs.JointLayout(ros_msgs.body_motion_names(DAMPERS), 0, -1, -1)
            bv = rng.uniform(-0.3, 0.3, (n_total, 2 * len(DAMPERS)))
            ba = rng.uniform(-5.0, 5.0, (n_total, 2 * len(DAMPERS)))
            p = rng.uniform(-0.02, 0.02, (n_total, len(DAMPERS)))
        stop_during = during() if during is not None else None
        t0 = time.perf_counter()
        cpu0 = None
        for k in range(n_total):
            if k == n_warm:
                cpu0, w0 = _cpu_seconds(ctrl.pid), time.perf_counter()
            deadline = t0 + k / RATE
            while True:
                rem = deadline - time.perf_counter()
                if rem <= 0:
                    break
                ex.spin_once(timeout_sec=rem)
            sent[k] = time.perf_counter_ns()
            if body:
                body_pub.publish(motion.encode(k * 1_000_000, (), bv[k].tolist(),
                                               ba[k].tolist()))
                pos = p[k].tolist()
            pub.publish(ride.encode(k * 1_000_000, pos, v[k].tolist()))
        cpu1, w1 = _cpu_seconds(ctrl.pid), time.perf_counter()
        beside = stop_during() if stop_during is not None else {}
        end = time.monotonic() + 1.0
        while time.monotonic() < end:
            ex.spin_once(timeout_sec=0.05)
        ctrl.send_signal(signal.SIGINT)
        t_sig = time.monotonic()
        try:
            ctrl.wait(timeout=10)
            stop = f'{time.monotonic() - t_sig:.2f} s'
        except subprocess.TimeoutExpired:
            stop = 'IGNORED SIGINT'
        done = {}
        for line in ctrl.stdout:
            ev = json.loads(line) if line.startswith('{') else {}
            if ev.get('event') == 'done':
                done = ev
        meas = slice(n_warm, n_total)
        ok = got[meas] > 0
        rtt = (got[meas][ok] - sent[meas][ok]) * 1e-3
        return {
            'executor': (executor if root == ROOT else f'{executor} (before)') + (
                f' {mode}' if mode != 'curve' else ''),
            'samples': int(n_total - n_warm),
            'callback p50 us': float(done.get('callback_latency_p50_us', 'nan')),
            'callback p99 us': float(done.get('callback_latency_p99_us', 'nan')),
            'round trip p50 us': float(np.percentile(rtt, 50)) if rtt.size else float('nan'),
            'round trip p99 us': float(np.percentile(rtt, 99)) if rtt.size else float('nan'),
            'CPU % of a core': 100.0 * (cpu1 - cpu0) / (w1 - w0),
            'dropped': int((~ok).sum()),
            'handled (node)': int(done.get('samples_handled', -1)),
            'stop on SIGINT': stop,
            **beside,
        }
    finally:
        ros_msgs.shutdown_executor(ex)
        node.destroy_node()
        rclpy.shutdown()
        if ctrl.poll() is None:
            os.killpg(ctrl.pid, signal.SIGKILL)
            ctrl.wait()


# An echo node that spins the way rclpy.spin does: executor.spin(), rclpy's own signal
# handling. The nodes of this package never block in the executor: they call
# spin_once(timeout_sec=0.1) in a loop with their own SIGINT/SIGTERM handling.
_PROBE = '''
import sys, rclpy
from rclpy.executors import ExternalShutdownException
from sensor_msgs.msg import JointState
from damper_control.ros import msgs as ros_msgs
rclpy.init()
node = rclpy.create_node('spin_probe')
pub = node.create_publisher(JointState, '/probe/out', ros_msgs.qos_profile('reliable'))
node.create_subscription(JointState, '/probe/in', pub.publish, ros_msgs.qos_profile('reliable'),
                         raw=True)
ex = ros_msgs.make_executor(sys.argv[1])
ex.add_node(node)
print('spinning', flush=True)
try:
    ex.spin()
except (KeyboardInterrupt, ExternalShutdownException):
    pass
'''


def _probe_blocking_spin(executor, n=100):
    """Echo ``n`` messages through a node blocked in executor.spin(); then SIGTERM it."""
    import rclpy
    from sensor_msgs.msg import JointState
    domain = ros_transport.pick_domain_id()
    env = ros_transport._env(domain)
    os.environ['ROS_DOMAIN_ID'] = str(domain)
    p = subprocess.Popen([sys.executable, '-c', _PROBE, executor], stdout=subprocess.PIPE,
                         stderr=subprocess.DEVNULL, text=True, env=env, start_new_session=True)
    rclpy.init()
    node = rclpy.create_node('probe_sender', start_parameter_services=False)
    got = []
    ex = None
    try:
        p.stdout.readline()
        pub = node.create_publisher(JointState, '/probe/in', ros_msgs.qos_profile('reliable'))
        node.create_subscription(JointState, '/probe/out', got.append,
                                 ros_msgs.qos_profile('reliable'), raw=True)
        ex = ros_msgs.make_executor('events')
        ex.add_node(node)
        end = time.monotonic() + 10
        while pub.get_subscription_count() < 1 and time.monotonic() < end:
            ex.spin_once(timeout_sec=0.05)
        lay = ros_msgs.JointLayout(DAMPERS)
        for k in range(n):
            pub.publish(lay.encode(k, [0.0] * 4, [0.0] * 4))
            ex.spin_once(timeout_sec=0.002)
        end = time.monotonic() + 2
        while len(got) < n and time.monotonic() < end:
            ex.spin_once(timeout_sec=0.05)
        p.send_signal(signal.SIGTERM)
        try:
            p.wait(timeout=5)
            term = 'stops'
        except subprocess.TimeoutExpired:
            term = 'IGNORED (killed)'
        return f'{len(got)}/{n} echoed, SIGTERM {term}'
    finally:
        ros_msgs.shutdown_executor(ex)
        node.destroy_node()
        rclpy.shutdown()
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()


def main():
    """Run the bench for each executor and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--duration', type=float, default=60.0, help='measured seconds (60)')
    ap.add_argument('--warmup', type=float, default=2.0)
    ap.add_argument('--executors', default='single,events')
    ap.add_argument('--modes', default='curve', help='laws, one run each (curve)')
    ap.add_argument('-p', dest='params', action='append', default=[],
                    help='extra controller parameter NAME:=VALUE (e.g. qos:=reliable)')
    ap.add_argument('--before', default='', help='also run the controller of this checkout '
                    '(e.g. git archive main | tar -x -C DIR) first: before/after side by side')
    args = ap.parse_args()
    os.environ.setdefault('AMENT_PREFIX_PATH', sys.prefix)
    roots = ([Path(args.before).resolve()] if args.before else []) + [ROOT]
    rows = [_run(e, args.duration, args.warmup, args.params, root, mode=mode)
            for e in args.executors.split(',') for root in roots
            for mode in args.modes.split(',')]
    for r in rows:
        r['blocking spin() probe'] = _probe_blocking_spin(r['executor'].split()[0])
    print(f'controller_node, {len(DAMPERS)} dampers per message, {RATE:g} Hz for '
          f'{args.duration:g} s, {" ".join(args.params) or "default parameters"} '
          f'(load average {os.getloadavg()[0]:.2f})')
    width = max(len(k) for k in rows[0])
    print(' ' * width + ''.join(f'{r["executor"]:>22s}' for r in rows))
    for key in rows[0]:
        if key == 'executor':
            continue
        if key == 'blocking spin() probe':
            continue
        cells = ''.join(f'{r[key]:>22.1f}' if isinstance(r[key], float) else
                        f'{str(r[key]):>22s}' for r in rows)
        print(f'{key:<{width}s}{cells}')
    for r in rows:
        print(f'blocking executor.spin() + rclpy signal handling, {r["executor"]}: '
              f'{r["blocking spin() probe"]}')
    print('targets: callback p99 <= 200 us, round trip p99 <= 1000 us, CPU <= 30 %, 0 dropped')


if __name__ == '__main__':
    main()
