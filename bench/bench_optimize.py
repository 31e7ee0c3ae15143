"""Bench: optimize_curve at the paper's budget, the three forms (Fig. 6), what the curve gains.

Parts (``--part``, default all but ``set`` and ``cells``):

full         the kernels first: compile time (empty cache, then cached), ns per
             particle-step of today's series kernel + metrics beside the fused kernel, and
             the roofline ratio against a plain compiled multiply-add loop timed in the same
             run; then the paper's full budget through the tool (500 iterations x 10
             particles x 50 s at 1 kHz, class D, 50 km/h) for the quarter car (target 5 s)
             and the truck (target 30 s);
set          a truck curve set of 16 cells through the tool (``optimize_curve --grades
             B,C,D,E --speeds 30,50,70,90``, the paper's budget per cell; target 10 min);
             ``--set-iterations`` shortens it (a check of the path, not the figure);
executors    serial vs --workers 2 vs a loopback dask cluster, 50 iterations of the same;
cells        a quarter car set of 4 cells (C, E x 30, 90 km/h; 40 iterations x 10 particles
             x 20 s each) through the tool on a local dask cluster of 2 worker processes x 1
             thread: the cells one after the other, each spreading its particles over the
             workers (``--parallel particles``), against the cells as tasks (``--parallel
             cells``), and serially in this process; the cell files compared;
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
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from damper_control.cli import optimize_curve as cli
from damper_control.core import curves
from damper_control.optim import executors, objective as ob, pso, runner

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


# Paper budget: 500 iterations x 10 particles, 50 s of road at 1 kHz.
BUDGET_EVALS = 5007
FULL_TARGETS = {'quarter_car': 5.0, 'truck': 30.0}


def _fma_loop_source():
    """Return a plain compiled multiply-add loop: the machine's rate for the step's shape."""
    from damper_control.core.jit import njit, prange

    @njit(parallel=True)
    def fma_loop(mt, n_steps, chunks, out):
        # Per particle and step z = 1 + M^T x, x = z[:n]: the stacked product of the fused
        # step alone (contiguous columns, one particle at a time), nothing else.
        nq, rows = mt.shape
        for c in prange(chunks.shape[0] - 1):
            z = np.empty(rows)
            x = np.zeros(nq)
            for p in range(chunks[c], chunks[c + 1]):
                for k in range(n_steps):
                    for j in range(rows):
                        z[j] = 1.0
                    for q in range(nq):
                        xq = x[q]
                        for j in range(rows):
                            z[j] += mt[q, j] * xq
                    for j in range(nq):
                        x[j] = z[j]
                out[p] = x[0]
    return fma_loop


def _step_fmas(model):
    """Multiply-adds of one particle-step of the fused kernel, from the model's dimensions.

    Phi x costs n^2 in the model's states, 2 n in the modal basis (2 x 2 blocks).
    """
    pl = model.plant
    n, m, r, b = pl.n_states, pl.n_dampers, pl.n_road, len(model.axes)
    outputs = m + (b + m) + m + r       # v_d, x' projections, deflection, tyre load
    phi = 2 * n if model.basis is not None else n * n
    filt = 3 * int(np.sum(model.n_sections))   # per biquad: b0 y, b1 y - a1 yo, b2 y - a2 yo
    return phi + n * outputs + n * m + 2 * (b + m) * m + filt


def _timed_call(fn, repeat):
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def _kernel_figures(model_name):
    """Series kernel vs fused kernel vs the FMA loop on 10 particles x 50 s; ns per step."""
    from damper_control.core.jit import jit_enabled
    ev = ob.build_evaluator(ob.CurveProblem(model=model_name, duration=50.0))
    n_steps = ev.roads.shape[1] - 1
    x = np.random.default_rng(0).uniform(*ev.bounds, (10, ev.n_dims))
    packed = ev.pack(x)
    ev.evaluate_packed(packed[:, :])          # compile / load both before timing
    ev.evaluate_packed_series(packed[:2])
    per = 10 * n_steps
    t_old = _timed_call(lambda: ev.evaluate_packed_series(packed), 1 if model_name ==
                        'truck' else 3) / per
    t_new = _timed_call(lambda: ev.evaluate_packed(packed), 5) / per
    a = ev.evaluate_packed(packed)
    b = ev.evaluate_packed_series(packed)
    rel = max(float(np.max(np.abs(getattr(a, k) / getattr(b, k) - 1)))
              for k in ('comfort', 'travel_rms', 'tyre_load_rms'))
    fmas = _step_fmas(ev.fused)
    loop = _fma_loop_source()
    # The same number of multiply-adds per step, in a matrix of the fused product's shape.
    rows = ev.fused.mt.shape[1]
    nq = max(4, int(round(fmas / rows)))
    mt = np.random.default_rng(1).uniform(-1, 1, (nq, rows))
    mt *= 0.5 / np.linalg.norm(mt[:, :nq], 2)
    chunks = np.linspace(0, 10, 3).round().astype(np.int64)
    out = np.empty(10)
    loop(mt, 10, chunks, out)
    t_fma = _timed_call(lambda: loop(mt, n_steps, chunks, out), 3) / per
    fma_len = nq * rows
    print(f'{model_name}: 10 particles x {n_steps} steps, JIT {jit_enabled()}, load {load()}')
    print(f'  series kernel + metrics (today) {t_old * 1e9:8.1f} ns per particle-step '
          f'-> paper budget {t_old * BUDGET_EVALS * n_steps:7.1f} s (extrapolated)')
    print(f'  fused kernel                    {t_new * 1e9:8.1f} ns per particle-step '
          f'-> paper budget {t_new * BUDGET_EVALS * n_steps:7.1f} s; x{t_old / t_new:.1f}; '
          f'max relative difference {rel:.1e}')
    print(f'  roofline: {fmas} multiply-adds per step (model dimensions) = '
          f'{2 * fmas / t_new / 1e9:.2f} GFLOP/s; plain compiled FMA loop of {fma_len} '
          f'multiply-adds per step: {t_fma * 1e9:.1f} ns = {2 * fma_len / t_fma / 1e9:.2f} '
          f'GFLOP/s; ratio {(fmas / t_new) / (fma_len / t_fma):.2f}')
    sys.stdout.flush()


_COMPILE = '''
import time
t0 = time.perf_counter()
import numpy as np
from damper_control.optim import objective as ob
ev = ob.build_evaluator(ob.CurveProblem(model='{model}', duration=7.0))
t1 = time.perf_counter()
ev.evaluate(np.tile(ev.bounds[0], (10, 1)))
t2 = time.perf_counter()
ev.evaluate(np.tile(ev.bounds[1], (10, 1)))
t3 = time.perf_counter()
print(f'{{t1 - t0:.2f}} {{t2 - t1 - (t3 - t2):.2f}}')
'''


def _compile_time(model_name, cache_dir):
    """First-call overhead (compile or cache load) of the fused kernel in a fresh process."""
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir)
    out = subprocess.run([sys.executable, '-c', _COMPILE.format(model=model_name)], env=env,
                         check=True, capture_output=True, text=True).stdout.split()
    return float(out[0]), float(out[1])


def part_full(tmp):
    header('full budget: optimize_curve 500 x 10 x 50 s, class D, 50 km/h; kernels')
    cold = os.path.join(tmp, 'numba-cold')
    for model in ('quarter_car', 'truck'):
        imp, first = _compile_time(model, cold)
        _, cached = _compile_time(model, cold)
        print(f'{model}: first call in a fresh process: compile {first:.1f} s with an empty '
              f'cache, {cached:.2f} s from the cache (NUMBA_CACHE_DIR); imports and roads '
              f'{imp:.1f} s')
    for model in ('quarter_car', 'truck'):
        _kernel_figures(model)
    # Twice each: this VM's run-to-run spread is tens of percent (docs/benchmarks.md).
    for model in ('quarter_car', 'truck'):
        for rep in (1, 2):
            out = os.path.join(tmp, f'full_{model}_{rep}.yaml')
            argv = ['--model', model, '--form', 'multipoint', '--road-grade', 'D',
                    '--speed-kmh', '50', '--duration', '50', '--iterations', '500',
                    '--particles', '10', '--seed', '1', '--quiet', '--out', out]
            with timed(f'optimize_curve --model {model}, run {rep} of 2 (serial, target <= '
                       f'{FULL_TARGETS[model]:g} s)'):
                rc = cli.main(argv)
            _, prov = curves.load_curve(out)
            print(f'exit {rc}; PSO {prov["pso_nfev"]} evaluations, tool wall '
                  f'{prov["wall_time_s"]} s, best cost {prov["best_cost"]:.6f}')


SET_TARGET_S = 600.0


def part_set(tmp, iterations=500):
    header(f'truck curve set: optimize_curve --grades B,C,D,E --speeds 30,50,70,90, '
           f'{iterations} iterations x 10 particles x 50 s per cell')
    out = os.path.join(tmp, 'set_truck.yaml')
    argv = ['--model', 'truck', '--grades', 'B,C,D,E', '--speeds', '30,50,70,90',
            '--duration', '50', '--iterations', str(iterations), '--particles', '10',
            '--seed', '1', '--quiet', '--out', out]
    t0 = time.perf_counter()
    with timed(f'optimize_curve truck set of 16 cells (serial, target <= {SET_TARGET_S:g} s '
               f'at 500 iterations)'):
        rc = cli.main(argv)
    wall = time.perf_counter() - t0
    # A shorter budget is a check of the path only: the constant scan and the figures of
    # each cell (~40 evaluations) do not shrink with it.
    print(f'exit {rc}; {wall:.1f} s for 16 cells = {wall / 16:.1f} s per cell'
          + ('' if iterations == 500 else ' (reduced budget: a check, not the figure)'))
    sys.stdout.flush()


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
    run('serial', executors.SerialExecutor())
    run('--workers 2', executors.ProcessExecutor(2))
    if executors.dask_available():
        import distributed
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, host='127.0.0.1',
                                      dashboard_address=None) as cluster:
            run('dask (2 workers x 1 thread)', executors.DaskExecutor(cluster.scheduler_address))
    else:
        print('dask: not installed, skipped')
    print('same best cost everywhere:', len(set(results.values())) == 1, results)


def part_cells(tmp):
    header('a set of 4 cells on a local dask cluster (2 worker processes x 1 thread)')
    import distributed
    base = ['--grades', 'C,E', '--speeds', '30,90', '--default-grade', 'E', '--duration',
            '20', '--iterations', '40', '--particles', '10', '--seed', '1', '--quiet']
    outs = {}
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, host='127.0.0.1',
                                  dashboard_address=None) as cluster:
        addr = cluster.scheduler_address
        warm = os.path.join(tmp, 'warm.yaml')  # worker start-up and jit, not timed
        cli.main(['--iterations', '0', '--particles', '2', '--duration', '2', '--grades', 'C',
                  '--speeds', '30', '--default-grade', 'C', '--quiet', '--dask', addr,
                  '--out', warm])
        for name, extra in (('serial (this process)', []),
                            ('dask, --parallel particles', ['--dask', addr, '--parallel',
                                                            'particles']),
                            ('dask, --parallel cells', ['--dask', addr, '--parallel',
                                                        'cells'])):
            out = os.path.join(tmp, f'cells_{len(outs)}.yaml')
            with timed(f'{name:<28}'):
                rc = cli.main(base + extra + ['--out', out])
            outs[name] = out
            assert rc == 0, rc
    files = {}
    for name, out in outs.items():
        cells = out[:-5] + '.cells'
        files[name] = {f: curves.load_curve(os.path.join(cells, f))[0].coefficients.tolist()
                       for f in sorted(os.listdir(cells)) if f.endswith('.yaml')}
    print('same curves in every cell file:', len({repr(v) for v in files.values()}) == 1)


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
                                   np.random.default_rng([1, runner.PSO_STREAM]), options)
            rows[form, name] = res
    keys = list(rows)
    print('iteration  ' + '  '.join(f'{f[:5] + "/" + a:>11}' for f, a in keys))
    for m in marks:
        print(f'{m:>9}  ' + '  '.join(f'{rows[k].history[min(m, rows[k].nit)]:11.5f}'
                                      for k in keys))
    print(f'{"final":>9}  ' + '  '.join(f'{rows[k].fun:11.5f}' for k in keys))
    settle = {}
    for (f, a), r in rows.items():
        h = r.history
        settle[f, a] = int(np.argmax(h <= h[-1] * (1 + 1e-3)))
        print(f'{f} / {a}: final {h[-1]:.5f} after {r.nfev} evaluations ({r.nit} iterations, '
              f'{r.n_polish} of them polish steps), within 0.1 % of it from iteration '
              f'{settle[f, a]}')
    # docs/tuning.md's table (make docs-tables)
    print('\nforms table: best cost (m/s^2), full budget, class D, seed 1\n')
    print("| form | start | paper's PSO, final (within 0.1 % from iteration) | ours, final |")
    print('|---|---|---|---|')
    label = {'multipoint': 'multipoint (8 values)', 'empirical': 'empirical (eq. 28)',
             'polynomial': 'polynomial (cubic)'}
    for form in curves.FORMS:
        paper, ours = rows[form, 'paper'], rows[form, 'ours']
        print(f'| {label.get(form, form)} | {paper.history[0]:.4f} | {paper.fun:.5f} '
              f'({settle[form, "paper"]}) | {ours.fun:.5f} |')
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
                           np.random.default_rng([1, runner.PSO_STREAM]),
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
    rows = [('training road (seed 1)',
             _compare('training road (seed 1)        ', res.x, cons, (1,), constant=scan.best_c)),
            ('10 fresh roads (mean)',
             _compare('fresh roads (mean of 101..110)', res.x, cons, FRESH,
                      constant=scan.best_c))]
    for s in FRESH[:3]:
        _compare(f'  fresh road {s}              ', res.x, cons, (s,))
    rows.append(('10 fresh roads, 0.25 ms step', _compare(
        'fresh roads at dt = 0.25 ms   ', res.x, cons, FRESH, dt=0.00025,
        constant=scan.best_c)))
    # docs/tuning.md's table (make docs-tables)
    print('\nproof table: comfort (m/s^2), class D, 50 km/h, 50 s, 1 ms step\n')
    print('| | curve | c_min | c_max | best constant |')
    print('|---|---|---|---|---|')
    for k, (label, (curve, cf)) in enumerate(rows):
        best = f'{cf.comfort[2]:.4f}' + (f' (c = {scan.best_c:.0f})' if k == 0 else '')
        print(f'| {label} | {curve.comfort[0]:.4f} | {cf.comfort[0]:.4f} | '
              f'{cf.comfort[1]:.4f} | {best} |')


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
    rows = [('training road (seed 1)', _compare('training road (seed 1)        ', res.x, cons,
                                                (1,), constant=scan.best_c)),
            ('10 fresh roads (mean)', _compare('fresh roads (mean of 101..110)', res.x, cons,
                                               FRESH, constant=scan.best_c)),
            ('10 fresh roads, 0.25 ms step', _compare(
                'fresh roads at dt = 0.25 ms   ', res.x, cons, FRESH, dt=0.00025,
                constant=scan.best_c))]
    # docs/tuning.md's table (make docs-tables)
    print(f'\nconstrained table: comfort (m/s^2) and travel RMS (m), travel RMS <= '
          f'{TRAVEL_LIMIT} m\n')
    print(f'| | curve | best feasible constant (c = {scan.best_c:.0f}) | curve vs it |')
    print('|---|---|---|---|')
    for label, (curve, cf) in rows:
        print(f'| {label} | {curve.comfort[0]:.4f} ({curve.travel_rms[0]:.4f} m) | '
              f'{cf.comfort[2]:.4f} ({cf.travel_rms[2]:.4f} m) | '
              f'{100 * (curve.comfort[0] / cf.comfort[2] - 1):+.2f} % |')


def part_schedules(n_seeds=20, iterations=100, duration=10.0, constraints=None):
    """Print each schedule's success on the curve objective; return docs/tuning.md's row.

    ``constraints``: None, or 'binding' for a travel limit at 85 % of c_min's travel. The
    row: ``(label, [cell per schedule])``.
    """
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
    cells = []
    for name, ts in traces.items():
        evals = [t[np.argmax(t[:, 1] <= target), 0] if (t[:, 1] <= target).any() else np.inf
                 for t in ts]
        ok = np.isfinite(evals)
        med = np.median(np.array(evals)[ok]) if ok.any() else float('nan')
        final = np.median([t[-1, 1] for t in ts])
        print(f'{name:<9} {ok.sum():>4}/{len(ts):<3} {med:>13.0f} {final:>13.5f}')
        shown = f'{final:.4f}' if constraints else f'{med:.0f}'
        cells.append(f'{ok.sum()}/{len(ts)}, {shown}')
    if constraints:
        return (f"travel RMS <= {cons.max_travel_rms:.3f} m (85 % of c_min's): success, "
                'median final', cells)
    return 'unconstrained: success, median evaluations', cells


def schedules_table(rows):
    """Print docs/tuning.md's table of the schedules on the curve objective."""
    print('\nschedules table: success within 0.1 % of the best cost any run found\n')
    print('| | paper | linear | constant | ours |')
    print('|---|---|---|---|---|')
    for label, cells in rows:
        print(f'| {label} | ' + ' | '.join(cells) + ' |')


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('--part', action='append',
                   choices=['full', 'set', 'executors', 'cells', 'forms', 'proof',
                            'constrained', 'schedules', 'schedules_travel'])
    p.add_argument('--set-iterations', type=int, default=500,
                   help='PSO iterations per cell of --part set (default the paper budget)')
    args = p.parse_args(argv)
    parts = args.part or ['full', 'executors', 'forms', 'proof', 'constrained', 'schedules',
                          'schedules_travel']
    with tempfile.TemporaryDirectory() as tmp:
        forms = None
        if 'full' in parts:
            part_full(tmp)
        if 'set' in parts:
            part_set(tmp, args.set_iterations)
        if 'executors' in parts:
            part_executors()
        if 'cells' in parts:
            part_cells(tmp)
        if 'forms' in parts:
            forms = fig6()
        if 'proof' in parts:
            part_proof(forms['multipoint', 'ours'] if forms else None)
        if 'constrained' in parts:
            part_constrained()
        rows = []
        if 'schedules' in parts:
            rows.append(part_schedules())
        if 'schedules_travel' in parts:
            rows.append(part_schedules(constraints='binding'))
        if rows:
            schedules_table(rows)  # docs/tuning.md's (make docs-tables)
    return 0


if __name__ == '__main__':
    sys.exit(main())
