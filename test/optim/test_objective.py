"""The curve objective against closed forms; common random numbers, constraints, executors.

Also: the feasibility-first rule, the constant scan, serial / process / dask executors.
"""

import math
import sys

import numpy as np
import pytest

from damper_control.optim import executors, objective as ob
from damper_control.core.metrics import weighting_response

# Table 1 quarter car and the road of eq. 4, restated from the paper (not from config).
MS, MU, KS, KT = 400.0, 50.0, 20000.0, 250000.0
N0, N00, GQ_D = 0.1, 0.011, 1024e-6


def _stationary_figures(c, speed, gq=GQ_D):
    """Exact stationary (Wk accel RMS, travel RMS, tyre load RMS) of the linear quarter car.

    Transfer functions of eq. 1-3 with a constant damper c, the one-sided temporal road PSD
    of eq. 4, S(f) = (2 pi n0)^2 Gq u / ((2 pi n00 u)^2 + (2 pi f)^2), integrated over f.
    """
    f = np.logspace(-3, math.log10(500.0), 40001)
    s = 2j * math.pi * f
    d = (MS * s**2 + c * s + KS) * (MU * s**2 + c * s + KS + KT) - (c * s + KS) ** 2
    zs = KT * (c * s + KS) / d
    zu = KT * (MS * s**2 + c * s + KS) / d
    a = 2 * math.pi * N00 * speed
    road = (2 * math.pi * N0) ** 2 * gq * speed / (a**2 + (2 * math.pi * f) ** 2)

    def rms(h):
        return math.sqrt(np.trapezoid(np.abs(h) ** 2 * road, f))
    return (rms(s**2 * zs * weighting_response('Wk', f)), rms(zs - zu), rms(KT * (1 - zu)))


@pytest.fixture(scope='module')
def long_evaluator():
    # 8 roads x 50 s: enough record for a few-percent statistical agreement with the exact
    # stationary values (the RMS of one road scatters by ~4 % (comfort, tyre load) and ~7 %
    # (travel, dominated by the body mode) around them).
    return ob.build_evaluator(ob.CurveProblem(duration=50.0, road_seeds=tuple(range(1, 9))))


@pytest.fixture(scope='module')
def short_evaluator():
    return ob.build_evaluator(ob.CurveProblem(duration=6.0, road_seeds=(3,)))


def test_constant_damper_figures_match_the_stationary_closed_form(long_evaluator):
    # c_min and c_max as flat curves, one batch. Each figure is the mean over 8 roads of the
    # RMS over 47 s; the exact values are stationary expectations. The mean of 8 scatters by
    # ~1.5 % (comfort, tyre load) and ~2.5 % (travel) (1 sigma): tolerances of 3+ sigma.
    # A wrong weighting, axis, unit, sign or discard fails this.
    fig = long_evaluator.evaluate_constants([500.0, 2000.0])
    for i, c in enumerate((500.0, 2000.0)):
        exact = _stationary_figures(c, 50.0 / 3.6)
        got = (fig.comfort[i], fig.travel_rms[i], fig.tyre_load_rms[i])
        for name, g, e, tol in zip(('comfort', 'travel', 'tyre load'), got, exact,
                                   (0.05, 0.08, 0.05)):
            assert g == pytest.approx(e, rel=tol), (c, name, g, e)
    # The stationary ordering the notes report: c_min far more comfortable than c_max.
    assert fig.comfort[0] < 0.8 * fig.comfort[1]


def test_common_random_numbers_particles_do_not_interact(short_evaluator):
    # Every particle sees the same road: a particle's figures are the same alone or in any
    # batch, bit for bit, and a repeated particle gets the same figures in one batch.
    rng = np.random.default_rng(5)
    lo, hi = short_evaluator.bounds
    x = lo + rng.random((5, lo.size)) * (hi - lo)
    x = np.vstack([x, x[2]])
    batch = short_evaluator.evaluate(x)
    assert batch.comfort[2] == batch.comfort[5]
    for i in (0, 3):
        alone = short_evaluator.evaluate(x[i:i + 1])
        assert alone.comfort[0] == batch.comfort[i]
        assert alone.travel_rms[0] == batch.travel_rms[i]
        assert alone.tyre_load_rms[0] == batch.tyre_load_rms[i]
    # A fresh evaluator of the same problem builds the same road (seeded), same figures.
    again = ob.build_evaluator(short_evaluator.problem).evaluate(x[:1])
    assert again.comfort[0] == batch.comfort[0]
    # A different road seed gives different figures.
    other = ob.build_evaluator(ob.CurveProblem(duration=6.0, road_seeds=(4,)))
    assert other.evaluate(x[:1]).comfort[0] != batch.comfort[0]


