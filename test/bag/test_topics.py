"""bag.topics: the topic contract, against the installed interfaces, CDR and the rmw limits.

Truth: the ``share/<pkg>/msg/<Name>.msg`` files of the installed interface packages (under
AMENT_PREFIX_PATH), the CDR layout of a header (4-byte encapsulation, int32 sec, uint32
nanosec) built here by hand and by rclpy's serializer, exact integer arithmetic for stamps,
and RMW_DURATION_INFINITE = 2^63 - 1 ns.
"""

import os
from pathlib import Path
import re
import struct

import pytest

from damper_control.bag import topics


def _share_dirs():
    return [Path(p) / 'share' for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep)
            if p]


def test_run_topics_are_unique_absolute_names_with_installed_types():
    names = [t for t, _ in topics.RUN_TOPICS]
    assert len(set(names)) == len(names) == 6
    assert all(n.startswith('/') and ' ' not in n for n in names)
    for _, msg_type in topics.RUN_TOPICS:
        pkg, kind, name = msg_type.split('/')
        assert kind == 'msg'
        found = [d / pkg / 'msg' / f'{name}.msg' for d in _share_dirs()
                 if (d / pkg / 'msg' / f'{name}.msg').is_file()]
        assert found, f'{msg_type}: no {pkg}/msg/{name}.msg under AMENT_PREFIX_PATH'
    assert dict(topics.TOPIC_TYPES) == dict(topics.RUN_TOPICS)


def test_every_run_type_starts_with_a_stamp():
    # stamp_of reads the first Time after the CDR header: a Header (whose first field is its
    # stamp) or, for Clock, the clock itself must be the first field of each type.
    for _, msg_type in topics.RUN_TOPICS:
        pkg, _, name = msg_type.split('/')
        path = next(d / pkg / 'msg' / f'{name}.msg' for d in _share_dirs()
                    if (d / pkg / 'msg' / f'{name}.msg').is_file())
        fields = [ln.split('#')[0].split() for ln in path.read_text().splitlines()]
        first = next(f for f in fields if f)
        assert first[0] in ('std_msgs/Header', 'builtin_interfaces/Time'), (msg_type, first)


def test_the_contract_is_read_only():
    with pytest.raises(TypeError):
        topics.TOPIC_TYPES['/foo'] = 'std_msgs/msg/Empty'
    assert isinstance(topics.RUN_TOPICS, tuple)


def test_stamps_at_one_kilohertz_are_exact_milliseconds():
    # round(k dt 1e9) with dt = 0.001 must be k * 10^6 exactly, also after hours of samples.
    for k in list(range(0, 200_000)) + [3_600_000, 86_400_000, 2 ** 31]:
        assert topics.stamp_ns(k, 0.001) == k * 1_000_000


@pytest.mark.parametrize('dt', [0.0005, 0.0003, 1 / 3000, 0.01])
def test_stamps_are_the_nearest_nanosecond_and_strictly_increasing(dt):
    from fractions import Fraction
    prev = -1
    for k in range(0, 50_000, 7):
        s = topics.stamp_ns(k, dt)
        exact = Fraction(k) * Fraction(dt) * 10 ** 9   # dt as the float it is
        assert abs(s - exact) <= Fraction(1, 2) + Fraction(1, 10 ** 6)
        assert s > prev
        prev = s
    assert isinstance(topics.stamp_ns(3, dt), int)


@pytest.mark.parametrize('sec, nsec', [(0, 0), (12, 345), (2 ** 31 - 1, 999_999_999),
                                       (-1, 500_000_000)])
def test_stamp_of_reads_the_header_of_a_cdr_buffer(sec, nsec):
    data = b'\x00\x01\x00\x00' + struct.pack('<iI', sec, nsec) + b'\x09\x00\x00\x00base_link'
    assert topics.stamp_of(data) == sec * 10 ** 9 + nsec
    assert topics.stamp_of(memoryview(data)) == sec * 10 ** 9 + nsec


def test_stamp_of_agrees_with_rclpy_serialization_of_every_run_type():
    pytest.importorskip('rclpy')
    import importlib

    from rclpy.serialization import serialize_message
    for _, msg_type in topics.RUN_TOPICS:
        pkg, _, name = msg_type.split('/')
        msg = getattr(importlib.import_module(f'{pkg}.msg'), name)()
        stamp = msg.clock if name == 'Clock' else msg.header.stamp
        stamp.sec, stamp.nanosec = 1_234_567, 890_123_456
        assert topics.stamp_of(serialize_message(msg)) == 1_234_567_890_123_456, msg_type


def test_body_motion_names_are_sprung_then_unsprung_per_damper():
    assert topics.body_motion_names(('fl', 'fr')) == ('fl/sprung', 'fl/unsprung',
                                                      'fr/sprung', 'fr/unsprung')
    assert topics.body_motion_names(()) == ()
    names = topics.body_motion_names(('cab_fl', 'cab_fr', 'cab_rl', 'cab_rr'))
    assert len(names) == len(set(names)) == 8


@pytest.mark.parametrize('names, words', [
    ('qc', 'one string'), ((), 'at least one'), (('fl', 'fl'), 'unique'),
    (('a/b',), 'invalid name'), (('',), 'invalid name'), (('a\x00',), 'invalid name'),
    ((3,), 'invalid name')])
def test_bad_damper_names_are_refused_with_a_reason(names, words):
    with pytest.raises(ValueError, match=words):
        topics.check_damper_names(names)


def test_good_damper_names_come_back_as_a_tuple():
    assert topics.check_damper_names(['fl', 'fr']) == ('fl', 'fr')


def test_bag_qos_is_rosbag2_s_form_with_infinite_durations():
    assert topics.INFINITE_DURATION[0] * 10 ** 9 + topics.INFINITE_DURATION[1] == 2 ** 63 - 1
    (sensor,) = topics.bag_qos('sensor', 20)
    (reliable,) = topics.bag_qos('reliable')
    assert sensor['reliability'] == 'best_effort' and reliable['reliability'] == 'reliable'
    assert sensor['depth'] == 20 and reliable['depth'] == topics.DEFAULT_DEPTH
    for q in (sensor, reliable):
        assert q['history'] == 'keep_last' and q['durability'] == 'volatile'
        assert q['liveliness'] == 'automatic'
        for key in ('deadline', 'lifespan', 'liveliness_lease_duration'):
            assert q[key] == {'sec': 9223372036, 'nsec': 854775807}
    with pytest.raises(ValueError, match="qos 'best'"):
        topics.bag_qos('best')


def test_bag_qos_gives_fresh_dicts_each_call():
    a = topics.bag_qos()
    a[0]['depth'] = 1
    a[0]['deadline']['sec'] = 0
    b = topics.bag_qos()
    assert b[0]['depth'] == topics.DEFAULT_DEPTH and b[0]['deadline']['sec'] == 9223372036


def test_the_depths_are_the_ones_the_docstring_states():
    # The docstring and the code once disagreed (100 / 1000 / 10 000): read one from the other.
    doc = ' '.join(topics.__doc__.split())
    stated = {name: int(value.replace(' ', '')) for name, value in re.findall(
        r'``(\w+_DEPTH)`` (?:\(|= )(\d[\d ]*\d)', doc)}
    assert stated == {'SENSOR_DEPTH': 20, 'DEFAULT_DEPTH': 100, 'RECORDER_DEPTH': 1000,
                      'RUN_DEPTH': 10000}
    assert {name: getattr(topics, name) for name in stated} == stated
