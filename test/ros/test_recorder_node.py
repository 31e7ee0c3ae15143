"""ros.recorder_node: the bag it writes from live DDS traffic, read back by other readers.

A RecorderNode runs in this process on the session's domain; a test node publishes every
run topic with its own stamps, in the reverse of the bag's topic order, and leaves some
samples unanswered. Truth: what the test node sent, what rclpy's graph reports of the
publishers (QoS, RIHS01 type hashes), rosbags' reading of the bag, and the topic contract
(``bag.topics.RUN_TOPICS`` in that order, ``bag_qos`` profiles).
"""

import os
import stat
import time

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import (DiagnosticArray, DiagnosticStatus,  # noqa: E402, I100, I202
                                 KeyValue)
from geometry_msgs.msg import AccelStamped  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from rosbags.rosbag2 import Reader as RosbagsReader  # noqa: E402
from rosbags.typesys import get_typestore, Stores  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

from damper_control.bag import BagReader, read_series  # noqa: E402
from damper_control.bag import topics  # noqa: E402
from damper_control.ros import msgs as ros_msgs  # noqa: E402
from damper_control.ros.recorder_node import RecorderNode  # noqa: E402

N = 200
UNANSWERED = {k for k in range(N) if k % 10 == 3}
CLASSES = {topics.JOINT_STATE: JointState, topics.ACCEL_STAMPED: AccelStamped,
           topics.CLOCK: Clock, topics.DIAGNOSTIC_ARRAY: DiagnosticArray}


def _message(topic, k):
    stamp = k * 1_000_000
    if topic == topics.TOPIC_CLOCK:
        msg = Clock()
        msg.clock = ros_msgs.to_time(stamp)
        return msg
    if topic == topics.TOPIC_RIDE_HEIGHT:
        return ros_msgs.joint_state_msg(stamp, ('qc',), [0.0001 * k], [0.001 * k])
    if topic == topics.TOPIC_BODY_MOTION:
        return ros_msgs.joint_state_msg(stamp, topics.body_motion_names(('qc',)), None,
                                        [0.1, 0.2], [0.3, 0.4])
    if topic == topics.TOPIC_BODY_ACCEL:
        return ros_msgs.accel_stamped_msg(stamp, (0.01 * k, 0.0, 0.0))
    if topic == topics.TOPIC_DAMPING_CMD:
        return ros_msgs.joint_state_msg(stamp, ('qc',), effort=[500.0 + k])
    msg = DiagnosticArray()
    msg.header.stamp = ros_msgs.to_time(stamp)
    st = DiagnosticStatus(name='plant_node: plant', message='running')
    st.values = [KeyValue(key='samples', value=str(k)), KeyValue(key='timeouts', value='7'),
                 KeyValue(key='other', value='not kept')]
    msg.status = [st]
    return msg


@pytest.fixture(scope='module')
def recorded(tmp_path_factory):
    """Record one burst of traffic; return (bag dir, close summary, graph info by topic)."""
    bag = tmp_path_factory.mktemp('recorder') / 'bag'
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = RecorderNode(context=ctx, parameter_overrides=[
            Parameter('bag', value=str(bag)), Parameter('custom_data', value=['run=test'])])
        peer = rclpy.create_node('recorder_test_peer', context=ctx)
        qos = ros_msgs.qos_profile('reliable')
        pubs = {t: peer.create_publisher(CLASSES[ty], t, qos) for t, ty in topics.RUN_TOPICS}
        ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        ex.add_node(peer)

        def spin_until(cond, timeout=30.0):
            end = time.monotonic() + timeout
            while not cond():
                assert time.monotonic() < end, 'timed out'
                ex.spin_once(timeout_sec=0.02)
        spin_until(lambda: all(p.get_subscription_count() >= 1 for p in pubs.values()))
        graph = {t: node.get_publishers_info_by_topic(t) for t in pubs}
        for k in range(N):
            # The reverse of the bag's order: the recorder must reorder equal stamps.
            for t, _ in reversed(topics.RUN_TOPICS):
                if (t == topics.TOPIC_DAMPING_CMD and k in UNANSWERED
                        or t == topics.TOPIC_DIAGNOSTICS and k % 50):
                    continue
                pubs[t].publish(_message(t, k))
            if k % 5 == 0:
                ex.spin_once(timeout_sec=0.0)
        want = N * 5 - len(UNANSWERED) + N // 50
        spin_until(lambda: sum(node.counts.values()) >= want)
        summary = node.close()
        node.destroy_node()
        peer.destroy_node()
        ex.shutdown()
    finally:
        rclpy.shutdown(context=ctx)
    return bag, summary, graph


