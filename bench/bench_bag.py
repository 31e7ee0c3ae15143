"""Benchmark the CDR codecs (us per message) and bag write/read throughput.

Run: ``.venv/bin/python bench/bench_bag.py`` (``make bench`` runs every bench). Prints the
best of a few repeats; on a shared machine expect noise of a factor ~2.
"""

import os
from pathlib import Path
import sys
import tempfile
import time
import timeit

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
os.environ.setdefault('AMENT_PREFIX_PATH', sys.prefix)

from damper_control import bag  # noqa: E402
from damper_control.bag import cdr as mc  # noqa: E402

NAMES = ('fl', 'fr', 'rl', 'rr')


def per_call_us(fn, number=20_000, repeat=5):
    """Return the best time of one call of ``fn`` in microseconds."""
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number * 1e6


def bench_codecs():
    """Print us per encode/decode of the project's messages (4 dampers)."""
    rng = np.random.default_rng(0)
    pos, vel = rng.normal(size=4), rng.normal(size=4)
    lin, ang = rng.normal(size=3), rng.normal(size=3)
    enc = mc.JointStateEncoder('base_link', NAMES)
    js = mc.encode_joint_state(123_456_789, 'base_link', NAMES, pos, vel)
    acc = mc.encode_accel_stamped(123_456_789, 'base_link', lin, ang)
    clock = mc.encode_clock(123_456_789)
    cases = [
        ('encode_joint_state', lambda: mc.encode_joint_state(123_456_789, 'base_link', NAMES,
                                                             pos, vel)),
        ('JointStateEncoder.encode', lambda: enc.encode(123_456_789, pos, vel)),
        ('decode_joint_state', lambda: mc.decode_joint_state(js)),
        ('encode_accel_stamped', lambda: mc.encode_accel_stamped(123_456_789, 'base_link',
                                                                 lin, ang)),
        ('decode_accel_stamped', lambda: mc.decode_accel_stamped(acc)),
        ('encode_clock', lambda: mc.encode_clock(123_456_789)),
        ('decode_clock', lambda: mc.decode_clock(clock)),
    ]
    try:  # the reference, if rclpy is installed
        from rclpy.serialization import deserialize_message, serialize_message
        from sensor_msgs.msg import JointState
        msg = deserialize_message(js, JointState)
        cases += [('rclpy serialize JointState', lambda: serialize_message(msg)),
                  ('rclpy deserialize JointState', lambda: deserialize_message(js, JointState))]
    except ImportError:
        pass
    for name, fn in cases:
        print(f'{name:32s} {per_call_us(fn):7.2f} us')
    many = [js] * 50_000
    t0 = time.perf_counter()
    mc.decode_joint_state_batch(many)
    print(f'{"decode_joint_state_batch":32s} {(time.perf_counter() - t0) / len(many) * 1e6:7.2f}'
          ' us per message (50 000)')


def bench_bag(n_steps=50_000):
    """Write, then read, a bag of 3 topics x ``n_steps`` messages (a 50 s run at 1 kHz)."""
    rng = np.random.default_rng(1)
    ride = mc.JointStateEncoder('base_link', NAMES)
    cmd = mc.JointStateEncoder('base_link', NAMES, n_position=0, n_velocity=0, n_effort=4)
    pos, vel, c = rng.normal(size=(3, n_steps, 4))
    lin = rng.normal(size=(n_steps, 3))
    datas = []
    for k in range(n_steps):
        t = k * 1_000_000
        datas.append((bag.TOPIC_RIDE_HEIGHT, t, ride.encode(t, pos[k], vel[k])))
        datas.append((bag.TOPIC_DAMPING_CMD, t, cmd.encode(t, (), (), c[k])))
        datas.append((bag.TOPIC_BODY_ACCEL, t, mc.encode_accel_stamped(t, 'base_link',
                                                                       lin[k], lin[k])))
    with tempfile.TemporaryDirectory() as tmp:
        best = float('inf')
        for i in range(3):
            out = Path(tmp) / f'b{i}'
            t0 = time.perf_counter()
            with bag.BagWriter(out) as w:
                for topic in (bag.TOPIC_RIDE_HEIGHT, bag.TOPIC_DAMPING_CMD, bag.TOPIC_BODY_ACCEL):
                    w.add_topic(topic, bag.SERIES_TOPICS[topic])
                for topic, t, data in datas:
                    w.write(topic, t, data)
            best = min(best, time.perf_counter() - t0)
        size = (out / f'{out.name}_0.mcap').stat().st_size
        print(f'BagWriter: {len(datas)} messages in {best:.3f} s '
              f'({len(datas) / best / 1e3:.0f} k msg/s, {size / 1e6:.1f} MB)')
        t0 = time.perf_counter()
        n = sum(1 for _ in bag.read_messages(out))
        dt = time.perf_counter() - t0
        print(f'read_messages: {n} messages in {dt:.3f} s ({n / dt / 1e3:.0f} k msg/s)')
        t0 = time.perf_counter()
        bag.read_series(out)
        print(f'read_series: {time.perf_counter() - t0:.3f} s')


if __name__ == '__main__':
    bench_codecs()
    bench_bag()
