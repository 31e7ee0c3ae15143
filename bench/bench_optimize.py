"""Bench: optimize_curve at the paper's budget, the three forms (Fig. 6), what the curve gains.

Parts (``--part``, default all):

full         the paper's full budget through the tool (500 iterations x 10 particles x 50 s
             quarter car at 1 kHz, class D, 50 km/h), wall time against the 60 s target;
executors    serial vs --workers 2 vs a loopback dask cluster, 50 iterations of the same;
forms        Fig. 6: best cost against iteration for multipoint, empirical, polynomial,
             full budget each, with the paper's algorithm and with ours;
proof        the multipoint curve against c_min, c_max and the best constant on the
             training road and on 10 fresh roads (seeds 101..110), and again at dt / 4 on
             fresh roads (the discretisation check);
constrained  the same with a binding travel limit (below the travel RMS of c_min);
schedules    paper / linear / constant / ours on the curve objective over 20 swarm seeds at a
             reduced budget (100 iterations x 10 particles x 10 s road): success rate and
             median evaluations to reach within 0.1 % of the best cost any run found;
schedules_travel  the same under the travel limit, where the optimum is inside the box.

Wall times depend on the machine's load (shared by several developers): the load average
is printed with every timing.
"""

import argparse
import contextlib
import dataclasses
import os
import sys
import tempfile
import time

import numpy as np

from damper_control.cli import optimize_curve as cli
from damper_control.core import curves
from damper_control.optim import objective as ob, pso

FRESH = tuple(range(101, 111))
TRAVEL_LIMIT = 0.030  # m: the travel RMS of c_min on the training road is ~0.036 m


def load():
    return '/'.join(f'{x:.2f}' for x in os.getloadavg())


def header(title):
    print(f'\n== {title} (cpus {os.cpu_count()}, load {load()}) ==')
    sys.stdout.flush()


@contextlib.contextmanager
def timed(label):
    t0, c0 = time.perf_counter(), time.process_time()
    yield
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    print(f'{label}: wall {wall:.1f} s, cpu (this process) {cpu:.1f} s, load after {load()}')
    sys.stdout.flush()


def part_full(tmp):
    header('full budget: optimize_curve 500 x 10 x 50 s, quarter car, class D, 50 km/h')
    out = os.path.join(tmp, 'full_D.yaml')
    argv = ['--model', 'quarter_car', '--form', 'multipoint', '--road-grade', 'D',
            '--speed-kmh', '50', '--duration', '50', '--iterations', '500', '--particles',
            '10', '--seed', '1', '--quiet', '--out', out]
    with timed('optimize_curve (serial, target <= 60 s)'):
        rc = cli.main(argv)
    _, prov = curves.load_curve(out)
    print(f'exit {rc}; PSO {prov["pso_nfev"]} evaluations, tool wall {prov["wall_time_s"]} s')


def part_executors():
    header('executors: 50 iterations x 10 particles x 50 s')
    ev = ob.build_evaluator(ob.CurveProblem(duration=50.0))
    opts = pso.PsoOptions(max_iter=50)
    results = {}

    def run(name, executor):
        with executor:
            objective = ob.CurveObjective(ev, executor=executor)
            objective(np.tile(objective.bounds[0], (10, 1)))  # warm-up: spawn, imports, jit
            with timed(f'{name:<28}'):
                results[name] = pso.minimize(objective, *objective.bounds,
                                             np.random.default_rng(0), opts).fun
    run('serial', ob.SerialExecutor())
    run('--workers 2', ob.ProcessExecutor(2))
    if ob.dask_available():
        import distributed
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, host='127.0.0.1',
                                      dashboard_address=None) as cluster:
            run('dask (2 workers x 1 thread)', ob.DaskExecutor(cluster.scheduler_address))
    else:
        print('dask: not installed, skipped')
    print('same best cost everywhere:', len(set(results.values())) == 1, results)


