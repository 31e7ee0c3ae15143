"""ros.msgs: QoS, message helpers, the raw JointState codec, executors, stop flag, CLI.

Truth: rclpy and rmw themselves (rclpy's serializer, its QoS presets, the rmw QoS
compatibility check, rclpy.time), signals really sent to this process, and the topic
contract of :mod:`damper_control.bag.topics` (one copy: the names here are the same
objects).
"""

import gc
import json
import os
from pathlib import Path
import signal

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from rclpy.qos import (DurabilityPolicy, HistoryPolicy,  # noqa: E402, I202 (after the skip)
                       qos_check_compatible, qos_profile_sensor_data, QoSCompatibility,
                       ReliabilityPolicy)
from rclpy.serialization import deserialize_message, serialize_message  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

from damper_control.bag import cdr, topics  # noqa: E402
from damper_control.ros import msgs as ros_msgs  # noqa: E402


def test_the_contract_is_re_exported_not_copied():
    for name in ('RUN_TOPICS', 'TOPIC_TYPES', 'bag_qos', 'stamp_ns', 'stamp_of',
                 'body_motion_names', 'DEFAULT_DEPTH', 'SENSOR_DEPTH', 'RUN_DEPTH'):
        assert getattr(ros_msgs, name) is getattr(topics, name), name
    assert ros_msgs.JointLayout is cdr.JointLayout
    assert ros_msgs.read_joint_state is cdr.read_joint_state


# ------------------------------------------------------------------------------ QoS

def test_the_sensor_profile_is_rclpy_s_sensor_data_with_a_deeper_history():
    q = ros_msgs.qos_profile('sensor')
    ref = qos_profile_sensor_data
    assert (q.reliability, q.durability, q.history) == (ref.reliability, ref.durability,
                                                        ref.history)
    assert q.reliability == ReliabilityPolicy.BEST_EFFORT and q.history == HistoryPolicy.KEEP_LAST
    assert q.depth == topics.DEFAULT_DEPTH  # the default depth; nodes pass SENSOR_DEPTH
    assert ros_msgs.qos_profile('sensor', topics.SENSOR_DEPTH).depth == 20 > ref.depth


def test_the_reliable_profile_and_bad_kinds():
    q = ros_msgs.qos_profile('reliable', 7)
    assert (q.reliability, q.durability, q.history, q.depth) == (
        ReliabilityPolicy.RELIABLE, DurabilityPolicy.VOLATILE, HistoryPolicy.KEEP_LAST, 7)
    with pytest.raises(ValueError, match="qos 'fast'"):
        ros_msgs.qos_profile('fast')


def test_reliable_publishers_match_both_kinds_of_subscriber():
    # What the topics docstring promises, by rmw's own compatibility check.
    pub = ros_msgs.qos_profile('reliable')
    for kind in ('sensor', 'reliable'):
        compat, reason = qos_check_compatible(pub, ros_msgs.qos_profile(kind))
        # rmw warns that 'system default' liveliness cannot be checked; nothing else.
        assert compat != QoSCompatibility.ERROR and 'reliab' not in reason.lower(), reason
        assert 'durab' not in reason.lower(), reason
    compat, reason = qos_check_compatible(ros_msgs.qos_profile('sensor'),
                                          ros_msgs.qos_profile('reliable'))
    assert compat == QoSCompatibility.ERROR and 'reliab' in reason.lower()


def test_bag_qos_and_qos_profile_describe_the_same_profile():
    for kind in ('sensor', 'reliable'):
        (b,) = ros_msgs.bag_qos(kind, 33)
        q = ros_msgs.qos_profile(kind, 33)
        assert b['reliability'] == q.reliability.name.lower()
        assert b['durability'] == q.durability.name.lower()
        assert b['history'] == q.history.name.lower() and b['depth'] == q.depth


# ------------------------------------------------------------------ message objects

@pytest.mark.parametrize('stamp', [0, 1, 999_999_999, 10 ** 9, 1_797_000_000_123_456_789])
def test_time_conversions_agree_with_rclpy(stamp):
    t = ros_msgs.to_time(stamp)
    from rclpy.time import Time
    ref = Time(nanoseconds=stamp).to_msg()
    assert (t.sec, t.nanosec) == (ref.sec, ref.nanosec)
    assert ros_msgs.from_time(t) == stamp


def test_a_negative_stamp_keeps_nanoseconds_in_range():
    t = ros_msgs.to_time(-1)
    assert (t.sec, t.nanosec) == (-1, 999_999_999)
    assert ros_msgs.from_time(t) == -1


