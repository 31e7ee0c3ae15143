"""A long inproc run in parts streamed into the bag: the single pass's bag, byte for byte."""

import os

import numpy as np
import pytest

from damper_control.bag import read_series
from damper_control.cli import run_scenario
from damper_control.tools import analysis
from damper_control.tools.inproc import prepare_inproc, run_inproc
from damper_control.tools.run_bag import write_run_bag, write_stream_bag
from sim_plant.scenario import Scenario


def _files(path):
    path = str(path)
    return {name: open(os.path.join(path, name), 'rb').read()
            for name in sorted(os.listdir(path))}


@pytest.mark.parametrize('scn', [
    # Sensor noise on: the parts must also cut the noise where the kernel does.
    Scenario(duration=3.0, seed=5, plant_overrides=(('quarter_car.velocity_noise_std', 0.01),
                                                    ('quarter_car.position_noise_std', 1e-4))),
    Scenario(model='truck', strategy='skyhook', duration=1.5, seed=2),
    # Two tracks drawn from one generator, rear axles on the pre-roll, noise on four dampers.
    Scenario(model='truck', duration=2.0, seed=3, plant_overrides=(
        ('truck.velocity_noise_std', 0.01), ('truck.position_noise_std', 1e-4))),
    # A sweep made part by part, reaching the rear axles on the pre-roll.
    Scenario(model='truck', road='sweep', strategy='skyhook', duration=2.0),
], ids=['quarter_car_curve_noisy', 'truck_skyhook', 'truck_curve_noisy', 'truck_sweep'])
def test_parts_give_the_single_pass_bag_and_metrics(tmp_path, scn):
    # The same directory name: the MCAP file is named after it.
    single = tmp_path / 'single' / 'bag'
    write_run_bag(single, run_inproc(scn))
    stream = prepare_inproc(scn)
    # 701 does not divide the run: parts of 701 and a short last one.
    parts = tmp_path / 'parts' / 'bag'
    rows = []
    write_stream_bag(parts, stream, n_steps=701, sink=rows.append)
    a, b = _files(single), _files(parts)
    assert list(a) == list(b) and len(a) >= 2
    for name in a:
        assert a[name] == b[name], name
    # The rows handed to the metrics part by part are what the bag reads back, exactly.
    back = read_series(str(parts))
    assert [r['t_ns'].size for r in rows[:2]] == [701, 701]
    for key in rows[0]:
        whole = np.concatenate([r[key] for r in rows])
        assert whole.tobytes() == np.asarray(back[key]).tobytes(), key
        assert whole.shape == np.asarray(back[key]).shape, key
    # run_scenario's inproc path streams too, and scores the same bag the same.
    metrics, _ = run_scenario.run(scn, str(tmp_path / 'cli'))
    limits = (stream.plant.c_min, stream.plant.c_max)
    assert metrics == analysis.series_metrics(read_series(str(single)), c_limits=limits)
    assert np.isfinite(metrics['weighted_rms'])


def test_a_failing_part_leaves_no_half_bag(tmp_path):
    stream = prepare_inproc(Scenario(duration=1.0))

    def parts():
        yield from stream.parts(300)
        raise KeyboardInterrupt

    from damper_control.tools.run_bag import write_parts_bag
    out = tmp_path / 'bag'
    with pytest.raises(KeyboardInterrupt):
        write_parts_bag(out, stream, parts())
    assert not out.exists()
    with pytest.raises(ValueError, match='n_steps'):
        next(stream.parts(0))


