"""optimize_curve: the file it writes, its round trip into the law, its errors, Ctrl-C."""

import csv
import dataclasses
import os
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from damper_control.cli import optimize_curve as cli
from damper_control.core import curves, laws, metrics
from damper_control.optim import objective as ob
from damper_control.optim import pso, runner
from damper_control.optim.margin import MARGIN_SEED0
from damper_control.tools.inproc import run_inproc
from sim_plant.scenario import Scenario

FAST = ['--duration', '6', '--discard', '2', '--particles', '6']


def _run(argv, capsys=None):
    rc = cli.main(argv)
    out = capsys.readouterr() if capsys is not None else None
    return rc, out


def _history(path):
    with open(path, newline='') as fh:
        return list(csv.DictReader(fh))


def test_writes_a_loadable_file_whose_curve_is_what_the_optimizer_scored(tmp_path, capsys):
    out = tmp_path / 'qc_D.yaml'
    argv = FAST + ['--iterations', '12', '--seed', '3', '--out', str(out)]
    rc, cap = _run(argv, capsys)
    assert rc == 0, cap.err
    # The summary, and a final progress line at the end of the budget (6 x 13 evaluations).
    assert 'wrote' in cap.out and 'evals 78/78' in cap.err.splitlines()[-1]
    curve, prov = curves.load_curve(str(out))
    assert curve.form == 'multipoint' and (curve.c_min, curve.c_max) == (500.0, 2000.0)
    for key, val in (('model', 'quarter_car'), ('form', 'multipoint'), ('road_grade', 'D'),
                     ('speed_kmh', 50.0), ('duration_s', 6.0), ('pso_seed', 3),
                     ('road_seeds', [3]), ('pso_schedule', 'ours'), ('pso_particles', 6),
                     ('pso_iterations', 12), ('pso_nfev', 78), ('pso_polish_fraction', 0.2),
                     ('complete', True), ('feasible', True)):
        assert prov[key] == val, key
    for key in ('date', 'best_cost', 'cost_c_min', 'cost_c_max', 'best_constant_c',
                'best_constant_cost', 'travel_rms', 'tyre_load_rms', 'command'):
        assert key in prov, key

    # Same arguments, same swarm: rerun the PSO here and compare with the file, exactly.
    problem = ob.CurveProblem(duration=6.0, discard_s=2.0, road_seeds=(3,))
    evaluator = ob.build_evaluator(problem)
    objective = ob.CurveObjective(evaluator)
    res = pso.minimize(objective, *objective.bounds,
                       np.random.default_rng([3, runner.PSO_STREAM]),
                       runner.pso_options('ours', particles=6, iterations=12))
    assert np.array_equal(curve.coefficients, res.x)
    assert prov['best_cost'] == res.fun
    assert (prov['pso_nit'], prov['pso_polish_steps']) == (res.nit, res.n_polish)
    # Round trip into the controller's law: the loaded curve is the optimizer's packed vector.
    v = np.linspace(-0.6, 0.6, 2401)
    packed = curves.pack_batch('multipoint', res.x[None, :])[0]
    assert np.array_equal(
        laws.evaluate(laws.CURVE, curve.packed, v, c_min=500.0, c_max=2000.0),
        laws.evaluate(laws.CURVE, packed, v, c_min=500.0, c_max=2000.0))
    # ... and run_scenario (inproc) on the same road measures the cost the file states.
    run = run_inproc(Scenario(curve=str(out), duration=6.0, seed=3))
    a_w = metrics.weighted_rms(run.result.sprung_accel[0], 1000.0, 'Wk', 2.0)
    assert a_w == pytest.approx(prov['best_cost'], rel=1e-12)

    # The history CSV beside it: one row per iteration plus the initial swarm, never rising.
    rows = _history(tmp_path / 'qc_D.history.csv')
    assert prov['history_csv'] == 'qc_D.history.csv'
    assert [int(r['iteration']) for r in rows] == list(range(res.nit + 1))
    phases = [r['phase'] for r in rows]
    assert phases.count('polish') == res.n_polish > 0 and phases[-1] == 'polish'
    best = [float(r['best_cost']) for r in rows]
    assert np.all(np.diff(best) <= 0) and best[-1] == res.fun
    assert np.array_equal(np.array(best), res.history)
    assert int(rows[-1]['nfev']) == res.nfev
    assert not os.path.exists(tmp_path / 'qc_D.partial.yaml')
    assert sorted(os.listdir(tmp_path)) == ['qc_D.history.csv', 'qc_D.yaml']
    # Readable like any file the user creates (umask), not mkstemp's owner-only 0o600.
    mask = os.umask(0o022)
    os.umask(mask)
    for name in ('qc_D.yaml', 'qc_D.history.csv'):
        assert os.stat(tmp_path / name).st_mode & 0o777 == 0o666 & ~mask, name