def test_several_road_seeds_average_the_single_roads():
    x = np.full((1, 8), 800.0)
    both = ob.build_evaluator(ob.CurveProblem(duration=5.0, road_seeds=(1, 2))).evaluate(x)
    one = [ob.build_evaluator(ob.CurveProblem(duration=5.0, road_seeds=(s,))).evaluate(x)
           for s in (1, 2)]
    assert both.comfort[0] == pytest.approx(0.5 * (one[0].comfort[0] + one[1].comfort[0]),
                                            rel=1e-12)
    assert both.travel_rms[0] == pytest.approx(
        0.5 * (one[0].travel_rms[0] + one[1].travel_rms[0]), rel=1e-12)


def test_a_flat_curve_is_the_constant_damper(short_evaluator):
    # A multipoint curve with all coefficients c is the constant c.
    x = np.full((2, 8), 900.0)
    x[1] = 1700.0
    assert np.array_equal(short_evaluator.evaluate(x).comfort,
                          short_evaluator.evaluate_constants([900.0, 1700.0]).comfort)


def _figs(comfort, travel, tyre):
    return ob.Figures(np.array(comfort, float), np.array(travel, float),
                      np.array(tyre, float))


def test_feasibility_first_rule():
    cons = ob.Constraints(max_travel_rms=0.02, max_tyre_load_rms=2000.0)
    # 0: feasible, poor comfort; 1: feasible, good; 2: infeasible by 10 % travel but the
    # best comfort; 3: infeasible by 50 % tyre load; 4: infeasible in both (10 % + 10 %).
    f = _figs([5.0, 1.0, 0.1, 0.2, 0.3], [0.019, 0.02, 0.022, 0.01, 0.022],
              [1000, 2000, 1500, 3000, 2200])
    v = cons.violation(f)
    assert v == pytest.approx([0, 0, 0.1, 0.5, 0.2])
    cost = cons.cost(f)
    assert cost[1] < cost[0] < cost[2] < cost[4] < cost[3]
    assert np.array_equal(cost[:2], f.comfort[:2])
    # No constraints: the cost is the comfort figure.
    assert np.array_equal(ob.Constraints().cost(f), f.comfort)


@pytest.mark.parametrize('kwargs, key', [
    ({'model': 'bus'}, 'model'), ({'form': 'spline'}, 'form'),
    ({'road_grade': 'Z'}, 'road grade'), ({'speed_kmh': 0.0}, 'speed_kmh'),
    ({'duration': -1.0}, 'duration'), ({'road_seeds': ()}, 'road_seeds'),
    ({'road_seeds': (1.5,)}, 'road_seeds'), ({'discard_s': 10.0, 'duration': 5.0},
                                             'discard_s'),
    ({'dt': 0.0}, 'dt')])
def test_problem_validation_names_the_key(kwargs, key):
    with pytest.raises(ob.ObjectiveError, match=key):
        ob.CurveProblem(**kwargs)


def test_constraint_validation_names_the_key():
    with pytest.raises(ob.ObjectiveError, match='max_travel_rms'):
        ob.Constraints(max_travel_rms=-0.01)
    with pytest.raises(ob.ObjectiveError, match='max_tyre_load_rms'):
        ob.Constraints(max_tyre_load_rms=float('nan'))


def test_objective_is_vectorised_and_checks_shapes(short_evaluator):
    objective = ob.CurveObjective(short_evaluator)
    lo, hi = objective.bounds
    x = np.linspace(lo, hi, 4)
    cost = objective(x)
    assert cost.shape == (4,)
    assert np.array_equal(cost, short_evaluator.evaluate(x).comfort)
    assert np.array_equal(x, np.linspace(lo, hi, 4))  # input not modified
    with pytest.raises(ob.ObjectiveError, match='shape'):
        objective(np.zeros((3, 5)))


def test_constant_scan_matches_an_exhaustive_grid(short_evaluator):
    # With a travel limit that binds (below the travel RMS of c_min), the best constant is
    # the most comfortable feasible one. An exhaustive grid of 151 constants (step 10 N s/m)
    # is the reference; the scan's resolution is ~6 N s/m, so it must be at least as good
    # as the grid up to the cost change over one grid step.
    travel_c_min = short_evaluator.evaluate_constants([500.0]).travel_rms[0]
    cons = ob.Constraints(max_travel_rms=0.85 * travel_c_min)
    objective = ob.CurveObjective(short_evaluator, cons)
    scan = ob.scan_constants(objective)
    assert scan.feasible
    assert scan.c.min() == 500.0 and scan.c.max() == 2000.0
    grid = np.linspace(500.0, 2000.0, 151)
    gcost = cons.cost(short_evaluator.evaluate_constants(grid))
    g = int(np.argmin(gcost))
    assert gcost[g] < ob.INFEASIBLE_OFFSET
    assert grid[g] > 500.0  # the limit binds
    assert scan.cost[scan.best] <= gcost[g] + abs(gcost[g + 1] - gcost[g])
    assert abs(scan.best_c - grid[g]) <= 10.0
    # Unconstrained, the scan evaluates c_min and c_max and picks the lowest cost.
    free = ob.scan_constants(ob.CurveObjective(short_evaluator))
    assert free.cost[free.best] == free.cost.min()
    assert free.at(500.0)['comfort'] == short_evaluator.evaluate_constants([500.0]).comfort[0]