def test_a_failing_write_removes_only_what_it_made(tmp_path):
    from damper_control.tools.run_bag import write_parts_bag
    stream = prepare_inproc(Scenario(duration=0.5))

    def failing():
        yield from stream.parts(200)
        raise RuntimeError('part failed')
    # A directory holding a user's file: refused before anything is touched, with and
    # without overwrite (the old code removed the whole directory).
    mine = tmp_path / 'mine'
    mine.mkdir()
    (mine / 'notes.txt').write_text('keep me')
    for overwrite in (False, True):
        with pytest.raises(FileExistsError):
            write_parts_bag(mine, stream, failing(), overwrite=overwrite)
        assert _files(mine) == {'notes.txt': b'keep me'}
    # An empty directory of the user's stays, empty.
    empty = tmp_path / 'empty'
    empty.mkdir()
    with pytest.raises(RuntimeError, match='part failed'):
        write_parts_bag(empty, stream, failing())
    assert empty.is_dir() and _files(empty) == {}
    # An old bag overwritten: the directory stays (the old bag is what overwrite removes).
    old = write_run_bag(tmp_path / 'old', run_inproc(Scenario(duration=0.1)))
    with pytest.raises(RuntimeError, match='part failed'):
        write_parts_bag(old, stream, failing(), overwrite=True)
    assert old.is_dir() and _files(old) == {}
    # Directories the writer made, parents too, go.
    with pytest.raises(RuntimeError, match='part failed'):
        write_parts_bag(tmp_path / 'a' / 'b' / 'bag', stream, failing())
    assert not (tmp_path / 'a').exists()


@pytest.mark.parametrize('piece', [1, 97, 4096, None])
def test_road_pieces_are_the_whole_draw_of_the_stream(piece):
    # The draw order of eq. 4's road: n - 1 noise samples, then the start height, from one
    # generator; the recurrence z[k+1] = phi z[k] + gain w[k] is exact per step.
    from sim_plant import road
    dt, speed, n = 0.001, 13.0, 3001
    n_out, pieces = road.white_noise_pieces('C', speed, (n - 1) * dt, dt,
                                            np.random.default_rng(9), piece=piece)
    got = np.concatenate(list(pieces))
    ref_rng = np.random.default_rng(9)
    w = ref_rng.standard_normal(n - 1) * np.sqrt(1.0 / (2.0 * dt))
    z = np.empty(n)
    z[0] = ref_rng.standard_normal() * road.stationary_rms('C')
    a = 2.0 * np.pi * 0.011 * speed
    phi = np.exp(-a * dt)
    gain = 2.0 * np.pi * 0.1 * np.sqrt(road.gq('C') * speed) * (1.0 - phi) / a
    drive = w * gain
    for k in range(n - 1):
        z[k + 1] = drive[k] + phi * z[k]
    assert n_out == n and got.tobytes() == z.tobytes()


def test_noise_and_road_parts_in_order_only():
    from sim_plant.road import build_road, NoiseParts, RoadParts
    from sim_plant.scenario import load_scenario_plant, sensor_noise
    plant, scn = load_scenario_plant(Scenario(model='truck', duration=1.0, seed=4))
    whole = build_road(scn, plant)
    v_whole, p_whole = sensor_noise(scn, plant, 1000)
    rp, npn = RoadParts(scn, plant, piece=64), NoiseParts(scn, plant, 1000)
    assert rp.rows(0, 300).tobytes() == whole[:301].tobytes()
    assert rp.rows(300, 1000).tobytes() == whole[300:].tobytes()
    v, p = npn.window(0, 10)
    assert v.tobytes() == v_whole[:10].tobytes() and p.tobytes() == p_whole[:10].tobytes()
    with pytest.raises(ValueError, match='in order'):
        rp.rows(0, 5)
    with pytest.raises(ValueError, match='in order'):
        npn.window(0, 10)