def test_the_file_is_a_ros2_parameter_file(tmp_path):
    # What controller_node --params-file reads: rclpy's parser accepts every value.
    rclpy_parameter = pytest.importorskip('rclpy.parameter')
    out = tmp_path / 'p.yaml'
    assert cli.main(FAST + ['--iterations', '1', '--quiet', '--max-tyre-load-rms', '5000',
                            '--out', str(out)]) == 0
    params = rclpy_parameter.parameter_dict_from_yaml_file(str(out))
    assert 'curve.coefficients' in params and 'provenance.best_cost' in params
    curve, prov = curves.load_curve(str(out))
    got = params['curve.coefficients'].value.double_array_value
    assert np.array_equal(np.array(got), curve.coefficients)
    assert params['provenance.road_seeds'].value.integer_array_value.tolist() == [1]
    assert len(params) > 40


def test_training_road_no_worse_than_the_best_constant_far_better_than_c_max(tmp_path):
    # The constants are inside the multipoint search space (flat curves); the figures of
    # all of them are on the same training road, through the same kernel path.
    out = tmp_path / 'c.yaml'
    rc = cli.main(['--duration', '10', '--iterations', '60', '--seed', '1', '--quiet',
                   '--out', str(out)])
    assert rc == 0
    _, prov = curves.load_curve(str(out))
    assert prov['best_cost'] <= prov['best_constant_cost']
    assert prov['best_cost'] < 0.8 * prov['cost_c_max']
    assert prov['best_constant_cost'] <= min(prov['cost_c_min'], prov['cost_c_max'])


@pytest.mark.parametrize('form', ['empirical', 'polynomial'])
def test_other_forms_round_trip(tmp_path, form):
    out = tmp_path / f'{form}.yaml'
    assert cli.main(FAST + ['--form', form, '--iterations', '2', '--quiet',
                            '--out', str(out)]) == 0
    curve, prov = curves.load_curve(str(out))
    assert curve.form == form and prov['form'] == form
    evaluator = ob.build_evaluator(ob.CurveProblem(form=form, duration=6.0, discard_s=2.0))
    assert evaluator.evaluate_packed(curve.packed).comfort[0] == prov['best_cost']


def test_grades_one_file_each(tmp_path, capsys):
    rc, cap = _run(FAST + ['--iterations', '2', '--grades', 'C,E', '--quiet',
                           '--out', str(tmp_path / 'qc_{grade}.yaml')], capsys)
    assert rc == 0, cap.err
    costs = {}
    for g in 'CE':
        _, prov = curves.load_curve(str(tmp_path / f'qc_{g}.yaml'))
        assert prov['road_grade'] == g
        assert (tmp_path / f'qc_{g}.history.csv').is_file()
        costs[g] = prov['cost_c_min']
    # Class E has 4^2 = 16 times the road PSD of class C: 4 times the acceleration (linear).
    assert costs['E'] / costs['C'] == pytest.approx(4.0, rel=0.15)
    # Without {grade}, the class is appended to the name.
    rc, cap = _run(FAST + ['--iterations', '1', '--grades', 'B,C', '--quiet',
                           '--out', str(tmp_path / 'x.yaml')], capsys)
    assert rc == 0 and (tmp_path / 'x_B.yaml').is_file() and (tmp_path / 'x_C.yaml').is_file()