def fig6():
    """Fig. 6 for the paper's algorithm and ours: ``-> {(form, algorithm): PsoResult}``."""
    header('Fig. 6: best cost (m/s^2) against iteration, 500 x 10 x 50 s, class D, seed 1')
    marks = [0, 1, 2, 5, 10, 20, 40, 60, 80, 100, 150, 200, 300, 400]
    algorithms = {'paper': pso.PsoOptions(), 'ours': pso.IMPROVED_OPTIONS}
    rows = {}
    for form in curves.FORMS:
        ev = ob.build_evaluator(ob.CurveProblem(form=form, duration=50.0))
        objective = ob.CurveObjective(ev)
        for name, options in algorithms.items():
            with timed(f'{form:<11} {name:<5}'):
                res = pso.minimize(objective, *objective.bounds,
                                   np.random.default_rng([1, cli.PSO_STREAM]), options)
            rows[form, name] = res
    keys = list(rows)
    print('iteration  ' + '  '.join(f'{f[:5] + "/" + a:>11}' for f, a in keys))
    for m in marks:
        print(f'{m:>9}  ' + '  '.join(f'{rows[k].history[min(m, rows[k].nit)]:11.5f}'
                                      for k in keys))
    print(f'{"final":>9}  ' + '  '.join(f'{rows[k].fun:11.5f}' for k in keys))
    for (f, a), r in rows.items():
        h = r.history
        settle = int(np.argmax(h <= h[-1] * (1 + 1e-3)))
        print(f'{f} / {a}: final {h[-1]:.5f} after {r.nfev} evaluations ({r.nit} iterations, '
              f'{r.n_polish} of them polish steps), within 0.1 % of it from iteration '
              f'{settle}')
    return rows


def _compare(label, x, constraints, seeds, dt=None, constant=None):
    """Print curve vs constants on roads; return the figures."""
    ev = ob.build_evaluator(ob.CurveProblem(duration=50.0, road_seeds=seeds, dt=dt))
    objective = ob.CurveObjective(ev, constraints)
    curve = objective.figures(np.asarray(x)[None, :])
    consts = [500.0, 2000.0] + ([] if constant is None else [constant])
    cf = objective.constant_figures(consts)
    c_min, c_max = cf.comfort[0], cf.comfort[1]
    better = min(c_min, c_max)
    line = (f'{label}: curve {curve.comfort[0]:.5f} (travel {curve.travel_rms[0]:.4f} m, '
            f'tyre {curve.tyre_load_rms[0]:.0f} N) | c_min {c_min:.5f} (travel '
            f'{cf.travel_rms[0]:.4f}) | c_max {c_max:.5f} | curve vs better passive '
            f'{100 * (curve.comfort[0] / better - 1):+.2f} %, vs c_max '
            f'{100 * (curve.comfort[0] / c_max - 1):+.1f} %')
    if constant is not None:
        gain = 100 * (curve.comfort[0] / cf.comfort[2] - 1)
        line += (f' | constant {constant:.1f}: {cf.comfort[2]:.5f} (travel '
                 f'{cf.travel_rms[2]:.4f}), curve vs it {gain:+.2f} %')
    print(line)
    sys.stdout.flush()
    return curve, cf


def _optimize(constraints, iterations=500):
    ev = ob.build_evaluator(ob.CurveProblem(duration=50.0))
    objective = ob.CurveObjective(ev, constraints)
    scan = ob.scan_constants(objective)
    with timed('PSO 500 x 10 x 50 s'):
        # The tool's default algorithm (ours), as the shipped curves were made.
        res = pso.minimize(objective, *objective.bounds,
                           np.random.default_rng([1, cli.PSO_STREAM]),
                           dataclasses.replace(pso.IMPROVED_OPTIONS, max_iter=iterations))
    return res, scan


def part_proof(res=None):
    header('proof: multipoint curve vs passive settings (class D, 50 km/h, 50 s roads)')
    cons = ob.Constraints()
    if res is None:
        res, scan = _optimize(cons)
    else:
        scan = ob.scan_constants(ob.CurveObjective(
            ob.build_evaluator(ob.CurveProblem(duration=50.0))))
    print(f'curve x = {np.round(res.x, 1).tolist()}')
    print(f'best constant on the training road: c = {scan.best_c:.1f} N s/m, cost '
          f'{scan.cost[scan.best]:.5f}; curve {res.fun:.5f} '
          f'({100 * (res.fun / scan.cost[scan.best] - 1):+.2f} %)')
    _compare('training road (seed 1)        ', res.x, cons, (1,), constant=scan.best_c)
    _compare('fresh roads (mean of 101..110)', res.x, cons, FRESH, constant=scan.best_c)
    for s in FRESH[:3]:
        _compare(f'  fresh road {s}              ', res.x, cons, (s,))
    _compare('fresh roads at dt = 0.25 ms   ', res.x, cons, FRESH, dt=0.00025,
             constant=scan.best_c)