@pytest.mark.parametrize('sizes', [[1, 2, 701], [4097], [10 ** 6]])
def test_sweep_road_parts_are_the_whole_sweep_delayed(sizes):
    # Every wheel sees the one sweep of sim_plant.road.sine_sweep s samples late, s its
    # distance behind the front axle over the speed, a flat road before it arrives.
    from sim_plant import road
    from sim_plant.road import RoadParts
    from sim_plant.scenario import load_scenario_plant
    plant, scn = load_scenario_plant(Scenario(model='truck', road='sweep', duration=3.0,
                                              speed_kmh=40.0, strategy='skyhook'))
    n = 3000
    sweep = road.sine_sweep(scn.sweep_amplitude, scn.sweep_f_start, scn.sweep_f_end,
                            scn.duration, scn.dt)
    assert sweep.shape == (n + 1,)
    parts, rows, k0, i = RoadParts(scn, plant), [], 0, 0
    while k0 < n:
        k1 = min(n, k0 + sizes[i % len(sizes)])
        got = parts.rows(k0, k1)
        rows.append(got if k0 == 0 else got[1:])    # one part's last row is the next's first
        k0, i = k1, i + 1
    got = np.concatenate(rows)
    assert got.shape == (n + 1, plant.n_road)
    for col, d in enumerate(plant.road_delays):
        s = int(round(d / scn.speed / scn.dt))
        want = np.concatenate((np.zeros(s), sweep[:n + 1 - s]))
        assert got[:, col].tobytes() == want.tobytes(), col
    assert max(plant.road_delays) > 0.5      # the rear axles do start on the flat road


ROUTE = '''route:
  name: short
  segments:
    - {grade: C, speed_kmh: 40, duration_s: 1.0}
    - {grade: E, speed_kmh: 70, duration_s: 0.8}
    - {grade: B, speed_kmh: 25, duration_s: 0.7}
'''


@pytest.mark.parametrize('sizes', [[1, 2, 701], [333], [4097]])
def test_route_pieces_and_rows_are_the_whole_route_road(tmp_path, sizes):
    # Distance, tracks and the wheels interpolated on them, made in pieces of odd sizes
    # (through the speed and class steps): the one-piece road bit for bit, and the
    # generator left where the whole draw leaves it.
    from sim_plant import road
    from sim_plant.road import build_road, RoadParts
    from sim_plant.scenario import load_scenario_plant
    path = tmp_path / 'route.yaml'
    path.write_text(ROUTE)
    plant, scn = load_scenario_plant(Scenario(model='truck', route=str(path), seed=8))
    route = scn.route_spec
    rng_whole, rng_parts = np.random.default_rng(8), np.random.default_rng(8)
    tracks, x, _ = road.route_road(route, scn.dt, rng_whole, pre_roll=0.4, n_tracks=2)
    parts = road.route_pieces(route, scn.dt, rng_parts, pre_roll=0.4, n_tracks=2,
                              piece=sizes[0])
    assert rng_parts.standard_normal() == rng_whole.standard_normal()
    got = list(parts.pieces)
    assert np.concatenate([p[0] for p in got]).tobytes() == x.tobytes()
    assert np.concatenate([p[1] for p in got], axis=1).tobytes() == tracks.tobytes()
    assert parts.n == x.size == 2500 + 1 + parts.n_pre and x[parts.n_pre] == 0.0
    whole = build_road(scn, plant)
    rp, rows, k0, i = RoadParts(scn, plant, piece=sizes[-1]), [], 0, 0
    while k0 < 2500:
        k1 = min(2500, k0 + sizes[i % len(sizes)])
        got = rp.rows(k0, k1)
        rows.append(got if k0 == 0 else got[1:])
        k0, i = k1, i + 1
    assert np.concatenate(rows).tobytes() == whole.tobytes()
    # The rear wheels see the front wheel's road later (and not the same heights).
    assert not np.array_equal(whole[:, 0], whole[:, 2]) and whole.shape == (2501, 6)


def test_route_run_in_parts_gives_the_single_pass_bag(tmp_path):
    path = tmp_path / 'route.yaml'
    path.write_text(ROUTE)
    scn = Scenario(model='truck', route=str(path), seed=2)
    single = tmp_path / 'single' / 'bag'
    write_run_bag(single, run_inproc(scn))
    parts = tmp_path / 'parts' / 'bag'
    write_stream_bag(parts, prepare_inproc(scn), n_steps=701)
    a, b = _files(single), _files(parts)
    assert list(a) == list(b) and all(a[n] == b[n] for n in a)