def test_binding_travel_constraint(tmp_path, capsys):
    free = ob.build_evaluator(ob.CurveProblem(duration=6.0, discard_s=2.0))
    travel_c_min = free.evaluate_constants([500.0]).travel_rms[0]
    limit = 0.85 * travel_c_min
    out = tmp_path / 'k.yaml'
    rc, cap = _run(FAST + ['--iterations', '15', '--quiet', '--max-travel-rms', str(limit),
                           '--out', str(out)], capsys)
    assert rc == 0, cap.err
    _, prov = curves.load_curve(str(out))
    assert prov['feasible'] and prov['travel_rms'] <= limit
    assert prov['max_travel_rms'] == limit and 'feasibility first' in prov['constraint_rule']
    assert prov['best_constant_feasible'] and prov['best_constant_c'] > 500.0
    assert prov['best_constant_travel_rms'] <= limit < prov['travel_rms_c_min']
    # An impossible limit: exit code 1, and the result is not written as the curve (the
    # feasible one stays) but as the partial file, marked infeasible (issue 14).
    before = out.read_bytes()
    rc, cap = _run(FAST + ['--iterations', '2', '--quiet', '--max-travel-rms', '0.0001',
                           '--out', str(out), '--overwrite'], capsys)
    assert rc == 1 and 'CONSTRAINTS NOT MET' in cap.out and 'k.partial.yaml' in cap.out
    assert out.read_bytes() == before
    _, prov = curves.load_curve(str(tmp_path / 'k.partial.yaml'))
    assert prov['feasible'] is False and prov['best_constant_feasible'] is False
    assert prov['complete'] is True
    # run_scenario warns when it is loaded as a controller's curve.
    from damper_control.cli import run_scenario
    assert run_scenario.main(['--transport', 'inproc', '--duration', '0.05', '--curve',
                              str(tmp_path / 'k.partial.yaml'), '--out',
                              str(tmp_path / 'bag')]) == 0
    assert 'warning: --curve' in capsys.readouterr().err
    # Forced: written under the normal name.
    rc, cap = _run(FAST + ['--iterations', '2', '--quiet', '--max-travel-rms', '0.0001',
                           '--out', str(out), '--overwrite', '--allow-infeasible'], capsys)
    assert rc == 1 and 'CONSTRAINTS NOT MET' in cap.out
    assert curves.load_curve(str(out))[1]['feasible'] is False
    assert not (tmp_path / 'k.partial.yaml').exists()


