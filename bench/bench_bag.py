"""Benchmark the CDR codecs (us per message), bag writers side by side, and read throughput.

Run: ``.venv/bin/python bench/bench_bag.py`` (``make bench`` runs every bench). Prints the
best of a few repeats; on a shared machine expect noise of a factor ~2.

The writer table runs the recorder's workload (a 1 kHz run: /clock, ride_height,
body_motion, body_accel and damping_cmd per sample, 4 dampers, a flush every 50 samples =
the recorder's 50 ms flush period of simulated time) through four writers in one run:
this package's ``BagWriter``, ``mcap.writer.Writer`` (uncompressed chunks, the same chunk
size, ``flush()``), rosbags' rosbag2 writer (MCAP storage; it has no flush) and rclpy's
``serialize_message`` of the same messages (the cost a recorder pays before any writer).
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


def _workload(n_steps):
    """Return ``[(topic, msg_type, t_ns, bytes)]`` of a 1 kHz run of ``n_steps`` samples."""
    from damper_control.bag import topics
    rng = np.random.default_rng(2)
    ride = mc.JointStateEncoder('base_link', NAMES)
    motion = mc.JointStateEncoder('base_link', topics.body_motion_names(NAMES), n_position=0,
                                  n_effort=8)
    cmd = mc.JointStateEncoder('base_link', NAMES, n_position=0, n_velocity=0, n_effort=4)
    x = rng.normal(size=(n_steps, 30))
    out = []
    for k in range(n_steps):
        t = k * 1_000_000
        out += [(topics.TOPIC_CLOCK, topics.CLOCK, t, mc.encode_clock(t)),
                (topics.TOPIC_RIDE_HEIGHT, topics.JOINT_STATE, t,
                 ride.encode(t, x[k, :4], x[k, 4:8])),
                (topics.TOPIC_BODY_MOTION, topics.JOINT_STATE, t,
                 motion.encode(t, (), x[k, 8:16], x[k, 16:24])),
                (topics.TOPIC_BODY_ACCEL, topics.ACCEL_STAMPED, t,
                 mc.encode_accel_stamped(t, 'base_link', x[k, 24:27], x[k, 27:30])),
                (topics.TOPIC_DAMPING_CMD, topics.JOINT_STATE, t,
                 cmd.encode(t, (), (), x[k, :4]))]
    return out


class _OurWriter:
    name = 'damper_control BagWriter'

    def __init__(self, path, types):
        self.w = bag.BagWriter(path)
        for topic, msg_type in types.items():
            self.w.add_topic(topic, msg_type)

    def write(self, topic, t, data):
        self.w.write(topic, t, data)

    def flush(self):
        self.w.flush()

    def close(self):
        self.w.close()


class _McapLibWriter:
    name = 'mcap.writer.Writer'

    def __init__(self, path, types):
        from mcap.writer import CompressionType, Writer
        path.mkdir()
        self.f = open(path / 'x.mcap', 'wb')
        self.w = Writer(self.f, chunk_size=256 * 1024, compression=CompressionType.NONE)
        self.w.start('ros2', 'bench')
        self.ids = {}
        for topic, msg_type in types.items():
            sid = self.w.register_schema(msg_type, 'ros2msg',
                                         bag.message_definition(msg_type).encode())
            self.ids[topic] = self.w.register_channel(
                topic, 'cdr', sid, {'offered_qos_profiles': '', 'topic_type_hash': ''})
        self.seq = 0

    def write(self, topic, t, data):
        self.w.add_message(self.ids[topic], t, data, t, 0)

    def flush(self):
        self.w.flush()

    def close(self):
        self.w.finish()
        self.f.close()


class _RosbagsWriter:
    name = 'rosbags rosbag2 Writer (mcap)'

    def __init__(self, path, types):
        from rosbags.rosbag2 import StoragePlugin, Writer
        from rosbags.typesys import get_typestore, Stores
        store = get_typestore(Stores.ROS2_JAZZY)
        self.w = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
        self.w.open()
        self.conns = {t: self.w.add_connection(t, m, typestore=store)
                      for t, m in types.items()}

    def write(self, topic, t, data):
        self.w.write(self.conns[topic], t, data)

    def flush(self):
        pass  # no flush in its API: what a killed process loses is unbounded

    def close(self):
        self.w.close()


def bench_writers(n_steps=20_000, flush_every=50, repeat=3):
    """Print events/s and flush latency of each writer on the recorder's workload."""
    work = _workload(n_steps)
    types = {topic: msg_type for topic, msg_type, _, _ in work[:5]}
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for cls in (_OurWriter, _McapLibWriter, _RosbagsWriter):
            best, flushes = float('inf'), []
            for i in range(repeat):
                path = Path(tmp) / f'{cls.__name__}{i}'
                t0 = time.perf_counter()
                w = cls(path, types)
                lat = []
                for j, (topic, _, t, data) in enumerate(work):
                    w.write(topic, t, data)
                    if (j + 1) % (5 * flush_every) == 0:
                        f0 = time.perf_counter()
                        w.flush()
                        lat.append(time.perf_counter() - f0)
                w.close()
                wall = time.perf_counter() - t0
                if wall < best:
                    best, flushes = wall, lat
            rows.append((cls.name, len(work) / best, flushes))
    try:
        from rclpy.serialization import serialize_message
        from sensor_msgs.msg import JointState
        msg = JointState(name=list(NAMES), position=[0.1] * 4, velocity=[0.2] * 4)
        t0 = time.perf_counter()
        for _ in range(len(work)):
            serialize_message(msg)
        rows.append(('rclpy serialize_message only', len(work) / (time.perf_counter() - t0),
                     []))
    except ImportError:
        pass
    ours = rows[0][1]
    print(f'writers, {len(work)} messages ({n_steps} samples x 5 topics), flush every '
          f'{flush_every} samples')
    print(f'{"writer":34s} {"k events/s":>10s} {"vs ours":>8s} {"flush p50":>10s} '
          f'{"flush max":>10s}')
    for name, rate, lat in rows:
        p50 = f'{np.median(lat) * 1e6:8.0f}us' if lat else '       n/a'
        mx = f'{np.max(lat) * 1e6:8.0f}us' if lat else '       n/a'
        print(f'{name:34s} {rate / 1e3:10.0f} {ours / rate:7.2f}x {p50:>10s} {mx:>10s}')


if __name__ == '__main__':
    bench_codecs()
    bench_writers()
    bench_bag()