def test_joint_state_round_trip_through_rclpy_serialization():
    msg = ros_msgs.joint_state_msg(5_000_001, ('fl', 'fr'), [0.1, -0.2], [1.5, -2.5])
    back = ros_msgs.joint_arrays(deserialize_message(serialize_message(msg), JointState))
    assert back['stamp_ns'] == 5_000_001 and back['names'] == ('fl', 'fr')
    np.testing.assert_array_equal(back['position'], [0.1, -0.2])
    np.testing.assert_array_equal(back['velocity'], [1.5, -2.5])
    assert back['effort'].size == 0  # left empty, not zeros
    assert msg.header.frame_id == topics.FRAME_ID


def test_accel_stamped_puts_heave_roll_pitch_where_rep_103_has_them():
    msg = ros_msgs.accel_stamped_msg(42, (1.0, 2.0, 3.0))
    a = msg.accel
    assert (a.linear.x, a.linear.y, a.linear.z) == (0.0, 0.0, 1.0)
    assert (a.angular.x, a.angular.y, a.angular.z) == (2.0, 3.0, 0.0)
    stamp, body = ros_msgs.accel_arrays(msg)
    assert stamp == 42 and body.tolist() == [1.0, 2.0, 3.0]
    assert ros_msgs.accel_vectors((1.0, 2.0, 3.0)) == ((0.0, 0.0, 1.0), (2.0, 3.0, 0.0))


# --------------------------------------------------------- raw JointState on the wire

def _wire(names, position=None, velocity=None, effort=None, frame_id=topics.FRAME_ID):
    return serialize_message(ros_msgs.joint_state_msg(7_000_000, names, position, velocity,
                                                      effort, frame_id=frame_id))


def test_the_fixed_layout_reads_its_own_layout_and_nothing_else():
    ride = ros_msgs.JointLayout(('fl', 'fr'))          # position and velocity, no effort
    data = ride.encode(7_000_000, [0.1, 0.2], [0.3, 0.4])
    msg = deserialize_message(data, JointState)         # rclpy reads the same message
    assert list(msg.name) == ['fl', 'fr'] and list(msg.position) == [0.1, 0.2]
    assert list(msg.velocity) == [0.3, 0.4] and list(msg.effort) == []
    assert ros_msgs.from_time(msg.header.stamp) == 7_000_000
    assert ride.unpack(data) == (7_000_000, (0.1, 0.2, 0.3, 0.4))

    def other(names=('fl', 'fr'), pos=(0.1, 0.2), vel=(0.3, 0.4), frame=topics.FRAME_ID):
        return cdr.encode_joint_state(7_000_000, frame, names, pos, vel, ())
    assert ride.unpack(other()) == (7_000_000, (0.1, 0.2, 0.3, 0.4))
    assert ride.unpack(other(names=('fr', 'fl'))) is None            # order
    assert ride.unpack(other(names=('fl', 'fx'))) is None            # names
    assert ride.unpack(other(pos=())) is None                        # lengths
    assert ride.unpack(other(frame='odom')) is None                  # frame
    assert ride.unpack(data[:-1]) is None                            # short
    # rclpy's own bytes (padding not zeroed) take the fast path too.
    assert ride.unpack(_wire(('fl', 'fr'), [0.1, 0.2], [0.3, 0.4])) == (
        7_000_000, (0.1, 0.2, 0.3, 0.4))
    # Garbage in every padding byte (bytes 26-27 after 'base_link' + NUL, and after the
    # names) changes nothing; a changed significant byte still refuses.
    raw = bytearray(data)
    pad = [i for i in range(12, 48) if i not in _significant(('fl', 'fr'))]
    assert pad, 'the layout has padding'
    for i in pad:
        raw[i] = 0xAA
    assert ride.unpack(bytes(raw)) == (7_000_000, (0.1, 0.2, 0.3, 0.4))
    raw[17] ^= 1  # a byte of 'base_link'
    assert ride.unpack(bytes(raw)) is None


def _significant(names, frame=topics.FRAME_ID):
    """Byte offsets a JointState's strings occupy, worked out by hand from the CDR rules."""
    out, off = set(), 12
    for s in [frame, None, *names]:
        off += (-off) % 4
        size = 4 if s is None else 4 + len(s) + 1
        out |= set(range(off, off + size))
        off += size
    return out