@pytest.mark.slow
def test_travel_margin_from_the_spread_on_fresh_roads(tmp_path, capsys):
    from scipy import stats
    from sim_plant.simulate import simulate_batch
    from sim_plant.road import build_road
    from sim_plant.scenario import load_scenario_plant
    free = ob.build_evaluator(ob.CurveProblem(road_grade='E', duration=6.0, discard_s=2.0))
    limit = 0.9 * free.evaluate_constants([500.0]).travel_rms[0]
    margin = ['--road-grade', 'E', '--max-travel-rms', str(limit), '--margin-roads', '5',
              '--margin-window', '3', '--iterations', '4', '--quiet']
    provs = {}
    for z in ('0', '1', '2'):
        out = tmp_path / f'm{z}.yaml'
        rc, cap = _run(FAST + margin + ['--travel-margin-z', z, '--out', str(out)], capsys)
        assert rc == 0, cap.err
        provs[z] = prov = curves.load_curve(str(out))[1]
        assert prov['feasible'] and prov['max_travel_rms'] == limit
        assert prov['travel_rms'] <= prov['design_max_travel_rms'] * (1 + 1e-12)
        assert 'design travel limit' in cap.out
    p0, p2 = provs['0'], provs['2']
    assert p0['design_max_travel_rms'] == limit and not p0['design_capped_at_c_max']
    # The spread, measured again through the reference path (simulate_batch + metrics) on
    # the roads the provenance names: each a run_scenario road of window + discard seconds.
    c = p2['travel_spread_c']
    assert p2['travel_spread_roads'] == list(range(MARGIN_SEED0 + 1, MARGIN_SEED0 + 6))
    tr = []
    for seed in p2['travel_spread_roads']:
        plant, scn = load_scenario_plant(Scenario(strategy='curve', road_grade='E',
                                                  duration=5.0, seed=seed))
        flat = curves.pack_batch('multipoint', np.full((1, 8), c))
        res = simulate_batch(plant, scn.dt, build_road(scn, plant), laws.CURVE, flat,
                             c_ref=np.full((1, 1), 0.5 * (plant.c_min + plant.c_max)))
        tr.append(metrics.rms(res.deflection[0, int(round(2.0 / scn.dt)):, 0]))
    cv_w = np.std(tr, ddof=1) / np.mean(tr)
    assert p2['travel_spread_cv_window'] == pytest.approx(cv_w, rel=1e-6)
    # One training road of 6 - 2 s against 3 s windows: the training noise adds 3/4.
    assert p2['travel_spread_cv'] == pytest.approx(cv_w * np.sqrt(1 + 3 / 4), rel=1e-9)
    # The design limit tightens with z; a curve on it meets the limit on a fresh window
    # with probability >= Phi(z) (normal approximation), unless capped at c_max.
    for z in ('1', '2'):
        p = provs[z]
        assert p['design_max_travel_rms'] < limit
        if not p['design_capped_at_c_max']:
            assert p['design_max_travel_rms'] == pytest.approx(
                limit / (1 + int(z) * p['travel_spread_cv']), rel=1e-12)
            assert p['p_window_within_limit'] >= stats.norm.cdf(int(z)) - 1e-12
    assert provs['2']['design_max_travel_rms'] <= provs['1']['design_max_travel_rms']
    # An impossible margin is capped at c_max's travel (+1 %): still a feasible problem.
    rc, cap = _run(FAST + margin + ['--travel-margin-z', '1000', '--out',
                                    str(tmp_path / 'cap.yaml')], capsys)
    p = curves.load_curve(str(tmp_path / 'cap.yaml'))[1]
    assert rc == 0 and p['design_capped_at_c_max'] and 'capped' in cap.out
    assert p['design_max_travel_rms'] == pytest.approx(1.01 * p['travel_rms_c_max'], rel=1e-12)


@pytest.mark.parametrize('extra, message', [
    (['--travel-margin-z', '2'], '--travel-margin-z: needs --max-travel-rms'),
    (['--max-travel-rms', '0.05', '--travel-margin-z', '-1'], '--travel-margin-z'),
    (['--margin-roads', '1'], '--margin-roads'),
    (['--margin-window', '0'], '--margin-window'),
    (['--road-grade', 'Z'], 'ISO 8608'),
    (['--grades', 'B,X'], 'ISO 8608'),
    (['--grades', 'B,B'], 'twice'),
    (['--particles', '0'], '--particles'),
    (['--iterations', '-1'], '--iterations'),
    (['--speed-kmh', '0'], '--speed-kmh'),
    (['--duration', '2', '--discard', '3'], '--discard'),
    (['--dt', '0.5'], '--dt'),
    (['--road-seeds', '0'], '--road-seeds'),
    (['--workers', '0'], '--workers'),
    (['--workers', '2', '--dask', 'tcp://127.0.0.1:1'], 'choose one'),
    (['--max-travel-rms', '-1'], '--max-travel-rms'),
    (['--max-tyre-load-rms', 'nan'], '--max-tyre-load-rms'),
    (['--spread-tol', '0'], '--spread-tol'),
    (['--polish', '1'], '--polish'),
    (['--plant-config', 'none.yaml'], '--plant-config'),
    (['--plant-config', 'config/truck_vehicle.yaml', '--set', 'damper.nothing=1'],
     'damper.nothing'),
])
def test_bad_arguments_fail_before_any_work(tmp_path, capsys, monkeypatch, extra, message):
    def no_work(*a, **k):
        raise AssertionError('work started')
    monkeypatch.setattr(ob, 'build_evaluator', no_work)
    out = tmp_path / 'o.yaml'
    rc, cap = _run(FAST + extra + ['--out', str(out)], capsys)
    assert rc == 2
    assert message in cap.err and 'optimize_curve: error:' in cap.err
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize('where', ['file.txt/o.yaml', 'file.txt/a/o.yaml', 'isdir', 'o.txt'])
def test_unwritable_output_fails_before_any_work(tmp_path, capsys, monkeypatch, where):
    monkeypatch.setattr(ob, 'build_evaluator', lambda *a, **k: pytest.fail('work started'))
    (tmp_path / 'file.txt').write_text('x')
    (tmp_path / 'isdir').mkdir()
    rc, cap = _run(FAST + ['--out', str(tmp_path / where)], capsys)
    assert rc == 2 and '--out' in cap.err
    assert sorted(os.listdir(tmp_path)) == ['file.txt', 'isdir']