def test_every_run_topic_is_in_the_bag_with_its_type_and_count(recorded):
    bag, summary, _ = recorded
    reader = BagReader(bag)
    assert reader.topics == dict(topics.RUN_TOPICS)
    counts = {t['topic_metadata']['name']: t['message_count']
              for t in reader.metadata['topics_with_message_count']}
    want = {t: N for t, _ in topics.RUN_TOPICS}
    want[topics.TOPIC_DAMPING_CMD] = N - len(UNANSWERED)
    want[topics.TOPIC_DIAGNOSTICS] = N // 50
    assert counts == want == summary['counts']


def test_the_offered_qos_is_bag_qos_and_what_the_publishers_offer(recorded):
    bag, _, graph = recorded
    with RosbagsReader(bag) as reader:
        conns = {c.topic: c for c in reader.connections}
    for topic, _ in topics.RUN_TOPICS:
        depth = (topics.DIAGNOSTICS_DEPTH if topic == topics.TOPIC_DIAGNOSTICS
                 else topics.DEFAULT_DEPTH)
        (want,) = topics.bag_qos('reliable', depth)
        (q,) = conns[topic].ext.offered_qos_profiles
        assert (q.history.name.lower(), q.depth, q.reliability.name.lower(),
                q.durability.name.lower(), q.liveliness.name.lower()) == (
            want['history'], want['depth'], want['reliability'], want['durability'],
            want['liveliness']), topic
        for key in ('deadline', 'lifespan', 'liveliness_lease_duration'):
            t = getattr(q, key)
            assert (t.sec, t.nsec) == (want[key]['sec'], want[key]['nsec']), (topic, key)
        # What the live publisher offered, as rclpy's graph reports it.
        (info,) = graph[topic]
        live = info.qos_profile
        assert live.reliability.name.lower() == q.reliability.name.lower()
        assert live.durability.name.lower() == q.durability.name.lower()
        for key in ('deadline', 'lifespan', 'liveliness_lease_duration'):
            assert getattr(live, key).nanoseconds == (
                getattr(q, key).sec * 10 ** 9 + getattr(q, key).nsec)
        # The type hash stored for the topic is the one the publisher's type has.
        assert conns[topic].digest == str(info.topic_type_hash), topic


def test_messages_are_in_stamp_then_topic_order_at_their_header_stamps(recorded):
    bag, summary, _ = recorded
    rank = {t: i for i, (t, _) in enumerate(topics.RUN_TOPICS)}
    msgs = list(BagReader(bag).messages())
    keys = [(m.log_time_ns, rank[m.topic]) for m in msgs]
    assert keys == sorted(keys)
    assert all(m.log_time_ns == topics.stamp_of(m.data) for m in msgs)
    assert summary['out_of_order'] == summary['retimed'] == summary['forced_by_buffer'] == 0
    # rosbags reads every message back to what was sent.
    store = get_typestore(Stores.ROS2_JAZZY)
    with RosbagsReader(bag) as reader:
        got = {}
        for c, t, raw in reader.messages():
            got.setdefault(c.topic, []).append((t, store.deserialize_cdr(raw, c.msgtype)))
    ride = got[topics.TOPIC_RIDE_HEIGHT]
    assert [t for t, _ in ride] == [k * 1_000_000 for k in range(N)]
    np.testing.assert_array_equal([m.velocity[0] for _, m in ride], 0.001 * np.arange(N))
    cmd = got[topics.TOPIC_DAMPING_CMD]
    assert [m.effort[0] for _, m in cmd] == [500.0 + k for k in range(N) if k not in UNANSWERED]


def test_the_run_counts_reach_custom_data(recorded):
    bag, _, _ = recorded
    custom = BagReader(bag).metadata['custom_data']
    assert custom['run'] == 'test'
    assert custom['recorder.unanswered_samples'] == str(len(UNANSWERED))
    assert custom['recorder.messages'] == str(5 * N - len(UNANSWERED) + N // 50)
    # The latest plant /diagnostics, only the keys the recorder keeps.
    assert custom['plant.samples'] == str(150) and custom['plant.timeouts'] == '7'
    assert not any(k.endswith('.other') for k in custom)
    s = read_series(bag)
    assert s['complete'] and s['t_ns'].size == N


def test_the_metadata_file_is_readable_by_others(recorded):
    bag, _, _ = recorded
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(os.stat(bag / 'metadata.yaml').st_mode) == 0o666 & ~mask


@pytest.mark.parametrize('params, words', [
    ([Parameter('topics', value=['/suspension/ride_height', '/tf'])], 'not run topics'),
    ([Parameter('custom_data', value=['=x'])], 'key=value'),
    ([Parameter('flush_period', value=7200.0)], 'flush_period'),
])
def test_bad_parameters_are_refused_before_a_bag_exists(tmp_path, params, words):
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        with pytest.raises(ValueError, match=words):
            RecorderNode(context=ctx, parameter_overrides=[
                Parameter('bag', value=str(tmp_path / 'bag'))] + params)
    finally:
        rclpy.shutdown(context=ctx)
    assert not (tmp_path / 'bag').exists()
