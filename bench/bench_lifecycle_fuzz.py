"""Lifecycle fuzz of controller_node, longer than the test, and the sample path beside it.

1. Random lifecycle request sequences (ids 0..255, labels valid and not) against a real node
   through its services (test/ros/test_fuzz_controller.py's ``lifecycle_sequence``: the
   answer and ``get_state`` checked against the managed-node state machine after every
   request, one sample after each, answered iff active). Prints the counts: seeds,
   requests, refused, transitions, samples, failures.
2. The 1 kHz sample path while lifecycle service calls come: bench/bench_controller.py's
   run (a controller_node process, events executor, four dampers, samples at 1 kHz)
   twice, without and with a second process calling ``change_state`` with requests not
   valid from active (refused; the node stays active), ``get_state`` and
   ``get_available_transitions`` at ``--rate`` Hz. Printed side by side: round-trip and
   callback p50/p99, dropped samples, calls answered.

Usage: ``python bench/bench_lifecycle_fuzz.py [--seeds 20] [--steps 100] [--duration 20]
[--rate 200]``.
"""

import argparse
import json
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / 'test' / 'ros'))
sys.path.insert(0, str(ROOT / 'bench'))

# Requests not valid from active (refused: the node keeps commanding), and the queries.
_CALLER = '''
import json, random, signal, sys, time
import rclpy
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetAvailableTransitions, GetState
rate = float(sys.argv[1])
stop = []
rclpy.init(signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
signal.signal(signal.SIGINT, lambda *a: stop.append(1))
node = rclpy.create_node('lifecycle_caller', start_parameter_services=False)
clients = [(node.create_client(ChangeState, '/controller_node/change_state'), ChangeState),
           (node.create_client(GetState, '/controller_node/get_state'), GetState),
           (node.create_client(GetAvailableTransitions,
                               '/controller_node/get_available_transitions'),
            GetAvailableTransitions)]
ex = rclpy.executors.SingleThreadedExecutor()
ex.add_node(node)
rng = random.Random(1)
counts = {'calls': 0, 'refused': 0, 'accepted': 0}
print('ready', flush=True)
t0 = time.monotonic()
while not stop:
    client, srv = rng.choice(clients)
    req = srv.Request()
    if srv is ChangeState:
        req.transition = Transition(id=rng.choice([1, 2, 3, 5, 6, 0, 99, 255]),
                                    label=rng.choice(['', '', 'configure', 'bogus']))
    fut = client.call_async(req)
    end = time.monotonic() + 5.0
    while not fut.done() and time.monotonic() < end and not stop:
        ex.spin_once(timeout_sec=0.01)
    if fut.done():
        counts['calls'] += 1
        if srv is ChangeState:
            counts['accepted' if fut.result().success else 'refused'] += 1
    counts['calls'] and time.sleep(max(0.0, t0 + counts['calls'] / rate - time.monotonic()))
print(json.dumps(counts), flush=True)
'''


def fuzz(seeds, steps):
    """Run the lifecycle sequences: ``-> (totals, failures)``."""
    import numpy as np
    import rclpy  # noqa: F401 (the rig's)
    from rclpy.parameter import Parameter
    import test_controller_node as tcn
    import test_fuzz_controller as fz
    totals, failures = {}, []
    for seed in range(seeds):
        rig = tcn._Rig([Parameter('autostart', value=seed % 2 == 0)])
        try:
            got = fz.lifecycle_sequence(rig, np.random.default_rng(seed), steps)
            for key, n in got.items():
                totals[key] = totals.get(key, 0) + n
        except Exception as exc:  # noqa: B902 - a failure is counted and shown, not fatal
            failures.append(f'seed {seed}: {type(exc).__name__}: {exc}')
        finally:
            rig.close()
    return totals, failures


def caller(rate):
    """Start the service caller; return ``stop() -> {'calls': n, ...}``."""
    p = subprocess.Popen([sys.executable, '-c', _CALLER, str(rate)], stdout=subprocess.PIPE,
                         text=True, env=dict(os.environ), start_new_session=True)
    assert p.stdout.readline().strip() == 'ready'

    def stop():
        p.send_signal(signal.SIGINT)
        try:
            out, _ = p.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            return {'lifecycle calls': 'caller hung'}
        c = json.loads(out.strip().splitlines()[-1])
        return {'lifecycle calls answered': c['calls'], 'change_state refused': c['refused'],
                'change_state accepted': c['accepted']}
    return stop


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--seeds', type=int, default=20)
    ap.add_argument('--steps', type=int, default=100)
    ap.add_argument('--duration', type=float, default=20.0, help='s per latency run')
    ap.add_argument('--rate', type=float, default=200.0, help='service calls per second')
    args = ap.parse_args()
    os.environ.setdefault('AMENT_PREFIX_PATH', sys.prefix)
    os.environ.setdefault('ROS_DOMAIN_ID', str(5 + os.getpid() % 90))
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    print(f'load before: {os.getloadavg()[0]:.1f}', flush=True)
    if args.seeds > 0:
        import rclpy
        t0 = time.perf_counter()
        totals, failures = fuzz(args.seeds, args.steps)
        print(f'lifecycle fuzz: {args.seeds} seeds x {args.steps} requests (+ a shutdown '
              f'and 2 after it) in {time.perf_counter() - t0:.1f} s: {totals}; '
              f'failures {len(failures)}', flush=True)
        for f in failures:
            print(f'  {f}')
        assert rclpy  # imported for the rigs
    if args.duration > 0:
        import bench_controller as bc
        rows = [bc._run('events', args.duration, 2.0),
                bc._run('events', args.duration, 2.0, during=lambda: caller(args.rate))]
        rows[0]['executor'] = 'events, no calls'
        rows[1]['executor'] = f'events, {args.rate:g} calls/s'
        keys = [k for k in rows[1] if k != 'executor']
        print(f'{"":<28}' + ''.join(f'{r["executor"]:>24}' for r in rows))
        for k in keys:
            print(f'{k:<28}' + ''.join(
                f'{(f"{r[k]:.1f}" if isinstance(r.get(k), float) else str(r.get(k, "-"))):>24}'
                for r in rows))
    print(f'load after: {os.getloadavg()[0]:.1f}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