def test_dask_missing_is_an_argument_error(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, 'distributed', None)
    rc, cap = _run(FAST + ['--dask', 'tcp://127.0.0.1:1', '--out', str(tmp_path / 'o.yaml')],
                   capsys)
    assert rc == 2 and "pip install 'dask[distributed]'" in cap.err


def test_ctrl_c_leaves_no_half_file_and_saves_the_best_so_far(tmp_path, capsys, monkeypatch):
    real = pso.minimize
    seen = []

    def interrupted(objective, lower, upper, rng, options, x0=None, callback=None):
        def cb(state):
            callback(state)
            seen.append(state)
            if state.iteration == 4:
                raise KeyboardInterrupt
        return real(objective, lower, upper, rng, options, x0=x0, callback=cb)
    monkeypatch.setattr(pso, 'minimize', interrupted)
    out = tmp_path / 'qc.yaml'
    rc, cap = _run(FAST + ['--iterations', '50', '--out', str(out)], capsys)
    assert rc == 130
    assert not out.exists() and not (tmp_path / 'qc.history.csv').exists()
    partial = tmp_path / 'qc.partial.yaml'
    assert f'saved to {partial}' in cap.err and 'iteration 4' in cap.err
    curve, prov = curves.load_curve(str(partial))
    assert prov['complete'] is False and prov['pso_nit'] == 4
    assert np.array_equal(curve.coefficients, seen[-1].best_x)
    assert prov['best_cost'] == seen[-1].best_cost
    assert sorted(os.listdir(tmp_path)) == ['qc.partial.history.csv', 'qc.partial.yaml']


def _signal_a_run(argv, sig, ready_lines):
    """Run optimize_curve in a process, signal it after ``ready_lines`` stderr lines.

    ``-> (exit code, those lines, the rest of stderr)``; default SIGINT handling restored,
    in case the test runner's parent ignores it.
    """
    code = textwrap.dedent(f'''
        import signal, sys
        signal.signal(signal.SIGINT, signal.default_int_handler)
        from damper_control.cli.optimize_curve import main
        sys.exit(main({argv!r}))
    ''')
    proc = subprocess.Popen([sys.executable, '-c', code], stderr=subprocess.PIPE, text=True,
                            stdout=subprocess.DEVNULL)
    try:
        lines = [proc.stderr.readline() for _ in range(ready_lines)]
        proc.send_signal(sig)
        rest = proc.stderr.read()
        rc = proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    return rc, lines, rest


