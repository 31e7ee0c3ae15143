"""The gap on the vehicle configuration, the re-optimised curves and the schedule's point."""

import os
import tempfile

import numpy as np
import pytest
import yaml

from damper_control.cli import damper_limit
from damper_control.core import damper_map as dmap, laws, metrics
from damper_control.core.estimator import VelocityEstimator
from damper_control.core.paths import config_path
from damper_control.optim import front, objective
from damper_control.tools.inproc import run_inproc
from damper_control.tools.run_bag import stamp_step_ns
from sim_plant import scenario, simulate
from sim_plant.models import load_plant

VEHICLE = str(config_path('quarter_car_vehicle.yaml'))
TRUCK_VEHICLE = str(config_path('truck_vehicle.yaml'))


def test_vehicle_points_are_the_ordinary_runs():
    # The diagram's vehicle-configuration point is run_scenario's run (map, valve, delay,
    # sensors drawn from the road's seed).
    plant, dt = load_plant('quarter_car', VEHICLE)
    setup = front.Setup('D', 50.0, 8.0, 3.0, n_seeds=2, seed0=1200, n_sweep=2)
    law, params, _ = scenario.strategy_law(scenario.Scenario(strategy='sh_add'), plant)
    for s in range(setup.n_seeds):
        res = front.run(plant, dt, front.road_of(plant, dt, setup, s), law, params[None, :],
                        setup.seed0 + s)
        a_w, travel, _ = front.law_figures(res, dt, setup.discard_s)
        run = run_inproc(scenario.Scenario(strategy='sh_add', plant_config=VEHICLE,
                                           duration=8.0, seed=setup.seed0 + s))
        want = metrics.weighted_rms(run.result.sprung_accel[0], 1 / dt, discard_s=3.0)
        assert a_w[0] == pytest.approx(want, rel=1e-9)
        assert travel[0] == pytest.approx(
            np.sqrt(np.mean(run.result.deflection[0, 3000:, 0] ** 2)), rel=1e-9)


def test_truck_points_are_the_ordinary_runs():
    # Both tracks, the rear axles' delays and the VTV as run_scenario's run has them.
    plant, dt = load_plant('truck')
    setup = front.Setup('D', 50.0, 14.0, 6.0, n_seeds=2, seed0=1300, n_sweep=2)
    law, params, _ = scenario.strategy_law(scenario.Scenario(model='truck', strategy='curve'),
                                           plant)
    for s in range(setup.n_seeds):
        res = front.run(plant, dt, front.road_of(plant, dt, setup, s), law, params[None, :],
                        setup.seed0 + s)
        vtv, travel, tyre = front.law_figures(res, dt, setup.discard_s)
        run = run_inproc(scenario.Scenario(model='truck', strategy='curve', duration=14.0,
                                           seed=setup.seed0 + s))
        body = run.result.body_accel[0]
        want = metrics.body_vtv(body[:, 0], body[:, 1], body[:, 2], 1 / dt, 6.0)[0]
        assert vtv[0] == pytest.approx(want, rel=1e-9)
        assert travel[0] == pytest.approx(np.max(np.sqrt(np.mean(
            run.result.deflection[0, 6000:] ** 2, axis=0))), rel=1e-9)
        assert tyre[0] == pytest.approx(np.max(np.sqrt(np.mean(
            run.result.tyre_load[0, 6000:] ** 2, axis=0))), rel=1e-9)