def _chunk_check(executor, evaluator):
    rng = np.random.default_rng(11)
    lo, hi = evaluator.bounds
    x = lo + rng.random((7, lo.size)) * (hi - lo)
    serial = ob.CurveObjective(evaluator).figures(x)
    other = ob.CurveObjective(evaluator, executor=executor).figures(x)
    for k in ('comfort', 'travel_rms', 'tyre_load_rms'):
        assert np.array_equal(getattr(serial, k), getattr(other, k)), k


@pytest.mark.slow
def test_process_executor_gives_the_serial_figures_bit_for_bit():
    evaluator = ob.build_evaluator(ob.CurveProblem(duration=2.0, road_seeds=(2,), discard_s=0.5))
    with executors.ProcessExecutor(2) as ex:
        assert ex.n_chunks == 2
        _chunk_check(ex, evaluator)


@pytest.mark.slow
def test_dask_executor_on_a_loopback_cluster_gives_the_serial_figures():
    distributed = pytest.importorskip('distributed')
    evaluator = ob.build_evaluator(ob.CurveProblem(duration=2.0, road_seeds=(2,), discard_s=0.5))
    # One worker process, one thread (start-up time); three chunks, so three tasks.
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, host='127.0.0.1',
                                  dashboard_address=None, processes=True) as cluster:
        with executors.DaskExecutor(cluster.scheduler_address) as ex:
            assert ex.n_chunks == 1
        with executors.DaskExecutor(cluster.scheduler_address, n_chunks=3) as ex:
            _chunk_check(ex, evaluator)


def test_a_map_like_gives_the_serial_figures_bit_for_bit():
    # scipy's workers=map model: one particle per task through any map-like callable.
    evaluator = ob.build_evaluator(ob.CurveProblem(duration=2.0, road_seeds=(2,), discard_s=0.5))
    calls = []

    def mapper(fn, items):
        calls.append(len(items))
        return map(fn, items)
    _chunk_check(executors.MapExecutor(mapper), evaluator)
    assert calls == [7]


def test_dask_missing_is_a_clear_error(monkeypatch):
    monkeypatch.setitem(sys.modules, 'distributed', None)
    assert not executors.dask_available()
    with pytest.raises(executors.ObjectiveError, match=r'pip install .dask\[distributed\]'):
        executors.DaskExecutor('tcp://127.0.0.1:1')


def test_make_executor_rejects_both_and_bad_workers():
    with pytest.raises(ob.ObjectiveError, match='choose one'):
        executors.make_executor(2, 'tcp://127.0.0.1:8786')
    with pytest.raises(ob.ObjectiveError, match='workers'):
        executors.make_executor(0)
    assert isinstance(executors.make_executor(), executors.SerialExecutor)


def test_truck_cost_is_the_cabin_vibration_total_value_of_a_recorded_run(tmp_path):
    # The objective's truck cost (kernel, mid-range c_ref) against the bag path: run the
    # passive truck, write its bag, and take the comfort figure of the recorded series.
    from damper_control.tools.analysis import series_metrics
    from damper_control.bag import read_series
    from damper_control.tools.run_bag import write_run_bag
    from damper_control.tools.inproc import run_inproc
    from sim_plant.scenario import Scenario
    problem = ob.CurveProblem(model='truck', duration=12.0, road_seeds=(4,))
    assert problem.discard_s == 6.0
    ev = ob.build_evaluator(problem)
    assert ob.cost_name(ev.plant) == ob.COST_NAME_VTV
    fig = ev.evaluate_constants([800.0])
    run = run_inproc(Scenario(model='truck', strategy='passive', passive_c=800.0,
                              duration=12.0, seed=4))
    write_run_bag(tmp_path / 'bag', run)
    m = series_metrics(read_series(tmp_path / 'bag'), discard_s=6.0)
    assert m['we_roll_rms'] > 0.1 * m['wk_rms']  # two tracks: the cabin rolls
    assert fig.comfort[0] == pytest.approx(m['weighted_rms'], rel=2e-3)
    assert fig.comfort[0] > m['wk_rms'] * 1.001  # roll and pitch count
