"""CDR codecs against rclpy (the reference serializer) and the CDR wire layout."""

import struct

from hypothesis import given, HealthCheck, settings, strategies as st
import numpy as np
import pytest
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import AccelStamped
from rclpy.serialization import deserialize_message, serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from damper_control.bag import cdr as mc

NS = 1_000_000_000
SETTINGS = settings(max_examples=150, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])

# ROS strings: any Unicode text except NUL (a C string ends there) and lone surrogates.
ros_text = st.text(st.characters(blacklist_categories=('Cs',), blacklist_characters='\x00'),
                   max_size=12)
any_float = st.floats(allow_nan=True, allow_infinity=True, width=64)
float_list = st.lists(any_float, max_size=7)
stamps = st.integers(min_value=-(2 ** 31) * NS, max_value=(2 ** 31 - 1) * NS + NS - 1)


def same_floats(a, b):
    """Bit-exact equality (NaN == NaN, -0.0 != 0.0)."""
    return np.asarray(a, dtype='<f8').tobytes() == np.asarray(b, dtype='<f8').tobytes()


def ros_stamp_ns(t: Time) -> int:
    return t.sec * NS + t.nanosec


def rclpy_joint_state(stamp_ns, frame_id, names, pos, vel, eff):
    m = JointState()
    m.header.stamp = Time(sec=stamp_ns // NS, nanosec=stamp_ns % NS)
    m.header.frame_id = frame_id
    m.name = list(names)
    m.position, m.velocity, m.effort = list(pos), list(vel), list(eff)
    return m


def rclpy_diagnostics(stamp_ns, frame_id, statuses):
    m = DiagnosticArray()
    m.header.stamp = Time(sec=stamp_ns // NS, nanosec=stamp_ns % NS)
    m.header.frame_id = frame_id
    m.status = [DiagnosticStatus(level=bytes([lv]), name=n, message=t, hardware_id=h,
                                 values=[KeyValue(key=k, value=v) for k, v in kv])
                for lv, n, t, h, kv in statuses]
    return m


# ------------------------------------------------------------------------ round trips

@SETTINGS
@given(stamps, ros_text, st.lists(st.tuples(
    st.integers(0, 3), ros_text, ros_text, ros_text,
    st.lists(st.tuples(ros_text, ros_text), max_size=4)), max_size=4))
def test_diagnostic_array_rclpy_to_ours(stamp, frame, statuses):
    stamp_ns, got = mc.decode_diagnostic_array(serialize_message(
        rclpy_diagnostics(stamp, frame, statuses)))
    assert stamp_ns == stamp
    assert [(d.level, d.name, d.message, d.hardware_id, list(d.values)) for d in got] == [
        (lv, n, t, h, list(kv)) for lv, n, t, h, kv in statuses]


@SETTINGS
@given(stamps, ros_text, st.lists(ros_text, max_size=6), float_list, float_list, float_list)
def test_joint_state_ours_to_rclpy(stamp, frame, names, pos, vel, eff):
    data = mc.encode_joint_state(stamp, frame, names, pos, vel, eff)
    m = deserialize_message(data, JointState)
    assert ros_stamp_ns(m.header.stamp) == stamp
    assert 0 <= m.header.stamp.nanosec < NS
    assert m.header.frame_id == frame
    assert list(m.name) == names
    assert same_floats(m.position, pos)
    assert same_floats(m.velocity, vel)
    assert same_floats(m.effort, eff)


@SETTINGS
@given(stamps, ros_text, st.lists(ros_text, max_size=6), float_list, float_list, float_list)
def test_joint_state_rclpy_to_ours(stamp, frame, names, pos, vel, eff):
    data = serialize_message(rclpy_joint_state(stamp, frame, names, pos, vel, eff))
    d = mc.decode_joint_state(data)
    assert d.stamp_ns == stamp
    assert d.frame_id == frame
    assert d.names == tuple(names)
    for got, want in ((d.position, pos), (d.velocity, vel), (d.effort, eff)):
        assert got.dtype == np.float64 and got.ndim == 1
        assert same_floats(got, want)
    # the same through a memoryview (e.g. a slice of a bigger bag buffer)
    assert mc.decode_joint_state(memoryview(b'xx' + data)[2:]).names == tuple(names)


@SETTINGS
@given(stamps, ros_text, st.lists(any_float, min_size=3, max_size=3),
       st.lists(any_float, min_size=3, max_size=3))
def test_accel_stamped_both_ways(stamp, frame, lin, ang):
    m = deserialize_message(mc.encode_accel_stamped(stamp, frame, lin, ang), AccelStamped)
    assert ros_stamp_ns(m.header.stamp) == stamp and m.header.frame_id == frame
    got = m.accel
    assert same_floats([got.linear.x, got.linear.y, got.linear.z], lin)
    assert same_floats([got.angular.x, got.angular.y, got.angular.z], ang)

    r = AccelStamped()
    r.header.stamp = Time(sec=stamp // NS, nanosec=stamp % NS)
    r.header.frame_id = frame
    r.accel.linear.x, r.accel.linear.y, r.accel.linear.z = lin
    r.accel.angular.x, r.accel.angular.y, r.accel.angular.z = ang
    d = mc.decode_accel_stamped(serialize_message(r))
    assert d.stamp_ns == stamp and d.frame_id == frame
    assert d.linear.shape == (3,) and d.angular.shape == (3,)
    assert same_floats(d.linear, lin) and same_floats(d.angular, ang)


@SETTINGS
@given(stamps)
def test_clock_both_ways(stamp):
    assert ros_stamp_ns(deserialize_message(mc.encode_clock(stamp), Clock).clock) == stamp
    c = Clock(clock=Time(sec=stamp // NS, nanosec=stamp % NS))
    assert mc.decode_clock(serialize_message(c)) == stamp


@SETTINGS
@given(stamps, ros_text, st.lists(ros_text, max_size=5), st.integers(0, 5),
       st.integers(0, 5), st.integers(0, 5), st.randoms(use_true_random=False))
def test_fixed_layout_encoder_matches_generic(stamp, frame, names, n_p, n_v, n_e, rnd):
    arrays = [np.array([rnd.uniform(-1e3, 1e3) for _ in range(n)]) for n in (n_p, n_v, n_e)]
    enc = mc.JointStateEncoder(frame, names, n_p, n_v, n_e)
    assert enc.encode(stamp, *arrays) == mc.encode_joint_state(stamp, frame, names, *arrays)
    assert enc.encode(stamp, *[a.tolist() for a in arrays]) == \
        mc.encode_joint_state(stamp, frame, names, *arrays)


# ---------------------------------------------------------------- wire layout (by hand)

def test_clock_bytes_follow_the_cdr_layout():
    # header 00 01 00 00, int32 sec, uint32 nanosec; -1 ns is sec -1 + 999999999 ns
    assert mc.encode_clock(3 * NS + 7) == bytes.fromhex('00010000 03000000 07000000')
    assert mc.encode_clock(-1) == bytes.fromhex('00010000 ffffffff ffc99a3b')


def test_joint_state_bytes_follow_the_cdr_layout():
    data = mc.encode_joint_state(NS + 2, 'abcdef', [], [], [1.0], [])
    want = (
        '00010000'            # encapsulation: CDR little endian
        '01000000 02000000'   # stamp: sec 1, nanosec 2          (offsets 0..7)
        '07000000'            # frame_id length incl. NUL        (8)
        '616263646566 00 00'  # 'abcdef', NUL, pad to 4          (12..19)
        '00000000'            # name: 0 strings                  (20)
        '00000000'            # position: 0 (no 8-byte padding)  (24)
        '01000000'            # velocity: 1 element              (28)
        '000000000000f03f'    # 1.0, already 8-aligned           (32)
        '00000000')           # effort: 0                        (40)
    assert data == bytes.fromhex(want.replace(' ', ''))
    # a count that ends 4 mod 8 is followed by 4 padding bytes before the float64
    data = mc.encode_joint_state(0, 'abcdef', [], [2.0])
    assert data[4 + 24:4 + 28] == b'\x01\x00\x00\x00'  # position count at offset 24
    assert data[4 + 28:4 + 32] == bytes(4)
    assert data[4 + 32:4 + 40] == struct.pack('<d', 2.0)


def test_accel_stamped_bytes_follow_the_cdr_layout():
    data = mc.encode_accel_stamped(0, 'base', (1, 2, 3), (4, 5, 6))
    # 'base' + NUL ends at offset 17; the doubles start at the next multiple of 8 (24)
    assert len(data) == 4 + 24 + 48
    assert data[4 + 8:4 + 17] == b'\x05\x00\x00\x00base\x00'
    assert struct.unpack_from('<6d', data, 4 + 24) == (1, 2, 3, 4, 5, 6)


# ---------------------------------------------------------------------- batch decoders

def test_batch_decoders_agree_with_single_decoders():
    rng = np.random.default_rng(1)
    names = ['fl', 'fr', 'rl', 'rr']
    ours = [mc.encode_joint_state(i * 1000 - 5, 'base', names, rng.normal(size=4),
                                  rng.normal(size=4)) for i in range(40)]
    theirs = [serialize_message(rclpy_joint_state(i * 1000 - 5, 'base', names,
                                                  rng.normal(size=4), rng.normal(size=4), []))
              for i in range(40)]
    for datas in (ours, theirs):  # vectorized path, and one-by-one (rclpy padding garbage)
        b = mc.decode_joint_state_batch(datas)
        singles = [mc.decode_joint_state(d) for d in datas]
        assert b.names == tuple(names) and b.frame_id == 'base'
        assert b.stamp_ns.tolist() == [s.stamp_ns for s in singles]
        assert b.position.shape == (40, 4) and b.effort.shape == (40, 0)
        assert same_floats(b.position, [s.position for s in singles])
        assert same_floats(b.velocity, [s.velocity for s in singles])
    acc = [mc.encode_accel_stamped(i, 'imu', rng.normal(size=3), rng.normal(size=3))
           for i in range(30)]
    b = mc.decode_accel_stamped_batch(acc)
    assert b.linear.shape == (30, 3)
    assert same_floats(b.angular, [mc.decode_accel_stamped(d).angular for d in acc])
    assert mc.decode_joint_state_batch([]).position.shape == (0, 0)


def test_batch_decoder_rejects_mixed_layouts():
    a = mc.encode_joint_state(0, 'base', ['a'], [1.0])
    b = mc.encode_joint_state(0, 'base', ['b'], [1.0])
    with pytest.raises(ValueError, match='message 1 differs'):
        mc.decode_joint_state_batch([a, b])


# --------------------------------------------------------------------------- bad input

GOOD = [
    (mc.decode_joint_state, mc.encode_joint_state(5, 'frame', ['a', 'bé'], [1.0, 2.0],
                                                  [3.0, 4.0], [5.0])),
    (mc.decode_joint_state, serialize_message(rclpy_joint_state(5, 'f', ['x'], [1.0], [], []))),
    (mc.decode_accel_stamped, mc.encode_accel_stamped(5, 'imu', (1, 2, 3), (4, 5, 6))),
    (mc.decode_clock, mc.encode_clock(5)),
    (mc.decode_diagnostic_array, serialize_message(rclpy_diagnostics(5, 'f', [
        (2, 'controller_node: damper qc', 'failsafe', 'damper_control',
         [('stage', 'failsafe'), ('failsafe_samples', '12')]), (0, 'b', '', '', [])]))),
]


def fields(decoded):
    if isinstance(decoded, (int, tuple)):
        return decoded
    return tuple(v.tobytes() if isinstance(v, np.ndarray) else v
                 for v in vars(decoded).values())


@pytest.mark.parametrize('decode,data', GOOD)
def test_every_truncation_raises_value_error(decode, data):
    full = fields(decode(data))
    for cut in range(len(data)):
        try:
            got = decode(data[:cut])
        except ValueError:
            continue
        # only rclpy's trailing padding may be lost without an error
        assert got is not None and fields(got) == full, cut


@SETTINGS
@given(st.sampled_from(GOOD), st.data())
def test_corrupt_bytes_give_value_error_or_a_message(case, draw):
    decode, data = case
    buf = bytearray(data)
    for _ in range(draw.draw(st.integers(1, 4))):
        i = draw.draw(st.integers(0, len(buf) - 1))
        buf[i] = draw.draw(st.integers(0, 255))
    try:
        decode(bytes(buf))
    except ValueError:
        pass  # anything else (IndexError, struct.error, MemoryError, ...) fails the test


def test_clear_errors():
    js = mc.encode_joint_state(0, 'f', ['a'], [1.0])
    with pytest.raises(ValueError, match='big-endian'):
        mc.decode_joint_state(b'\x00\x00\x00\x00' + js[4:])
    with pytest.raises(ValueError, match='shorter than the CDR header'):
        mc.decode_clock(b'\x00')
    with pytest.raises(ValueError, match='truncated.*position'):
        mc.decode_joint_state(js[:-12])  # drops the empty velocity, effort and half of 1.0
    huge = bytearray(js)
    struct.pack_into('<I', huge, 4 + 16, 0xFFFFFFF0)  # absurd name count
    with pytest.raises(ValueError, match='names'):
        mc.decode_joint_state(bytes(huge))
    with pytest.raises(ValueError, match='NUL'):
        mc.encode_joint_state(0, 'f', ['a\x00b'], [])
    with pytest.raises(TypeError, match='stamp_ns'):
        mc.encode_clock(1.5)
    with pytest.raises(ValueError, match='int32'):
        mc.encode_clock(2 ** 31 * NS)
    with pytest.raises(ValueError, match='1-D'):
        mc.encode_joint_state(0, 'f', ['a'], [[1.0]])
    with pytest.raises(ValueError, match='3 floats'):
        mc.encode_accel_stamped(0, 'f', (1.0, 2.0), (1.0, 2.0, 3.0))
    with pytest.raises(TypeError, match='single string'):
        mc.encode_joint_state(0, 'f', 'abc', [])
    with pytest.raises(ValueError, match='expects 2'):
        mc.JointStateEncoder('f', ['a', 'b']).encode(0, [1.0], [1.0, 2.0])


def test_decoded_arrays_are_read_only_copies():
    data = bytearray(mc.encode_joint_state(0, 'f', ['a'], [1.0], [2.0], [3.0]))
    d = mc.decode_joint_state(data)
    data[-8:] = struct.pack('<d', 9.0)  # the caller's buffer changes later
    assert d.effort[0] == 3.0
    with pytest.raises(ValueError):
        d.position[0] = 0.0


def test_diagnostic_array_encoding_is_what_rclpy_reads():
    rclpy_ser = pytest.importorskip('rclpy.serialization')
    from diagnostic_msgs.msg import DiagnosticArray
    from damper_control.bag.cdr import decode_diagnostic_array, encode_diagnostic_array
    statuses = [(2, 'controller_node: damper fl', 'latched', 'damper_control',
                 [('stage', 'latched'), ('failsafe_samples', '12')]),
                (0, 'x', '', 'h', []), (3, 'ü', 'a' * 7, '', [('k', '')])]
    data = encode_diagnostic_array(1_500_000_001, statuses, frame_id='f')
    msg = rclpy_ser.deserialize_message(data, DiagnosticArray)
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (1, 500_000_001)
    assert msg.header.frame_id == 'f'
    got = [(int.from_bytes(s.level, 'little') if isinstance(s.level, bytes) else s.level,
            s.name, s.message, s.hardware_id, [(kv.key, kv.value) for kv in s.values])
           for s in msg.status]
    assert got == statuses
    # rclpy's own bytes decode to the same (its padding bytes are not zeroed: no byte compare)
    assert decode_diagnostic_array(rclpy_ser.serialize_message(msg)) == \
        decode_diagnostic_array(data)
    stamp, back = decode_diagnostic_array(data)
    assert stamp == 1_500_000_001 and back[0].value('failsafe_samples') == '12'