@pytest.mark.parametrize('sig, expected', [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
@pytest.mark.slow
def test_sigint_to_a_running_process(tmp_path, sig, expected):
    # A real Ctrl-C: SIGINT to a running optimize_curve; SIGTERM (what timeout, systemd and
    # job schedulers send) saves the partial file the same way (issue 14).
    out = tmp_path / 'qc.yaml'
    rc, (line,), rest = _signal_a_run(FAST + ['--iterations', '100000', '--out', str(out)],
                                      sig, 1)
    assert ' it ' in line, line  # the first progress line: the PSO is running
    assert rc == expected and 'Traceback' not in rest, rest
    assert 'interrupted' in rest and 'qc.partial.yaml' in rest
    assert not out.exists()
    assert sorted(os.listdir(tmp_path)) == ['qc.partial.history.csv', 'qc.partial.yaml']
    curves.load_curve(str(tmp_path / 'qc.partial.yaml'))


def test_ctrl_c_with_cells_as_tasks_stops_the_workers_and_leaves_no_half_file(tmp_path):
    out = tmp_path / 'set.yaml'
    argv = FAST + ['--particles', '4', '--iterations', '100000', '--grades', 'C,E',
                   '--speeds', '30', '--default-grade', 'E', '--workers', '2', '--quiet',
                   '--out', str(out)]
    rc, sent, rest = _signal_a_run(argv, signal.SIGINT, 2)
    assert all('sent to processes:2' in line for line in sent), sent
    # Exit at once: the running cells (minutes each) are not waited for.
    assert rc == 130 and 'Traceback' not in rest, rest
    assert '0 of 2 cells complete' in rest
    assert os.listdir(tmp_path) == ['set.cells'] and os.listdir(tmp_path / 'set.cells') == []


def test_schedules_map_to_pso_options(tmp_path):
    def opts(schedule, polish=None):
        return runner.pso_options(schedule, particles=7, iterations=40, polish=polish)
    assert opts('ours') == dataclasses.replace(pso.IMPROVED_OPTIONS, n_particles=7, max_iter=40)
    paper = opts('paper')
    assert paper.polish == 0.0 and paper.restarts == 0
    assert opts('ours', polish=0.0).polish == 0.0
    assert opts('paper', polish=0.3).polish == 0.3
    assert paper.inertia == pso.ExponentialInertia(0.9, 0.4, 25.0)
    assert (paper.n_particles, paper.max_iter, paper.c1, paper.c2) == (7, 40, 2.0, 2.0)
    assert opts('linear').inertia == pso.LinearInertia(0.9, 0.4, 40)
    assert isinstance(opts('constant').inertia, pso.ConstantInertia)
    # The CLI's options reach the jobs unchanged.
    args = cli.build_parser().parse_args(['--out', str(tmp_path / 'x.yaml'), '--iterations', '40',
                                          '--particles', '7', '--schedule', 'paper',
                                          '--polish', '0.3'])
    plan = cli.validate(args, 'optimize_curve')
    assert plan.jobs[0].options == opts('paper', polish=0.3)


def test_speeds_write_one_curve_set_of_the_cells(tmp_path, capsys):
    from damper_control.core import curve_set as cs_mod
    out = tmp_path / 'set.yaml'
    argv = FAST + ['--iterations', '1', '--particles', '3', '--grades', 'C,E', '--speeds',
                   '30,90', '--default-grade', 'E', '--max-travel-rms', '0.05', '--quiet',
                   '--allow-infeasible', '--out', str(out)]
    rc, cap = _run(argv, capsys)
    assert rc in (0, 1), cap.err
    assert cap.err.count('optimize_curve: cell ') == 4 and 'cell 4/4 (E, 90 km/h)' in cap.err
    cset = cs_mod.load_curve_set(str(out))
    assert cset.grades == ('C', 'E') and cset.speeds_kmh.tolist() == [30.0, 90.0]
    assert cset.constraint == {'max_travel_rms': 0.05} and cset.default_grade == 'E'
    v = np.linspace(-0.5, 0.5, 21)
    for g in 'CE':
        for s in (30.0, 90.0):
            key = cs_mod.cell_key(g, s)
            cell, prov = curves.load_curve(str(tmp_path / 'set.cells' / f'{key}.yaml'))
            assert np.array_equal(cset.curve(g, s)(v), cell(v))
            assert prov['speed_kmh'] == s and prov['road_grade'] == g
            assert cset.cell_provenance[key]['best_cost'] == prov['best_cost']
    # Class E at 90 km/h has 3 times the road velocity PSD of 30 km/h: its c_min cost is
    # higher by about sqrt(3) (linear plant, the Wk weighting flattens it a little).
    hi = cset.cell_provenance['E_90']['cost_c_min'] / cset.cell_provenance['E_30']['cost_c_min']
    assert 1.3 < hi < 1.9
    # The same command again (a note added) reuses the complete cells.
    rc, cap = _run(argv + ['--note', 'reduced budget', '--overwrite'], capsys)
    assert cap.err.count('reused from') == 4
    assert cs_mod.load_curve_set(str(out)).provenance['note'] == 'reduced budget'


def test_a_cell_is_not_reused_once_an_input_file_changed(tmp_path, capsys):
    # The same command line over a plant configuration whose content changed: the cell was
    # made from other inputs, so it is run again (issue 25: a cache keyed by its inputs).
    from damper_control.core.paths import config_path
    cfg = tmp_path / 'vehicle.yaml'
    cfg.write_text(f'plant_node:\n  ros__parameters:\n    base: '
                   f'{config_path("quarter_car_vehicle.yaml")}\n', encoding='utf-8')
    argv = FAST + ['--iterations', '1', '--particles', '3', '--grades', 'E', '--speeds',
                   '90', '--default-grade', 'E', '--quiet', '--plant-config', str(cfg),
                   '--out', str(tmp_path / 'set.yaml')]
    rc, cap = _run(argv, capsys)
    assert rc == 0, cap.err
    rc, cap = _run(argv + ['--overwrite'], capsys)
    assert rc == 0 and cap.err.count('reused from') == 1, cap.err
    cfg.write_text(cfg.read_text(encoding='utf-8') + '    damper:\n      command_delay: 3\n',
                   encoding='utf-8')
    rc, cap = _run(argv + ['--overwrite'], capsys)
    assert rc == 0 and 'reused from' not in cap.err, cap.err


def test_a_cell_missing_its_constraint_leaves_the_set_unwritten(tmp_path, capsys):
    out = tmp_path / 'set.yaml'
    rc, cap = _run(FAST + ['--iterations', '0', '--particles', '2', '--grades', 'E',
                           '--speeds', '90', '--default-grade', 'E', '--max-travel-rms',
                           '0.001', '--quiet', '--out', str(out)], capsys)
    assert rc == 1 and 'not written' in cap.err
    assert not out.exists() and (tmp_path / 'set.cells' / 'E_90.partial.yaml').is_file()


def test_speeds_bad_arguments_fail_before_any_work(tmp_path, capsys):
    for extra, msg in ((['--speeds', '50,30'], 'increasing'), (['--speeds', '30,x'], 'number'),
                       (['--speeds', '30', '--grades', 'B,C'], 'default-grade')):
        rc, cap = _run(FAST + extra + ['--out', str(tmp_path / 's.yaml')], capsys)
        assert rc == 2 and msg in cap.err
        assert not (tmp_path / 's.yaml').exists()


@pytest.mark.slow
def test_plant_config_optimizes_on_the_vehicle_configuration(tmp_path, capsys):
    # The cost of the curve written is the vehicle configuration's (the model comes from the
    # file), not the ideal damper's; the provenance names the configuration and overrides.
    from damper_control.core.paths import config_path
    cfg = str(config_path('quarter_car_vehicle.yaml'))
    out = tmp_path / 'qcv_D.yaml'
    rc, cap = _run(FAST + ['--iterations', '1', '--plant-config', cfg, '--set',
                           'damper.valve_time_constant=0.02', '--out', str(out)], capsys)
    assert rc == 0, cap.err
    curve, prov = curves.load_curve(str(out))
    assert prov['plant_config'] == cfg and prov['model'] == 'quarter_car'
    assert prov['plant_overrides'] == ['damper.valve_time_constant=0.02']
    kw = dict(duration=6.0, discard_s=2.0, road_seeds=(1,))
    x = np.asarray(curve.coefficients)[None, :]
    real = ob.build_evaluator(ob.CurveProblem(
        plant_config=cfg, plant_overrides=(('damper.valve_time_constant', 0.02),), **kw))
    ideal = ob.build_evaluator(ob.CurveProblem(**kw))
    best = prov['best_cost']
    assert real.evaluate(x).comfort[0] == pytest.approx(best, rel=1e-12)
    assert abs(ideal.evaluate(x).comfort[0] / best - 1) > 1e-4
