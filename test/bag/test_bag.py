"""rosbag2 MCAP bags: checked with independent readers (rosbags, mcap + mcap_ros2)."""

import os
from pathlib import Path
import struct
import subprocess
import sys
import textwrap
import warnings
import zlib

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
import numpy as np
import pytest
from rosbags.rosbag2 import Reader as RosbagsReader
from rosbags.typesys import get_typestore, Stores
import yaml

from damper_control import bag
from damper_control.bag import cdr as mc

REPO = Path(__file__).resolve().parents[2]
NAMES = ('fl', 'fr', 'rl', 'rr')
N_STEPS = 300
DT_NS = 1_000_000


@pytest.fixture(autouse=True)
def _ament_prefix(monkeypatch):
    # message definitions live in the venv's share/ (AMENT_PREFIX_PATH as the Makefile sets)
    monkeypatch.setenv('AMENT_PREFIX_PATH', sys.prefix)


def make_samples(rng, n=N_STEPS):
    """Return expected (topic, type, log_ns, data, fields) rows in write order."""
    rows = []
    for i in range(n):
        t = 5 * 10 ** 9 + i * DT_NS  # simulation time starting at 5 s
        pos, vel, cmd = rng.normal(size=4) * 0.01, rng.normal(size=4), 500 + 1500 * rng.random(4)
        lin, ang = rng.normal(size=3), rng.normal(size=3)
        rows.append((bag.TOPIC_RIDE_HEIGHT, bag.JOINT_STATE, t,
                     mc.encode_joint_state(t, 'base_link', NAMES, pos, vel), (pos, vel)))
        rows.append((bag.TOPIC_DAMPING_CMD, bag.JOINT_STATE, t,
                     mc.encode_joint_state(t, 'base_link', NAMES, effort=cmd), cmd))
        rows.append((bag.TOPIC_BODY_ACCEL, bag.ACCEL_STAMPED, t,
                     mc.encode_accel_stamped(t, 'base_link', lin, ang), (lin, ang)))
        rows.append((bag.TOPIC_CLOCK, bag.CLOCK, t, mc.encode_clock(t), t))
    return rows


def write_bag(path, rows, **kw):
    with bag.BagWriter(path, **kw) as w:
        for topic, msg_type in bag.SERIES_TOPICS.items():
            w.add_topic(topic, msg_type, qos='reliable' if topic == bag.TOPIC_CLOCK else 'sensor')
        for topic, _typ, t, data, _f in rows:
            w.write(topic, t, data)
    return path


@pytest.fixture(scope='module')
def sample(tmp_path_factory):
    os.environ.setdefault('AMENT_PREFIX_PATH', sys.prefix)
    rows = make_samples(np.random.default_rng(7))
    path = write_bag(tmp_path_factory.mktemp('bags') / 'run1', rows,
                     custom_data={'scenario': 'class D, 50 km/h'}, chunk_size=4096)
    return path, rows


def mcap_file(path):
    (f,) = Path(path).glob('*.mcap')
    return f


# ------------------------------------------------------------------------ layout on disk

