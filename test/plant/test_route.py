"""Routes: segments of ISO 8608 roads at their speeds, continuous profile, files."""

import numpy as np
import pytest

from damper_control.core.paths import config_path
from sim_plant import road as roads
from sim_plant.models import load_plant
from sim_plant.road import build_road
from sim_plant.scenario import Scenario, vehicle_speed

DT = 0.001


def route(*segs):
    return roads.Route('t', tuple(roads.Segment(*s) for s in segs))


def test_one_segment_route_is_the_plain_road():
    r = route(('D', 50.0, 20.0))
    tracks, x, speed = roads.route_road(r, DT, np.random.default_rng(3))
    plain = roads.white_noise_road('D', 50 / 3.6, 20.0, DT, np.random.default_rng(3))
    np.testing.assert_allclose(tracks[0], plain, rtol=1e-12, atol=1e-15)
    assert np.all(speed == 50 / 3.6)
    assert x[-1] == pytest.approx(50 / 3.6 * 20.0)


def test_segments_reach_their_stationary_rms_and_join_continuously():
    r = route(('B', 90.0, 300.0), ('E', 30.0, 300.0))
    tracks, _, speed = roads.route_road(r, DT, np.random.default_rng(5))
    z = tracks[0]
    b = 300_000
    # Leave 20 s (many filter time constants 1 / (2 pi n00 u) <= 1.6 s) after the change.
    for part, grade in ((z[:b], 'B'), (z[b + 20_000:], 'E')):
        assert np.std(part) == pytest.approx(roads.stationary_rms(grade), rel=0.25)
    # Continuous profile: the step across the boundary is an ordinary increment of the new
    # segment, not the jump between two independent roads (whose RMS is 4x apart).
    inc = np.diff(z[b:b + 10_000])
    assert abs(z[b] - z[b - 1]) < 6 * np.std(inc)
    assert speed[b - 1] == pytest.approx(25.0) and speed[b] == pytest.approx(30 / 3.6)


def test_a_wheel_behind_sees_the_front_track_later():
    # 25 m/s, 5 m behind: 0.2 s = 200 samples exactly.
    r = route(('C', 90.0, 5.0))
    tracks, x, _ = roads.route_road(r, DT, np.random.default_rng(1), pre_roll=0.2)
    rear = roads.sample_route(tracks[0], x, 200, [0.0, 5.0])
    np.testing.assert_allclose(rear[:, 1], tracks[0][:-200], rtol=0, atol=1e-12)
    assert np.array_equal(rear[:, 0], tracks[0][200:])
    with pytest.raises(ValueError, match='pre-roll'):
        roads.sample_route(tracks[0], x, 200, [50.0])


def test_route_file_and_scenario():
    path = config_path('routes', 'mixed_drive.yaml')
    r = roads.load_route(path)
    assert r.duration == pytest.approx(240.0)
    assert {s.grade for s in r.segments} == set('BCDE')
    assert len({s.speed_kmh for s in r.segments}) >= 3
    scn = Scenario(route=path, duration=1.0, dt=0.01)
    assert scn.duration == pytest.approx(240.0) and scn.road_grade == r.segments[0].grade
    sp = vehicle_speed(scn, 24000)
    starts = r.starts()
    for s, t0 in zip(r.segments, starts):
        assert sp[int(round(t0 / 0.01))] == pytest.approx(s.speed)
    plant, _ = load_plant('truck')
    z = build_road(scn, plant)
    assert z.shape == (24001, plant.n_road) and np.all(np.isfinite(z))


@pytest.mark.parametrize('doc, match', [
    ({'segments': []}, 'one or more'),
    ({'segments': [{'grade': 'D', 'speed_kmh': 50}]}, 'exactly one of'),
    ({'segments': [{'grade': 'D', 'speed_kmh': 50, 'duration_s': 1, 'length_m': 5}]},
     'exactly one of'),
    ({'segments': [{'grade': 'Q', 'speed_kmh': 50, 'duration_s': 1}]}, r'segments\[0\]'),
    ({'segments': [{'grade': 'D', 'speed_kmh': -5, 'duration_s': 1}]}, 'speed_kmh'),
    ({'segments': [{'grade': 'D', 'duration_s': 1}]}, 'speed_kmh: missing'),
    ({'segments': [{'grade': 'D', 'speed_kmh': 50, 'duration_s': 1, 'x': 1}]}, 'unknown'),
    ({'segments': [{'grade': 'D', 'speed_kmh': 36, 'length_m': -1}]}, 'length_m'),
])
def test_bad_routes_are_refused_naming_the_key(doc, match):
    with pytest.raises(ValueError, match=match):
        roads.route_from_dict(doc)