def part_constrained():
    header(f'constrained: travel RMS <= {TRAVEL_LIMIT} m (c_min has ~0.036 m)')
    cons = ob.Constraints(max_travel_rms=TRAVEL_LIMIT)
    res, scan = _optimize(cons)
    bf = scan.figures.row(scan.best)
    print(f'curve x = {np.round(res.x, 1).tolist()}, cost {res.fun:.5f} '
          f'(feasible {res.fun < ob.INFEASIBLE_OFFSET})')
    print(f'best feasible constant: c = {scan.best_c:.1f} N s/m, cost {bf["comfort"]:.5f}, '
          f'travel {bf["travel_rms"]:.4f} m; curve vs it '
          f'{100 * (res.fun / bf["comfort"] - 1):+.2f} %')
    _compare('training road (seed 1)        ', res.x, cons, (1,), constant=scan.best_c)
    _compare('fresh roads (mean of 101..110)', res.x, cons, FRESH, constant=scan.best_c)
    _compare('fresh roads at dt = 0.25 ms   ', res.x, cons, FRESH, dt=0.00025,
             constant=scan.best_c)


def part_schedules(n_seeds=20, iterations=100, duration=10.0, constraints=None):
    """``constraints``: None, or 'binding' for a travel limit at 85 % of c_min's travel."""
    ev = ob.build_evaluator(ob.CurveProblem(duration=duration))
    label = ''
    cons = ob.Constraints()
    if constraints == 'binding':
        c_min_travel = float(ev.evaluate_constants([ev.plant.c_min]).travel_rms[0])
        cons = ob.Constraints(max_travel_rms=0.85 * c_min_travel)
        label = (f', travel RMS <= {cons.max_travel_rms:.4f} m (85 % of the '
                 f'c_min travel {c_min_travel:.4f} m)')
    header(f'schedules on the curve objective{label}: {n_seeds} swarm seeds, {iterations} x '
           f'10 x {duration:g} s road (seed 1), reduced budget')
    objective = ob.CurveObjective(ev, cons)
    base = pso.PsoOptions(max_iter=iterations)
    schedules = {
        'paper': base,
        'linear': dataclasses.replace(base, inertia=pso.LinearInertia(0.9, 0.4, iterations)),
        'constant': dataclasses.replace(base, inertia=pso.ConstantInertia()),
        'ours': dataclasses.replace(pso.IMPROVED_OPTIONS, max_iter=iterations),
    }
    traces = {}
    with timed('all runs'):
        for name, opts in schedules.items():
            traces[name] = []
            for seed in range(n_seeds):
                rec = []
                pso.minimize(objective, *objective.bounds, np.random.default_rng(seed), opts,
                             callback=lambda s, rec=rec: rec.append((s.nfev, s.best_cost)))
                traces[name].append(np.array(rec))
    best = min(t[-1, 1] for ts in traces.values() for t in ts)
    target = best * (1 + 1e-3)
    print(f'best cost any run found {best:.5f}; target {target:.5f} (+0.1 %)')
    print(f'{"schedule":<9} {"success":>8} {"median evals":>13} {"median final":>13}')
    for name, ts in traces.items():
        evals = [t[np.argmax(t[:, 1] <= target), 0] if (t[:, 1] <= target).any() else np.inf
                 for t in ts]
        ok = np.isfinite(evals)
        med = np.median(np.array(evals)[ok]) if ok.any() else float('nan')
        print(f'{name:<9} {ok.sum():>4}/{len(ts):<3} {med:>13.0f} '
              f'{np.median([t[-1, 1] for t in ts]):>13.5f}')


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('--part', action='append',
                   choices=['full', 'executors', 'forms', 'proof', 'constrained', 'schedules',
                            'schedules_travel'])
    args = p.parse_args(argv)
    parts = args.part or ['full', 'executors', 'forms', 'proof', 'constrained', 'schedules',
                          'schedules_travel']
    with tempfile.TemporaryDirectory() as tmp:
        forms = None
        if 'full' in parts:
            part_full(tmp)
        if 'executors' in parts:
            part_executors()
        if 'forms' in parts:
            forms = fig6()
        if 'proof' in parts:
            part_proof(forms['multipoint', 'ours'] if forms else None)
        if 'constrained' in parts:
            part_constrained()
        if 'schedules' in parts:
            part_schedules()
        if 'schedules_travel' in parts:
            part_schedules(constraints='binding')
    return 0


if __name__ == '__main__':
    sys.exit(main())