def test_the_general_reader_orders_by_name_and_names_what_is_wrong():
    stamp, pos, vel, eff = ros_msgs.read_joint_state(
        _wire(('fr', 'fl'), [0.2, 0.1], None, [20.0, 10.0]), ('fl', 'fr'))
    assert stamp == 7_000_000 and vel is None
    assert pos.tolist() == [0.1, 0.2] and eff.tolist() == [10.0, 20.0]
    with pytest.raises(ValueError, match="lacks joint 'rl'"):
        ros_msgs.read_joint_state(_wire(('fl', 'fr'), [0.1, 0.2]), ('fl', 'rl'))
    with pytest.raises(ValueError, match='position has 1 values for 2 names'):
        ros_msgs.read_joint_state(_wire(('fl', 'fr'), [0.1]), ('fl', 'fr'))
    with pytest.raises(ValueError):
        ros_msgs.read_joint_state(b'\x00\x01\x00\x00\x01', ('fl',))


# ------------------------------------------------------------------- node plumbing

def test_executors_by_name():
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.impl.implementation_singleton import rclpy_implementation
    EventsExecutor = rclpy_implementation.EventsExecutor  # the factory's C++ class
    rclpy.init()  # the nodes' executors live in the default context, as run_node makes it
    try:
        for kind, cls in (('single', SingleThreadedExecutor), ('events', EventsExecutor)):
            ex = ros_msgs.make_executor(kind)
            assert isinstance(ex, cls)
            ros_msgs.shutdown_executor(ex)
            ros_msgs.shutdown_executor(ex)  # twice: quiet
    finally:
        rclpy.try_shutdown()
    with pytest.raises(ValueError, match="executor 'multi'"):
        ros_msgs.make_executor('multi')
    ros_msgs.shutdown_executor(None)  # nothing to do, no error


@pytest.fixture
def usr1():
    old = signal.getsignal(signal.SIGUSR1)
    yield signal.SIGUSR1
    signal.signal(signal.SIGUSR1, old)


def test_the_first_signal_sets_the_flag_and_the_second_interrupts(usr1):
    flag = ros_msgs.StopFlag(signals=(usr1,))
    assert not flag.is_set() and flag.signal is None
    os.kill(os.getpid(), usr1)
    assert flag.is_set() and flag.signal == usr1
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), usr1)  # the handler runs before os.kill returns


def test_a_stop_requested_by_code_needs_no_signal(usr1):
    flag = ros_msgs.StopFlag(signals=())
    flag.set()
    assert flag.is_set() and flag.signal is None


def test_split_cli_takes_our_options_and_leaves_the_ros_arguments_whole():
    argv = ['plant_node', '--executor', 'single', '--ros-args', '-p', 'seed:=3']
    opts, ros_argv = ros_msgs.split_cli(argv, 'test')
    assert opts.executor == 'single' and ros_argv == argv
    opts, _ = ros_msgs.split_cli(['x', '--ros-args', '-p', 'a:=1'], 'test')
    assert opts.executor is None
    with pytest.raises(SystemExit) as exc:
        ros_msgs.split_cli(['x', '--executor', 'threads'], 'test')
    assert exc.value.code == 2


def test_wait_acked_returns_once_the_reader_acknowledged():
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = rclpy.create_node('acked_test', context=ctx)
        pub = node.create_publisher(JointState, '/acked_test', ros_msgs.qos_profile('reliable'))
        assert ros_msgs.wait_acked([pub], 1.0)  # no reader: nothing to wait for
        got = []
        node.create_subscription(JointState, '/acked_test', got.append,
                                 ros_msgs.qos_profile('reliable'))
        ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        while pub.get_subscription_count() < 1:
            ex.spin_once(timeout_sec=0.05)
        for k in range(20):
            pub.publish(ros_msgs.joint_state_msg(k, ('qc',), [0.0]))
        assert ros_msgs.wait_acked([pub], 10.0)
        ex.shutdown()
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)


def test_emit_prints_one_json_line(capsys):
    ros_msgs.emit('done', node='x', bag=Path('/tmp/b'), counts={'a': 1})
    out = capsys.readouterr().out
    assert out.count('\n') == 1
    assert json.loads(out) == {'event': 'done', 'node': 'x', 'bag': '/tmp/b', 'counts': {'a': 1}}


def test_settle_heap_freezes_what_lives_now():
    try:
        ros_msgs.settle_heap()
        assert gc.get_freeze_count() > 0
    finally:
        gc.unfreeze()
