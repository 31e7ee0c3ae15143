"""Peak resident memory of analyze_bag on a long bag: 10 min, 4 dampers, 1 kHz.

Writes a synthetic bag (600 000 samples of ride_height, damping_cmd, body_accel, body_motion
and /clock: 3 million messages, and a controller's /diagnostics at 1 Hz with its per-damper
stages, as a DDS run records them), then runs ``analyze_bag --json`` on it, and on a 10 s bag
of the same layout as the baseline (the interpreter, numpy, scipy and the tool itself), each
in a fresh process; prints their peak RSS (ru_maxrss of the child) and wall time. The issue's
bound: under 300 MB for the 10-minute bag. ``--minutes`` changes the length; ``--replay``
measures ``analyze_bag --replay`` as well; ``--tyre-load`` adds the opt-in tyre load topic
(4 tyres at 1 kHz).
"""

import argparse
import json
import os
from pathlib import Path
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

from damper_control import bag
from damper_control.bag import cdr, topics

DAMPERS = ('fl', 'fr', 'rl', 'rr')


def _diagnostics(k, fs):
    """Return a controller_node /diagnostics message of sample k (rclpy serializes it)."""
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    from rclpy.serialization import serialize_message
    msg = DiagnosticArray()
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(int(k * 1e9 / fs), 10 ** 9)
    msg.status = [DiagnosticStatus(name='controller_node: damper control', values=[
        KeyValue(key='samples_handled', value=str(k))])] + [DiagnosticStatus(
            name=f'controller_node: damper {d}', message='ok', values=[
                KeyValue(key='stage', value='ok'), KeyValue(key='failsafe_entries', value='0'),
                KeyValue(key='failsafe_samples', value='0')]) for d in DAMPERS]
    return serialize_message(msg)


def write_bag(path, seconds, fs=1000, tyre_load=False):
    """Write a run-like bag of ``seconds`` at ``fs`` Hz (a passive run at c_min)."""
    n = int(seconds * fs)
    rng = np.random.default_rng(1)
    m = len(DAMPERS)
    custom = {'damper_control.c_limits': json.dumps([500.0, 2000.0]),
              'damper_control.law': json.dumps({'mode': 'passive', 'passive_c': 500.0}),
              'damper_control.model': 'synthetic'}
    ride = cdr.JointStateEncoder(topics.FRAME_ID, DAMPERS)
    cmd = cdr.JointStateEncoder(topics.FRAME_ID, DAMPERS, n_position=0, n_velocity=0,
                                n_effort=m)
    motion = cdr.JointStateEncoder(topics.FRAME_ID, topics.body_motion_names(DAMPERS),
                                   n_position=0, n_effort=2 * m)
    c = np.full(m, 500.0)
    with bag.BagWriter(path, custom_data=custom) as w:
        for topic, msg_type in topics.RUN_TOPICS:
            w.add_topic(topic, msg_type, 'reliable')
        if tyre_load:
            tyre = cdr.JointStateEncoder(topics.FRAME_ID, DAMPERS, n_position=0, n_velocity=0,
                                         n_effort=m)
            w.add_topic(topics.TOPIC_TYRE_LOAD, topics.JOINT_STATE, 'sensor')
        block = 10000
        for k0 in range(0, n, block):
            kk = np.arange(k0, min(n, k0 + block))
            pos = 0.01 * rng.standard_normal((kk.size, m))
            vel = 0.1 * rng.standard_normal((kk.size, m))
            bv = rng.standard_normal((kk.size, 2 * m))
            acc = rng.standard_normal((kk.size, 3))
            for i, k in enumerate(kk):
                t = int(k) * 1_000_000
                w.write(topics.TOPIC_CLOCK, t, cdr.encode_clock(t))
                w.write(topics.TOPIC_RIDE_HEIGHT, t, ride.encode(t, pos[i], vel[i]))
                w.write(topics.TOPIC_BODY_MOTION, t, motion.encode(t, (), bv[i], bv[i]))
                w.write(topics.TOPIC_BODY_ACCEL, t, cdr.encode_accel_stamped(
                    t, topics.FRAME_ID, (0.0, 0.0, acc[i, 0]), (acc[i, 1], acc[i, 2], 0.0)))
                w.write(topics.TOPIC_DAMPING_CMD, t, cmd.encode(t, (), (), c))
                if tyre_load:
                    w.write(topics.TOPIC_TYRE_LOAD, t, tyre.encode(t, (), (), 1e3 * bv[i, :m]))
                if k % fs == fs - 1:
                    w.write(topics.TOPIC_DIAGNOSTICS, t, _diagnostics(int(k), fs))
    return path


def measure(args):
    """Run analyze_bag ``args`` in a child: ``-> (peak RSS MB, wall s, exit code)``."""
    t0 = time.perf_counter()
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    p = subprocess.run([sys.executable, '-m', 'damper_control.cli.analyze_bag', *args],
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    if p.returncode:
        print(p.stderr, file=sys.stderr)
    # ru_maxrss of children is the largest child so far: run the small case first.
    return max(rss, before) / 1024.0, time.perf_counter() - t0, p.returncode


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--minutes', type=float, default=10.0)
    ap.add_argument('--replay', action='store_true')
    ap.add_argument('--tyre-load', action='store_true')
    a = ap.parse_args()
    os.environ.setdefault('AMENT_PREFIX_PATH', sys.prefix)
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        small = write_bag(Path(d) / 'small', 10.0, tyre_load=a.tyre_load)
        big = write_bag(Path(d) / 'big', a.minutes * 60.0, tyre_load=a.tyre_load)
        size = sum(f.stat().st_size for f in big.iterdir()) / 2**20
        extra = ' + tyre load' if a.tyre_load else ''
        print(f'wrote {a.minutes:g} min x {len(DAMPERS)} dampers at 1 kHz{extra}: {size:.0f} '
              f'MiB in {time.perf_counter() - t0:.0f} s; load average {os.getloadavg()[0]:.1f}')
        cases = [('analyze_bag --json, 10 s bag (baseline)', [str(small), '--json']),
                 (f'analyze_bag --json, {a.minutes:g} min bag', [str(big), '--json'])]
        if a.replay:
            cases.append((f'analyze_bag --replay, {a.minutes:g} min bag',
                          [str(big), '--replay', '--json']))
        print(f'{"case":<44} {"peak RSS (MB)":>14} {"wall (s)":>9}')
        for label, args in cases:
            rss, wall, code = measure(args)
            tail = '' if code == 0 else f'  exit {code}'
            print(f'{label:<44} {rss:>14.0f} {wall:>9.1f}{tail}')
        print(f'bound (issue 10): 10 min bag under 300 MB; load average '
              f'{os.getloadavg()[0]:.1f}')


if __name__ == '__main__':
    main()
