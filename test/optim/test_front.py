"""The conflict diagram: points above the bound, re-simulated by the ordinary path."""

import numpy as np
import pytest

from damper_control.cli import damper_limit
from damper_control.core import metrics
from damper_control.optim import front, limit
from damper_control.tools.inproc import run_inproc
from sim_plant import scenario
from sim_plant.models import load_plant


@pytest.fixture(scope='module')
def small():
    plant, dt = load_plant('quarter_car')
    setup = front.Setup('D', 50.0, 12.0, 3.0, n_seeds=3, seed0=1000, n_sweep=2)
    return plant, dt, setup, front.lines(plant, dt, setup), limit.augment(plant, 50 / 3.6)


@pytest.mark.slow
def test_every_point_lies_above_the_bound_within_its_interval(small):
    _, _, _, diagram, aug = small
    assert set(diagram) == {'passive', 'SH-ADD', 'skyhook', 'groundhook', 'ADD',
                            'curve (shipped)'}
    for line, pts in diagram.items():
        for p in pts:
            a, h = p.mean_ci('a_w')
            b = limit.constrained_bound(aug, p.travel.mean(), p.tyre.mean()).a_w
            assert a + h > b, (line, p.setting)


def test_points_are_the_ordinary_runs(small):
    plant, dt, setup, diagram, _ = small
    for line, strategy in (('skyhook', 'skyhook'), ('curve (shipped)', 'curve')):
        pt = diagram[line][-1]          # skyhook's c_on = c_max: the ordinary law
        for s in range(setup.n_seeds):
            run = run_inproc(scenario.Scenario(
                strategy=strategy, road_grade='D', speed_kmh=50.0, duration=12.0,
                seed=setup.seed0 + s))
            a_w = metrics.weighted_rms(run.result.sprung_accel[0], 1 / dt, discard_s=3.0)
            t = np.sqrt(np.mean(run.result.deflection[0, 3000:, 0] ** 2))
            assert pt.a_w[s] == pytest.approx(a_w, rel=1e-9)
            assert pt.travel[s] == pytest.approx(t, rel=1e-9)


def test_gap_table_shares(small):
    _, _, _, diagram, aug = small
    rows = front.gap_table(diagram, aug)
    names = [r.name.split()[0] for r in rows]
    assert 'SH-ADD' in names and 'curve' in names
    for r in rows:
        assert r.bound < r.a_w[0]
        assert r.share[0] < 1.0
        assert np.isfinite(r.share[1])


@pytest.mark.parametrize('share, text', [((-0.004, 0.001), '0 ± 0 %'), ((0.0, 0.0), '0 ± 0 %'),
                                         ((-0.36, 0.06), '-36 ± 6 %'),
                                         ((0.146, 0.024), '15 ± 2 %')])
def test_a_share_is_printed_in_whole_percent_without_a_signed_zero(share, text):
    assert damper_limit._share_text(share) == text


def test_best_passive_is_the_lowest_point_meeting_the_travel():
    # A passive line whose a_w is lowest inside (the truck's, near c = 1000): the best
    # passive at T is the least a_w over the piecewise-linear line where travel <= T,
    # found here by brute force on a fine resampling of the line.
    a_w = np.array([0.95, 0.85, 0.90, 1.00])        # c ordered: c_min ... c_max
    travel = np.array([0.040, 0.033, 0.028, 0.024])
    s = np.linspace(0.0, 1.0, 20001)
    fine_a = np.concatenate([a + (b - a) * s for a, b in zip(a_w[:-1], a_w[1:])])
    fine_t = np.concatenate([a + (b - a) * s for a, b in zip(travel[:-1], travel[1:])])
    for t in (0.045, 0.040, 0.036, 0.033, 0.030, 0.026, 0.024):
        want = fine_a[fine_t <= t + 1e-12].min()
        assert front.best_passive((a_w, travel), t) == pytest.approx(want, abs=1e-5), t
    assert front.best_passive((a_w, travel), 0.036) == pytest.approx(0.85)
    # Below c_max's travel no damper meets it: c_max's own a_w (the caller flags it).
    assert front.best_passive((a_w, travel), 0.020) == pytest.approx(1.00)


@pytest.mark.parametrize('argv, msg', [
    (['--weights', '-1', '1', '0'], 'finite number >= 0'),
    (['--weights', '0', '0', '0'], 'all zero'),
    (['--bound', '0.03', '50'], 'infeasible limits'),
    (['--sweep', '1'], 'at least 2'),
    (['--duration', '3', '--discard', '3'], 'too short for the discard'),
    (['--sequence-duration', '3.5'], 'too short for the discard'),
    (['--plant-config', 'quarter_car_vehicle.yaml', '--sequence-duration', '3.5'],
     'too short for the discard'),
    (['--curve-limits', 'travel=-1'], 'expected travel=M'),
    (['--curve-limits', 'speed=3'], 'expected travel=M'),
    (['--plant-config', 'no/such.yaml'], 'no such file'),
    (['--model', 'truck', '--weights', '1', '1', '1'], 'ideal quarter car'),
])
def test_bad_input_one_line_nothing_written(tmp_path, capsys, argv, msg):
    out = tmp_path / 'out'
    code = damper_limit.main(argv + ['--out', str(out)])
    err = capsys.readouterr().err
    assert code in (1, 2)
    assert msg in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_bound_line_is_printed(capsys):
    assert damper_limit.main(['--bound', '0.03', '2800']) == 0
    assert 'causal bound a_w' in capsys.readouterr().out


@pytest.mark.slow
def test_curve_front_points_are_what_the_ordinary_simulator_gives():
    pytest.importorskip('pymoo')
    from damper_control.core import laws
    from damper_control.optim import objective
    from sim_plant import simulate
    ev = objective.build_evaluator(objective.CurveProblem(duration=12.0, road_seeds=(7, 8),
                                                          discard_s=3.0))
    X, F = front.curve_front(ev, pop_size=12, n_gen=4, seed=3)
    assert np.all(np.diff(F[:, 1]) >= 0)
    # Non-dominated: along rising travel, comfort never rises.
    assert np.all(np.diff(F[:, 0]) <= 1e-12)
    plant, dt = ev.plant, ev.dt
    for i in (0, len(X) - 1):
        packed = ev.pack(X[i:i + 1])
        a_w, tr = [], []
        for road in ev.roads:
            res = simulate.simulate_batch(plant, dt, road, laws.CURVE, packed)
            a_w.append(metrics.weighted_rms(res.sprung_accel[0], 1 / dt, discard_s=3.0))
            tr.append(np.sqrt(np.mean(res.deflection[0, 3000:, 0] ** 2)))
        assert F[i, 0] == pytest.approx(np.mean(a_w), rel=1e-6)
        assert F[i, 1] == pytest.approx(np.mean(tr), rel=1e-6)


@pytest.mark.slow
def test_tool_writes_its_report(tmp_path, capsys):
    out = tmp_path / 'lim'
    assert damper_limit.main(['--out', str(out), '--seeds', '2', '--duration', '6',
                              '--sweep', '2', '--sequence-duration', '0', '--front', '0',
                              '--no-figures']) == 0
    text = (out / 'limit.md').read_text()
    assert '| SH-ADD alpha=9.27 |' in text and 'share of the gap' in text
    assert sorted(p.name for p in out.iterdir()) == ['limit.md', 'limit.yaml']