def test_bag_directory_layout(sample):
    path, rows = sample
    assert sorted(p.name for p in path.iterdir()) == ['metadata.yaml', 'run1_0.mcap']
    info = yaml.safe_load((path / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert info['version'] == 9 and info['storage_identifier'] == 'mcap'
    assert info['ros_distro'] == 'jazzy'
    assert info['relative_file_paths'] == ['run1_0.mcap']
    assert info['message_count'] == len(rows)
    assert info['starting_time']['nanoseconds_since_epoch'] == 5 * 10 ** 9
    assert info['duration']['nanoseconds'] == (N_STEPS - 1) * DT_NS
    assert info['files'][0]['message_count'] == len(rows)
    assert info['custom_data'] == {'scenario': 'class D, 50 km/h'}
    assert info['compression_format'] == '' and info['compression_mode'] == ''
    by_topic = {t['topic_metadata']['name']: t for t in info['topics_with_message_count']}
    assert set(by_topic) == set(bag.SERIES_TOPICS)
    for topic, msg_type in bag.SERIES_TOPICS.items():
        meta = by_topic[topic]['topic_metadata']
        assert by_topic[topic]['message_count'] == N_STEPS
        assert meta['type'] == msg_type and meta['serialization_format'] == 'cdr'
        assert meta['type_description_hash'].startswith('RIHS01_')
        (qos,) = meta['offered_qos_profiles']  # v9: a list of mappings, not a string
        assert qos['reliability'] == ('reliable' if topic == bag.TOPIC_CLOCK else 'best_effort')
        assert qos['history'] == 'keep_last'


# ------------------------------------------------------------------- (a) rosbags reader

def test_rosbags_reads_the_bag(sample):
    path, rows = sample
    store = get_typestore(Stores.ROS2_JAZZY)
    with RosbagsReader(path) as reader:
        assert reader.message_count == len(rows)
        assert reader.duration == (N_STEPS - 1) * DT_NS + 1  # rosbags counts inclusive
        assert {c.topic: c.msgtype for c in reader.connections} == dict(bag.SERIES_TOPICS)
        for c in reader.connections:
            assert c.ext.offered_qos_profiles[0].depth == (10 if c.topic == '/clock' else 5)
        got = [(c.topic, t, raw) for c, t, raw in reader.messages()]
    assert [(g[0], g[1]) for g in got] == [(r[0], r[2]) for r in rows]
    for (topic, _t, raw), (_tp, msg_type, t, data, fields) in zip(got, rows):
        assert bytes(raw) == data
        msg = store.deserialize_cdr(raw, msg_type)
        if topic == bag.TOPIC_RIDE_HEIGHT:
            assert tuple(msg.name) == NAMES and msg.header.frame_id == 'base_link'
            assert msg.header.stamp.sec * 10 ** 9 + msg.header.stamp.nanosec == t
            np.testing.assert_array_equal(msg.position, fields[0])
            np.testing.assert_array_equal(msg.velocity, fields[1])
            assert len(msg.effort) == 0
        elif topic == bag.TOPIC_DAMPING_CMD:
            np.testing.assert_array_equal(msg.effort, fields)
        elif topic == bag.TOPIC_BODY_ACCEL:
            a = msg.accel
            np.testing.assert_array_equal([a.linear.x, a.linear.y, a.linear.z], fields[0])
            np.testing.assert_array_equal([a.angular.x, a.angular.y, a.angular.z], fields[1])
        else:
            assert msg.clock.sec * 10 ** 9 + msg.clock.nanosec == fields


# --------------------------------------------------- (b) mcap + mcap_ros2 (our schema text)

def test_mcap_ros2_decodes_with_our_schemas(sample):
    path, rows = sample
    with open(mcap_file(path), 'rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == 'ros2'
        summary = reader.get_summary()
        assert summary.statistics.message_count == len(rows)
        assert sorted(summary.statistics.channel_message_counts.values()) == [N_STEPS] * 4
        for schema in summary.schemas.values():
            assert schema.encoding == 'ros2msg'
            assert schema.data.decode() == bag.message_definition(schema.name)
        for ch in summary.channels.values():
            assert ch.message_encoding == 'cdr'
            assert yaml.safe_load(ch.metadata['offered_qos_profiles'])[0]['durability'] == \
                'volatile'
            assert ch.metadata['topic_type_hash'].startswith('RIHS01_')
        decoded = list(reader.iter_decoded_messages(log_time_order=False))
        (meta,) = list(reader.iter_metadata())
    assert meta.name == 'rosbag2'
    assert yaml.safe_load(meta.metadata['serialized_metadata'])['message_count'] == len(rows)
    assert len(decoded) == len(rows)
    for (_s, ch, msg, obj), (topic, _typ, t, _d, fields) in zip(decoded, rows):
        assert ch.topic == topic and msg.log_time == t and msg.publish_time == t
        if topic == bag.TOPIC_RIDE_HEIGHT:
            assert tuple(obj.name) == NAMES
            np.testing.assert_array_equal(obj.velocity, fields[1])
        elif topic == bag.TOPIC_DAMPING_CMD:
            np.testing.assert_array_equal(obj.effort, fields)
        elif topic == bag.TOPIC_BODY_ACCEL:
            assert obj.accel.angular.z == fields[1][2]


def test_footer_summary_crc_and_chunk_crcs(sample):
    # Footer: summary_crc = crc32 of the file from summary_start through the footer's
    # summary_offset_start field (MCAP spec); chunks carry the crc32 of their records.
    data = mcap_file(sample[0]).read_bytes()
    assert data[:8] == data[-8:] == b'\x89MCAP0\r\n'
    footer = len(data) - 8 - 29
    op, length, summary_start, summary_offset_start, crc = struct.unpack_from(
        '<BQQQI', data, footer)
    assert (op, length) == (0x02, 20)
    assert crc == zlib.crc32(data[summary_start:footer + 1 + 8 + 16])
    from mcap.stream_reader import StreamReader
    with open(mcap_file(sample[0]), 'rb') as f:
        records = list(StreamReader(f, validate_crcs=True).records)  # raises on a bad CRC
    assert sum(type(r).__name__ == 'Message' for r in records) == len(sample[1])


# ---------------------------------------------------------------------- (c) our reader

def test_our_reader_and_series(sample):
    path, rows = sample
    got = list(bag.read_messages(path))
    assert got == [(r[0], r[1], r[2], r[3]) for r in rows]
    r = bag.BagReader(path)
    assert r.metadata_source == 'metadata.yaml'
    assert r.topics == dict(bag.SERIES_TOPICS)
    assert [m.topic for m in r.messages(bag.TOPIC_CLOCK)] == [bag.TOPIC_CLOCK] * N_STEPS
    assert r.recovered == N_STEPS and r.stats[0].complete and r.stats[0].truncated_at is None

    s = bag.read_series(path)
    ride = [row for row in rows if row[0] == bag.TOPIC_RIDE_HEIGHT]
    cmd = [row for row in rows if row[0] == bag.TOPIC_DAMPING_CMD]
    acc = [row for row in rows if row[0] == bag.TOPIC_BODY_ACCEL]
    assert s['names'] == NAMES and s['complete']
    np.testing.assert_array_equal(s['t'], [row[2] / 1e9 for row in ride])
    np.testing.assert_array_equal(s['position'], [row[4][0] for row in ride])
    np.testing.assert_array_equal(s['velocity'], [row[4][1] for row in ride])
    np.testing.assert_array_equal(s['command'], [row[4] for row in cmd])
    np.testing.assert_array_equal(s['cmd_stamp_ns'], [row[2] for row in cmd])
    np.testing.assert_array_equal(s['accel_linear'], [row[4][0] for row in acc])
    np.testing.assert_array_equal(s['accel_angular'], [row[4][1] for row in acc])
    np.testing.assert_array_equal(s['accel_t'], [row[2] / 1e9 for row in acc])
    assert s['position'].shape == (N_STEPS, 4) and s['accel_linear'].shape == (N_STEPS, 3)


def test_series_reorders_command_columns(tmp_path):
    with bag.BagWriter(tmp_path / 'b') as w:
        w.add_topic(bag.TOPIC_RIDE_HEIGHT, bag.JOINT_STATE)
        w.add_topic(bag.TOPIC_DAMPING_CMD, bag.JOINT_STATE)
        w.write(bag.TOPIC_RIDE_HEIGHT, 0, mc.encode_joint_state(0, '', ['a', 'b'], [1, 2], [3, 4]))
        w.write(bag.TOPIC_DAMPING_CMD, 0, mc.encode_joint_state(0, '', ['b', 'a'], effort=[9, 8]))
    s = bag.read_series(tmp_path / 'b')
    np.testing.assert_array_equal(s['command'], [[8, 9]])
    assert s['accel_linear'].shape == (0, 3)


# --------------------------------------------------------- (d) cut files (writer killed)

def message_ends(file_bytes, rows):
    """Byte offset where each message's record ends (payloads are unique, in file order)."""
    ends, pos = [], 0
    for row in rows:
        at = file_bytes.find(row[3], pos)
        assert at >= 0
        pos = at + len(row[3])
        ends.append(pos)
    return ends


def test_truncated_file_recovery(sample, tmp_path):
    path, rows = sample
    data = mcap_file(path).read_bytes()
    ends = message_ends(data, rows)
    cuts = sorted({*np.linspace(0, len(data), 37).astype(int).tolist(),
                   0, 5, 8, 30, ends[0] - 1, ends[0], ends[len(rows) // 2] + 3,
                   ends[-1], ends[-1] + 40, len(data) - 5})
    for i, cut in enumerate(cuts):
        d = tmp_path / f'cut{i}'
        d.mkdir()
        (d / 'cut_0.mcap').write_bytes(data[:cut])  # no metadata.yaml: the writer was killed
        reader = bag.BagReader(d)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter('always')
            got = list(reader.messages())
        before = sum(e <= cut for e in ends)
        assert got == [(r[0], r[1], r[2], r[3]) for r in rows[:len(got)]], cut
        assert len(got) >= 0.99 * before, (cut, len(got), before)
        assert reader.recovered == len(got)
        incomplete = cut < len(data) - 8  # the footer needs only the last 8 bytes of magic
        assert any(issubclass(w.category, bag.BagRecoveryWarning) for w in caught) == \
            incomplete
        assert reader.stats[0].complete != incomplete
        if 0 < before < len(rows):
            assert reader.metadata['message_count'] == len(got)
            assert reader.metadata_source == 'scan'


def test_killed_writer_keeps_flushed_messages(tmp_path):
    script = textwrap.dedent(f'''
        import sys, time
        sys.path.insert(0, {str(REPO)!r})
        from damper_control import bag
        from damper_control.bag import cdr as mc
        w = bag.BagWriter({str(tmp_path / 'killed')!r}, chunk_size=8192)
        w.add_topic('/clock', 'rosgraph_msgs/msg/Clock')
        for i in range(2000):
            w.write('/clock', i, mc.encode_clock(i))
        w.flush()
        for i in range(2000, 2010):  # still in the open chunk when the process dies
            w.write('/clock', i, mc.encode_clock(i))
        print('ready', flush=True)
        time.sleep(60)
    ''')
    env = dict(os.environ, AMENT_PREFIX_PATH=sys.prefix)
    proc = subprocess.Popen([sys.executable, '-c', script], stdout=subprocess.PIPE, env=env)
    try:
        assert proc.stdout.readline().strip() == b'ready'
    finally:
        proc.kill()
        proc.wait(10)
    assert not (tmp_path / 'killed' / 'metadata.yaml').exists()
    reader = bag.BagReader(tmp_path / 'killed')
    with pytest.warns(bag.BagRecoveryWarning, match='recovered 2000 messages'):
        stamps = [mc.decode_clock(m.data) for m in reader.messages()]
    assert stamps == list(range(2000))
    assert reader.metadata['message_count'] == 2000
    assert reader.topics == {'/clock': bag.CLOCK}


# --------------------------------------------------------------- (e) message definitions

def msg_lines(text):
    return [line[5:] for line in text.split('\n') if line.startswith('MSG: ')]


def test_message_definition_text():
    share = Path(sys.prefix) / 'share'
    js = bag.message_definition('sensor_msgs/msg/JointState')
    assert 'MSG: std_msgs/Header' in js and 'MSG: builtin_interfaces/Time' in js
    blocks = js.split('\n' + '=' * 80 + '\n')
    assert blocks[0] == (share / 'sensor_msgs/msg/JointState.msg').read_text()
    assert blocks[2] == 'MSG: builtin_interfaces/Time\n' + \
        (share / 'builtin_interfaces/msg/Time.msg').read_text()
    # depth first, dependencies of each type in sorted order, each type once
    acc = bag.message_definition('geometry_msgs/msg/AccelStamped')
    assert msg_lines(acc) == ['geometry_msgs/Accel', 'geometry_msgs/Vector3', 'std_msgs/Header',
                              'builtin_interfaces/Time']
    assert msg_lines(bag.message_definition('rosgraph_msgs/Clock')) == \
        ['builtin_interfaces/Time']


def test_message_definition_search_path(tmp_path, monkeypatch):
    msg_dir = tmp_path / 'share' / 'my_msgs' / 'msg'
    msg_dir.mkdir(parents=True)
    (msg_dir / 'Thing.msg').write_text('# a thing\nOther[4] others\nstd_msgs/Header header\n')
    (msg_dir / 'Other.msg').write_text('float64 x  # metres\nuint8 KIND=1\n')
    monkeypatch.setenv('AMENT_PREFIX_PATH', os.pathsep.join([str(tmp_path), '/nonexistent']))
    text = bag.message_definition('my_msgs/msg/Thing')
    assert msg_lines(text) == ['my_msgs/Other', 'std_msgs/Header', 'builtin_interfaces/Time']
    with pytest.raises(bag.MessageDefinitionError, match='AMENT_PREFIX_PATH'):
        bag.message_definition('my_msgs/msg/Missing')
    with pytest.raises(ValueError, match='invalid message type'):
        bag.message_definition('not a type')


# ------------------------------------------------------------------------- writer rules

def test_refuses_to_overwrite(tmp_path):
    rows = make_samples(np.random.default_rng(1), n=3)
    write_bag(tmp_path / 'b', rows)
    with pytest.raises(FileExistsError, match='already exists and is not empty'):
        bag.BagWriter(tmp_path / 'b')
    write_bag(tmp_path / 'b', rows[:4], overwrite=True)
    assert bag.BagReader(tmp_path / 'b').metadata['message_count'] == 4
    assert sorted(p.name for p in (tmp_path / 'b').iterdir()) == ['b_0.mcap', 'metadata.yaml']
    (tmp_path / 'b' / 'notes.txt').write_text('keep me')
    with pytest.raises(FileExistsError, match='not part of a bag'):
        bag.BagWriter(tmp_path / 'b', overwrite=True)
    assert (tmp_path / 'b' / 'notes.txt').exists() and (tmp_path / 'b' / 'b_0.mcap').exists()


def test_whole_or_nothing_removes_only_what_the_writer_made(tmp_path):
    from damper_control.bag.writer import whole_or_nothing
    made = tmp_path / 'a' / 'b'
    with bag.BagWriter(made) as w:  # discarded after a close: its metadata.yaml goes too
        w.add_topic('/x', bag.CLOCK)
    assert (made / 'metadata.yaml').exists()
    w.discard()
    assert not (tmp_path / 'a').exists()
    mine = tmp_path / 'mine'
    mine.mkdir()
    with pytest.raises(KeyboardInterrupt):
        with whole_or_nothing(bag.BagWriter(mine)) as w:
            w.add_topic('/x', bag.CLOCK)
            w.write('/x', 0, mc.encode_clock(0))
            (mine / 'late.txt').write_text('a file of the user, written meanwhile')
            raise KeyboardInterrupt
    assert sorted(p.name for p in mine.iterdir()) == ['late.txt']
    with whole_or_nothing(bag.BagWriter(tmp_path / 'c')) as w:
        w.add_topic('/x', bag.CLOCK)
    assert bag.BagReader(tmp_path / 'c').metadata['message_count'] == 0


def test_writer_errors(tmp_path):
    with bag.BagWriter(tmp_path / 'b') as w:
        with pytest.raises(bag.MessageDefinitionError):
            w.add_topic('/x', 'nopkg/msg/Nothing')
        w.add_topic('/x', bag.CLOCK)
        with pytest.raises(ValueError, match='already added'):
            w.add_topic('/x', bag.CLOCK)
        with pytest.raises(ValueError, match='unknown topic'):
            w.write('/y', 0, b'')
        with pytest.raises(ValueError, match=r'\[0, 2\*\*64\)'):
            w.write('/x', -1, mc.encode_clock(0))
        with pytest.raises(TypeError, match='bytes'):
            w.write('/x', 0, 'text')
        with pytest.raises(ValueError, match='lacks key'):
            w.add_topic('/z', bag.CLOCK, qos='- {history: keep_last, depth: 1}')
        with pytest.raises(ValueError, match='invalid topic name'):
            w.add_topic('relative', bag.CLOCK)
    with pytest.raises(ValueError, match='closed'):
        w.write('/x', 0, mc.encode_clock(0))
    with pytest.raises(TypeError, match='custom_data'):
        bag.BagWriter(tmp_path / 'c', custom_data={'a': 1})
    with pytest.raises(FileNotFoundError):
        bag.BagReader(tmp_path / 'nothing')


def test_custom_qos_yaml_round_trip(tmp_path):
    profile = bag.qos_profiles('reliable')
    profile[0]['durability'] = 'transient_local'
    profile[0]['depth'] = 1
    with bag.BagWriter(tmp_path / 'b') as w:
        w.add_topic('/params', bag.CLOCK, qos=yaml.safe_dump(profile))
    with RosbagsReader(tmp_path / 'b') as reader:
        (qos,) = reader.connections[0].ext.offered_qos_profiles
    assert qos.durability.name == 'TRANSIENT_LOCAL' and qos.depth == 1


def test_large_bag_holds_every_message(tmp_path):
    # Throughput is measured in bench/bench_bag.py, not here.
    data = mc.encode_joint_state(0, 'base_link', NAMES, np.ones(4), np.ones(4))
    with bag.BagWriter(tmp_path / 'big') as w:
        w.add_topic(bag.TOPIC_RIDE_HEIGHT, bag.JOINT_STATE)
        for i in range(150_000):
            w.write(bag.TOPIC_RIDE_HEIGHT, i * 1000, data)
    assert bag.BagReader(tmp_path / 'big').metadata['message_count'] == 150_000


def test_reads_a_foreign_zstd_mcap(tmp_path):
    # written by mcap_ros2's writer: its own CDR encoder, zstd chunks holding the schema
    # and channel records; our reader and decoders must take it as it is
    from mcap_ros2.writer import Writer as Ros2Writer
    path = tmp_path / 'foreign.mcap'
    with open(path, 'wb') as f:
        w = Ros2Writer(f, chunk_size=2048)
        js = w.register_msgdef(bag.JOINT_STATE, bag.message_definition(bag.JOINT_STATE))
        for i in range(400):
            w.write_message('/suspension/ride_height', js, {
                'header': {'stamp': {'sec': i // 100, 'nanosec': (i % 100) * 10_000_000},
                           'frame_id': 'base_link'},
                'name': list(NAMES), 'position': [i * 0.001] * 4, 'velocity': [-1.0] * 4,
                'effort': []}, log_time=i * 10_000_000)
        w.finish()
    got = list(bag.read_messages(path))
    assert len(got) == 400 and {m.msg_type for m in got} == {bag.JOINT_STATE}
    d = [mc.decode_joint_state(m.data) for m in got]
    assert [x.stamp_ns for x in d] == [i * 10_000_000 for i in range(400)]
    assert all(x.names == NAMES and x.frame_id == 'base_link' for x in d)
    assert d[123].position.tolist() == [0.123] * 4 and d[5].velocity.tolist() == [-1.0] * 4
    # cut inside the data: the complete zstd chunks before the cut are recovered
    data = path.read_bytes()
    (tmp_path / 'cut.mcap').write_bytes(data[:len(data) // 2])
    with pytest.warns(bag.BagRecoveryWarning):
        part = list(bag.read_messages(tmp_path / 'cut.mcap'))
    assert 0 < len(part) < 400 and part == got[:len(part)]


def test_custom_data_added_at_the_end_reaches_metadata(tmp_path):
    w = bag.BagWriter(tmp_path / 'b', custom_data={'scenario': 'x'})
    w.add_topic('/clock', bag.CLOCK)
    w.write('/clock', 0, mc.encode_clock(0))
    w.update_custom_data({'recorder.messages': '1', 'scenario': 'y'})
    with pytest.raises(TypeError, match='custom_data'):
        w.update_custom_data({'late': 3})
    w.close()
    with pytest.raises(ValueError, match='closed'):
        w.update_custom_data({'a': 'b'})
    info = yaml.safe_load((tmp_path / 'b' / 'metadata.yaml').read_text())
    assert info['rosbag2_bagfile_information']['custom_data'] == {
        'scenario': 'y', 'recorder.messages': '1'}
    with RosbagsReader(tmp_path / 'b') as r:  # still a bag an independent reader opens
        assert r.message_count == 1