def test_truck_vehicle_points_are_the_ordinary_runs():
    # The truck's vehicle configuration: the hardware kernel (cabin map, valve, delay and the
    # sensors drawn from the road's seed) on both tracks gives run_scenario --plant-config's
    # run of the same seed, VTV, worst mount travel and worst tyre load.
    plant, dt = load_plant('truck', TRUCK_VEHICLE)
    assert not plant.hardware.ideal and plant.hardware.damper_map is not None
    setup = front.Setup('D', 50.0, 10.0, 6.0, n_seeds=2, seed0=1400, n_sweep=2)
    law, params, _ = scenario.strategy_law(scenario.Scenario(model='truck', strategy='sh_add'),
                                           plant)
    for s in range(setup.n_seeds):
        res = front.run(plant, dt, front.road_of(plant, dt, setup, s), law, params[None, :],
                        setup.seed0 + s)
        vtv, travel, tyre = front.law_figures(res, dt, setup.discard_s)
        run = run_inproc(scenario.Scenario(model='truck', strategy='sh_add',
                                           plant_config=TRUCK_VEHICLE, duration=10.0,
                                           seed=setup.seed0 + s))
        body = run.result.body_accel[0]
        want = metrics.body_vtv(body[:, 0], body[:, 1], body[:, 2], 1 / dt, 6.0)[0]
        assert vtv[0] == pytest.approx(want, rel=1e-9)
        assert travel[0] == pytest.approx(np.max(np.sqrt(np.mean(
            run.result.deflection[0, 6000:] ** 2, axis=0))), rel=1e-9)
        assert tyre[0] == pytest.approx(np.max(np.sqrt(np.mean(
            run.result.tyre_load[0, 6000:] ** 2, axis=0))), rel=1e-9)
    # Through the map it is not the ideal truck's run (the check above could not pass by
    # running the ideal kernel on both sides).
    ideal, _ = load_plant('truck')
    res = front.run(ideal, dt, front.road_of(ideal, dt, setup, 0), law, params[None, :],
                    setup.seed0)
    assert abs(front.law_figures(res, dt, setup.discard_s)[0][0] / vtv[0] - 1) > 1e-3


def test_vehicle_clipped_lq_is_the_node_through_the_map():
    # The vehicle diagram's clipped-LQ line is the node's run: each valve current sent is the
    # map's inverse of the law's coefficient at the v_d the node estimates from the 12-bit
    # positions (re-estimated here from the recorded positions), the coefficient inside
    # [c_min, c_max] and switching.
    run = run_inproc(scenario.Scenario(strategy='clipped_lq', plant_config=VEHICLE,
                                       duration=6.0, seed=1500))
    plant = run.plant
    inverse = plant.hardware.damper_map.inverse_arrays()
    est = VelocityEstimator(1, float(scenario.controller_defaults()['velocity_cutoff_hz']))
    v, want = np.empty(1), np.empty(1)
    cmd, pos, cur = run.result.command[0], run.measured['position'], run.currents
    step_ns = stamp_step_ns(run.result.dt)
    for k in range(cmd.shape[0]):
        est.update(pos[k], k * step_ns, v)
        dmap.currents_for_coefficients(*inverse, v, cmd[k], want)
        assert cur[k, 0] == want[0], k
    assert plant.c_min <= cmd.min() and cmd.max() <= plant.c_max
    assert np.mean(cmd == plant.c_min) > 0.05 and np.mean(cmd > plant.c_min) > 0.05


def test_curves_under_limits_meet_them_on_their_roads():
    prob = objective.CurveProblem(duration=10.0, road_seeds=(5, 6), discard_s=3.0)
    limits = [(0.024, None), (None, 2300.0)]
    labels, packed, ok = front.curves_under_limits(prob, limits, n_particles=6, n_iter=4,
                                                   seed=2)
    assert labels == ['travel<=0.024', 'tyre<=2300'] and packed.shape[0] == 2
    ev = objective.build_evaluator(prob)
    for (t_lim, l_lim), p, feasible in zip(limits, packed, ok):
        travel, tyre = [], []
        for road in ev.roads:
            res = simulate.simulate_batch(ev.plant, ev.dt, road, laws.CURVE, p[None, :])
            _, tr, ty = front.law_figures(res, ev.dt, 3.0)
            travel.append(tr[0])
            tyre.append(ty[0])
        got = np.mean(travel) if t_lim else np.mean(tyre)
        assert (got <= (t_lim or l_lim) * (1 + 1e-9)) == feasible


@pytest.mark.slow
def test_headline_prints_the_three_columns(capsys):
    assert damper_limit.main(['--headline', '--seeds', '2', '--duration', '8']) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[1].split() == ['law', '(as', 'shipped)', 'quarter', 'car', 'qc', 'vehicle',
                              'truck', 'truck', 'vehicle']
    assert [line.split()[0] for line in out[2:]] == ['skyhook', 'ADD', 'SH-ADD', 'groundhook',
                                                     'curve']
    assert all(line.count('%') == 4 for line in out[2:])