def test_route_file_errors(tmp_path):
    with pytest.raises(ValueError, match='cannot read'):
        roads.load_route(str(tmp_path / 'none.yaml'))
    bad = tmp_path / 'bad.yaml'
    bad.write_text('segments: []\n')
    with pytest.raises(ValueError, match='top-level "route"'):
        roads.load_route(str(bad))
    ok = tmp_path / 'ok.yaml'
    ok.write_text('route: {segments: [{grade: D, speed_kmh: 36, length_m: 100}]}\n')
    assert roads.load_route(str(ok)).duration == pytest.approx(10.0)


@pytest.mark.slow
def test_a_route_over_dds_is_byte_identical_to_inproc(tmp_path):
    pytest.importorskip('rclpy')
    from damper_control.bag import BagReader
    from damper_control.tools.run_bag import write_run_bag
    from damper_control.ros import msgs as ros_msgs
    from damper_control.ros import transport as ros_transport
    from damper_control.tools.inproc import run_inproc
    path = tmp_path / 'short.yaml'
    path.write_text('route: {segments: [{grade: C, speed_kmh: 90, duration_s: 1.5}, '
                    '{grade: E, speed_kmh: 30, duration_s: 1.5}]}\n')
    scn = Scenario(strategy='curve', route=str(path), seed=4)
    ros_transport.run_ros(scn, tmp_path / 'ros', timeout=120)
    write_run_bag(tmp_path / 'inproc', run_inproc(scn))

    def messages(bag):
        return [(m.topic, m.log_time_ns, m.data) for m in BagReader(bag).messages()
                if m.topic != ros_msgs.TOPIC_DIAGNOSTICS]
    ros, inproc = messages(tmp_path / 'ros'), messages(tmp_path / 'inproc')
    assert len(ros) == len(inproc) == 5 * 3000
    bad = next((i for i, (a, b) in enumerate(zip(ros, inproc)) if a != b), None)
    assert bad is None, (ros[bad][:2], inproc[bad][:2])
    import json
    custom = BagReader(tmp_path / 'ros').metadata['custom_data']
    assert json.loads(custom['damper_control.scenario'])['route'] == str(path)


def test_segment_metrics_cut_the_run_at_the_boundaries():
    from damper_control.tools import analysis
    r = route(('B', 30.0, 10.0), ('D', 60.0, 10.0))
    fs = 1000.0
    t = np.arange(20000) / fs
    amp = np.where(t < 10.0, 0.01, 0.03)
    pos = (amp * np.sin(2 * np.pi * 2.0 * t))[:, None]  # whole periods in each segment
    lin = np.zeros((t.size, 3))
    lin[:, 2] = np.where(t < 10.0, 1.0, 2.0) * np.sin(2 * np.pi * 5.0 * t)
    series = {'accel_t': t, 'accel_linear': lin, 'position': pos, 'names': ['qc']}
    seg = analysis.segment_metrics(series, r, discard_s=2.0)
    assert [s['grade'] for s in seg] == ['B', 'D']
    assert seg[0]['samples'] == 8000 and seg[1]['samples'] == 10000
    # A sinusoid's RMS is its amplitude / sqrt 2; the weighting is linear (2x input, 2x out,
    # up to the filter's transient of the step at the boundary).
    assert seg[0]['travel_rms'] == pytest.approx(0.01 / np.sqrt(2), rel=1e-3)
    assert seg[1]['travel_rms'] == pytest.approx(0.03 / np.sqrt(2), rel=1e-3)
    assert seg[1]['wk_rms'] / seg[0]['wk_rms'] == pytest.approx(2.0, rel=0.02)
