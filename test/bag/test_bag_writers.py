"""Bags from other rosbag2 writers, split bags, single files, bags without metadata.yaml.

rosbags writes bags plain and with message or file zstd compression.

The truth is what the test serialized with rosbags' own CDR serializer (its typestore),
read back through our reader and decoders, and the metrics of the same run written by us.
"""

import json
import shutil

import numpy as np
import pytest
from rosbags.rosbag2 import Writer as RosbagsWriter
from rosbags.rosbag2.enums import CompressionFormat, CompressionMode, StoragePlugin
from rosbags.typesys import get_typestore, Stores
import yaml

from damper_control import bag
from damper_control.cli import analyze_bag
from damper_control.tools.inproc import run_inproc
from damper_control.tools.run_bag import write_run_bag
from sim_plant.scenario import Scenario

STORE = get_typestore(Stores.ROS2_JAZZY)
N = 600


def _joint_state(t, names, position=(), velocity=(), effort=()):
    JointState = STORE.types['sensor_msgs/msg/JointState']
    Header = STORE.types['std_msgs/msg/Header']
    Time = STORE.types['builtin_interfaces/msg/Time']
    return JointState(header=Header(stamp=Time(sec=t // 10**9, nanosec=t % 10**9),
                                    frame_id='base_link'), name=list(names),
                      position=np.array(position, dtype=np.float64),
                      velocity=np.array(velocity, dtype=np.float64),
                      effort=np.array(effort, dtype=np.float64))


def _accel(t, z):
    t_ = STORE.types
    return t_['geometry_msgs/msg/AccelStamped'](
        header=t_['std_msgs/msg/Header'](stamp=t_['builtin_interfaces/msg/Time'](
            sec=t // 10**9, nanosec=t % 10**9), frame_id='base_link'),
        accel=t_['geometry_msgs/msg/Accel'](
            linear=t_['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=z),
            angular=t_['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0)))


def rosbags_bag(path, mode):
    """Write N samples with rosbags (storage mcap) in compression ``mode``; -> truth."""
    rng = np.random.default_rng(5)
    vel = rng.normal(size=(N, 2))
    cmd = 500 + 1500 * rng.random((N, 2))
    acc = rng.normal(size=N)
    w = RosbagsWriter(path, version=9, storage_plugin=StoragePlugin.MCAP)
    if mode is not None:
        w.set_compression(mode, CompressionFormat.ZSTD)
    with w:
        conns = {t: w.add_connection(t, typ, typestore=STORE) for t, typ in (
            (bag.TOPIC_RIDE_HEIGHT, bag.JOINT_STATE), (bag.TOPIC_DAMPING_CMD, bag.JOINT_STATE),
            (bag.TOPIC_BODY_ACCEL, bag.ACCEL_STAMPED))}
        for k in range(N):
            t = k * 1_000_000
            for topic, msg in ((bag.TOPIC_RIDE_HEIGHT, _joint_state(t, 'ab', [0.0, 0.0],
                                                                    vel[k])),
                               (bag.TOPIC_DAMPING_CMD, _joint_state(t, 'ab', effort=cmd[k])),
                               (bag.TOPIC_BODY_ACCEL, _accel(t, acc[k]))):
                w.write(conns[topic], t, STORE.serialize_cdr(msg, conns[topic].msgtype))
    return vel, cmd, acc


@pytest.mark.parametrize('mode', [None, CompressionMode.MESSAGE, CompressionMode.FILE])
def test_rosbags_bags_plain_and_zstd_compressed(tmp_path, mode):
    path = tmp_path / 'rb'
    vel, cmd, acc = rosbags_bag(path, mode)
    info = yaml.safe_load((path / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    if mode == CompressionMode.FILE:
        assert info['relative_file_paths'][0].endswith('.mcap.zstd')
    s = bag.read_series(path)
    np.testing.assert_array_equal(s['velocity'], vel)
    np.testing.assert_array_equal(s['command'], cmd)
    np.testing.assert_array_equal(s['accel_linear'][:, 2], acc)
    assert s['t_ns'].tolist() == [k * 1_000_000 for k in range(N)] and s['complete']
    # Without metadata.yaml (the file-compressed .mcap.zstd is found too).
    (path / 'metadata.yaml').unlink()
    np.testing.assert_array_equal(bag.read_series(path)['command'], cmd)
    # A single file given directly.
    (single,) = [p for p in path.iterdir()]
    np.testing.assert_array_equal(bag.read_series(single)['velocity'], vel)


def test_analyze_bag_on_a_message_compressed_bag(tmp_path, capsys):
    path = tmp_path / 'rb'
    rosbags_bag(path, CompressionMode.MESSAGE)
    assert analyze_bag.main([str(path)]) == 0
    out = capsys.readouterr()
    assert 'comfort' in out.out and out.err == ''


def _split(tmp_path, with_metadata):
    """One inproc run written whole, and the same messages split over two files."""
    run = run_inproc(Scenario(duration=1.0, seed=4, strategy='skyhook'))
    whole = write_run_bag(tmp_path / 'whole', run)
    msgs = list(bag.read_messages(whole))
    meta = bag.BagReader(whole).metadata
    half = len(msgs) // 2
    parts = []
    for i, chunk in enumerate((msgs[:half], msgs[half:])):
        part = tmp_path / f'part{i}'
        with bag.BagWriter(part, custom_data=meta['custom_data']) as w:
            for entry in meta['topics_with_message_count']:
                tm = entry['topic_metadata']
                w.add_topic(tm['name'], tm['type'], tm['offered_qos_profiles'])
            for m in chunk:
                w.write(m.topic, m.log_time_ns, m.data)
        parts.append(part)
    split = tmp_path / 'split'
    split.mkdir()
    for i, part in enumerate(parts):
        shutil.move(str(part / f'part{i}_0.mcap'), split / f'split_{i}.mcap')
    if with_metadata:
        info = yaml.safe_load((parts[0] / 'metadata.yaml').read_text())
        info['rosbag2_bagfile_information']['relative_file_paths'] = [
            'split_0.mcap', 'split_1.mcap']
        (split / 'metadata.yaml').write_text(yaml.safe_dump(info))
    return whole, split, msgs


@pytest.mark.parametrize('with_metadata', [True, False])
def test_a_split_bag_reads_as_the_whole(tmp_path, capsys, with_metadata):
    whole, split, msgs = _split(tmp_path, with_metadata)
    assert list(bag.read_messages(split)) == msgs
    assert analyze_bag.main([str(whole), '--json']) == 0
    ref = capsys.readouterr().out
    assert analyze_bag.main([str(split), '--json']) == 0
    got = capsys.readouterr().out
    a, b = json.loads(ref), json.loads(got)
    for key in ('weighted_rms', 'jerk_p2p', 'vdv', 'samples', 'cmd_total_variation_rate'):
        assert a[key] == b[key]
    # The replay runs across the split too.
    assert analyze_bag.main([str(split), '--replay', '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['max_command_diff'] == 0.0 and doc['commands'] == 1000


def test_a_split_bag_without_a_part_is_analysed_as_far_as_it_goes(tmp_path, capsys):
    whole, split, msgs = _split(tmp_path, True)
    first = [m for m in bag.read_messages(split / 'split_0.mcap')]
    (split / 'split_1.mcap').unlink()
    assert analyze_bag.main([str(split), '--json']) == 0
    out = capsys.readouterr()
    doc = json.loads(out.out)
    # What the first part holds: its ride_height samples, and the bag is marked incomplete.
    assert doc['samples'] == sum(m.topic == bag.TOPIC_RIDE_HEIGHT for m in first) < 1000
    assert doc['complete'] is False
    assert any('split_1.mcap' in w and 'missing' in w for w in doc['warnings'])
    assert 'split_1.mcap' in out.err and 'Traceback' not in out.err
    # Without any part left it is one error line.
    (split / 'split_0.mcap').unlink()
    assert analyze_bag.main([str(split)]) == 1
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and 'are missing' in err