@pytest.mark.slow
def test_truck_tool_writes_its_report(tmp_path, capsys):
    out = tmp_path / 'truck'
    assert damper_limit.main(['--model', 'truck', '--out', str(out), '--seeds', '2',
                              '--duration', '14', '--sweep', '2', '--no-figures',
                              '--schedule', '', '--curve-limits']) == 0
    text = (out / 'limit.md').read_text()
    assert '| SH-ADD alpha=9.27 |' in text and '| law (as shipped) | VTV (m/s^2) |' in text
    assert 'Pade sections' in text
    assert sorted(p.name for p in out.iterdir()) == ['limit.md', 'limit.yaml']


@pytest.mark.slow
def test_truck_vehicle_tool_writes_its_report(tmp_path, capsys):
    # The truck's vehicle diagram: both notes (the Pade bound, the laws through the map),
    # the truck's vehicle curve as a point, no known-road part (not built for the truck).
    out = tmp_path / 'truck_vehicle'
    assert damper_limit.main(['--model', 'truck', '--plant-config', 'truck_vehicle.yaml',
                              '--out', str(out), '--seeds', '2', '--duration', '10',
                              '--sweep', '2', '--no-figures']) == 0
    text = (out / 'limit.md').read_text()
    assert 'Pade sections' in text and 'Every law through the damper map' in text
    assert '| curve (re-optimised on the vehicle) point |' in text
    assert 'semi-active limit' not in text and 'clipped LQ' not in text
    assert sorted(p.name for p in out.iterdir()) == ['limit.md', 'limit.yaml']


def test_vehicle_tool_draws_the_node_lq_line(tmp_path, monkeypatch):
    # The vehicle diagram's clipped-LQ line: three travel weights through the node's path,
    # the x1 / x4 law files in a scratch directory that is gone afterwards.
    monkeypatch.setattr(tempfile, 'tempdir', str(tmp_path / 'scratch'))
    (tmp_path / 'scratch').mkdir()
    seen = []

    def spy(scn):
        seen.append((scn.lq_file, scn.lq_file is None or os.path.isfile(scn.lq_file)))
        return run_inproc(scn)
    monkeypatch.setattr(damper_limit.inproc, 'run_inproc', spy)
    out = tmp_path / 'vehicle'
    assert damper_limit.main(['--plant-config', 'quarter_car_vehicle.yaml', '--out', str(out),
                              '--seeds', '2', '--duration', '8', '--sweep', '2',
                              '--sequence-duration', '0', '--no-figures']) == 0
    text = (out / 'limit.md').read_text()
    assert f'| {damper_limit.NODE_LQ} r_travel x' in text
    files = [f for f, _ in seen]
    assert all(ok for _, ok in seen) and len(files) == 3 * 2     # 3 weights x 2 roads
    assert files.count(None) == 2                                # x16: the shipped file
    assert {os.path.basename(f) for f in files if f} == {'lq_x1.yaml', 'lq_x4.yaml'}
    assert list((tmp_path / 'scratch').iterdir()) == []


def test_written_x16_law_is_the_shipped_file(tmp_path):
    # The vehicle line takes the shipped file for x16 and writes x1 / x4 itself: the same
    # writer at x16 gives the shipped file's numbers (to a tolerance across machines).
    path = tmp_path / 'lq.yaml'
    assert damper_limit.main(['--write-lq-law', str(path), '--travel-scale', '16']) == 0

    def numbers(x, key=''):
        if isinstance(x, dict):
            return {k2: v for k, v1 in x.items() for k2, v in numbers(v1, f'{key}.{k}').items()}
        if isinstance(x, list) and x and not isinstance(x[0], str):
            return {key: np.array(x, dtype=float)}
        return {key: x}
    got = numbers(yaml.safe_load(path.read_text()))
    want = numbers(yaml.safe_load(config_path('limit/quarter_car_clipped_lq_D.yaml').read_text()))
    assert got.keys() == want.keys()
    for key, value in want.items():
        if isinstance(value, np.ndarray) or isinstance(value, float):
            np.testing.assert_allclose(got[key], value, rtol=1e-6, atol=1e-12, err_msg=key)
        else:
            assert got[key] == value, key
