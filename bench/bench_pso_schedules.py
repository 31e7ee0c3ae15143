r"""Compare PSO inertia schedules and our improved option set on 10-D test functions.

Not a test: prints a table. Every configuration runs with the paper's Table 4 settings
(10 particles, c1 = c2 = 2, 500 iterations, velocity clamp 0.2 of the box, clip boundary)
and differs only in what its name says:

    paper     ExponentialInertia(0.9, 0.4, T=25)   (eq. 27)
    linear    LinearInertia(0.9, 0.4, n_iter=500)
    constant  ConstantInertia(0.7298)              (with the paper's c1 = c2 = 2)
    ours      pso.IMPROVED_OPTIONS                 (eq. 27 + restarts on stall or collapse
                                                   + L-BFGS-B polish on the last 20 % of the
                                                   evaluations, same evaluation budget)

Each configuration sees the same seeds (common random numbers). Per function and
configuration: the share of runs whose best cost reached the threshold, the median number of
evaluations to get there (successful runs only), and quantiles of the final best cost.

Usage (about 40 s on one core with the defaults):

    python bench/bench_pso_schedules.py [--seeds 100] [--seed0 10000]
    python bench/bench_pso_schedules.py --objective mypkg.mymod:cost --lower -1 --upper 1 \\
        --dims 8 --threshold 0.5 [--no-standard]

``--objective`` names a vectorised callable ``(m, n_dims) -> (m,)``; ``--lower`` and
``--upper`` are one number (every dim) or a comma-separated list.
"""

import argparse
import dataclasses
import importlib
import re
import time

import numpy as np

from damper_control.optim import pso


def sphere(x):
    """Sphere ``(m, d) -> (m,)``; minimum 0 at the origin."""
    return np.sum(x ** 2, axis=1)


def rastrigin(x):
    """Rastrigin ``(m, d) -> (m,)``; minimum 0 at the origin."""
    return 10.0 * x.shape[1] + np.sum(x ** 2 - 10.0 * np.cos(2.0 * np.pi * x), axis=1)


def rosenbrock(x):
    """Rosenbrock ``(m, d) -> (m,)``; minimum 0 at (1, ..., 1)."""
    return np.sum(100.0 * (x[:, 1:] - x[:, :-1] ** 2) ** 2 + (1.0 - x[:, :-1]) ** 2, axis=1)


# name: (objective, lower, upper, n_dims, success threshold on the best cost)
STANDARD = {
    'sphere': (sphere, -5.12, 5.12, 10, 1e-8),
    'rastrigin': (rastrigin, -5.12, 5.12, 10, 5.0),
    'rosenbrock': (rosenbrock, -5.0, 10.0, 10, 4.0),
}


def configurations(max_iter):
    """Return the compared option sets ``{name: PsoOptions}`` for a budget of ``max_iter``."""
    table4 = pso.PsoOptions(max_iter=max_iter)
    return {
        'paper': table4,
        'linear': pso.PsoOptions(max_iter=max_iter,
                                 inertia=pso.LinearInertia(0.9, 0.4, max(max_iter, 1))),
        'constant': pso.PsoOptions(max_iter=max_iter, inertia=pso.ConstantInertia()),
        'ours': dataclasses.replace(pso.IMPROVED_OPTIONS, max_iter=max_iter),
    }


def run_one(objective, lower, upper, threshold, options, seed):
    """One run: ``-> (final best cost, evaluations to threshold or None, nfev, restarts)``."""
    trace = []
    result = pso.minimize(objective, lower, upper, np.random.default_rng(seed), options,
                          callback=lambda s: trace.append((s.best_cost, s.nfev)))
    trace.insert(0, (float(result.history[0]), options.n_particles))
    to_thr = next((nfev for cost, nfev in trace if cost <= threshold), None)
    return result.fun, to_thr, result.nfev, result.n_restarts


def bench(problems, configs, seeds):
    """Run everything; ``-> list of table rows (dicts)``."""
    rows = []
    for pname, (objective, lower, upper, threshold) in problems.items():
        for cname, options in configs.items():
            runs = [run_one(objective, lower, upper, threshold, options, s) for s in seeds]
            fun = np.array([r[0] for r in runs])
            hits = [r[1] for r in runs if r[1] is not None]
            rows.append({
                'fun': fun,
                'problem': pname, 'threshold': threshold, 'config': cname,
                'success': len(hits) / len(runs),
                'evals_to_thr': float(np.median(hits)) if hits else float('nan'),
                'q25': float(np.quantile(fun, 0.25)), 'median': float(np.median(fun)),
                'q90': float(np.quantile(fun, 0.9)),
                'nfev': float(np.median([r[2] for r in runs])),
                'restarts': float(np.mean([r[3] for r in runs])),
            })
    return rows


def format_table(rows, n_seeds):
    """Return the rows as a fixed-width text table."""
    head = (f'{"problem":14s} {"thr":>6s} {"config":9s} {"success":>7s} {"evals->thr":>10s} '
            f'{"q25 final":>10s} {"median":>10s} {"q90 final":>10s} {"nfev":>6s} '
            f'{"restarts":>8s}')
    lines = [f'{n_seeds} seeds per cell; success: best cost <= thr within the budget; '
             'evals->thr: median over successful runs', head, '-' * len(head)]
    for r in rows:
        ev = f'{r["evals_to_thr"]:10.0f}' if np.isfinite(r['evals_to_thr']) else f'{"-":>10s}'
        lines.append(f'{r["problem"]:14s} {r["threshold"]:6g} {r["config"]:9s} '
                     f'{100 * r["success"]:6.0f}% {ev} {r["q25"]:10.3g} {r["median"]:10.3g} '
                     f'{r["q90"]:10.3g} {r["nfev"]:6.0f} {r["restarts"]:8.1f}')
    return '\n'.join(lines)


def _g(x, spec):
    """Format ``x`` with ``spec``, the exponent without its leading zero (``1e-8``)."""
    return re.sub(r'e([+-])0(\d)', r'e\1\2', format(x, spec))


def format_markdown(rows):
    """Return docs/tuning.md's table of the rows (markdown): success, median final, nfev.

    One row per problem (``Name (threshold): success, median final``), then the median
    evaluations used (a range over the problems where they differ).
    """
    configs = list(dict.fromkeys(r['config'] for r in rows))
    by = {(r['problem'], r['config']): r for r in rows}
    lines = ['| problem (threshold) | ' + ' | '.join(configs) + ' |',
             '|---' * (len(configs) + 1) + '|']
    for problem in dict.fromkeys(r['problem'] for r in rows):
        cells = [by[problem, c] for c in configs]
        name = f'{problem.split("-")[0].capitalize()} ({_g(cells[0]["threshold"], "g")})'
        lines.append(f'| {name}: success, median final | ' + ' | '.join(
            f'{100 * r["success"]:.0f} %, {_g(r["median"], ".3g")}' for r in cells) + ' |')
    used = []
    for c in configs:
        n = sorted({int(by[p, c]['nfev']) for p in dict.fromkeys(r['problem'] for r in rows)})
        used.append(str(n[0]) if n[0] == n[-1] else f'{n[0]}-{n[-1]}')
    lines.append('| evaluations used (median) | ' + ' | '.join(used) + ' |')
    return '\n'.join(lines)


def format_paired(rows, ours='ours'):
    """Return per-seed comparisons of the final cost of ``ours`` against every other config.

    wins/losses: seeds where ours ended strictly lower/higher (ties: equal); p: two-sided
    Wilcoxon signed-rank test on the paired final costs (ties dropped).
    """
    from scipy.stats import wilcoxon
    lines = [f'paired final cost, {ours} vs each (same seeds): wins/ties/losses, Wilcoxon p']
    by = {(r['problem'], r['config']): r['fun'] for r in rows}
    for problem in dict.fromkeys(r['problem'] for r in rows):
        parts = []
        for (p, c), fun in by.items():
            if p != problem or c == ours:
                continue
            a, b = by[problem, ours], fun
            d = a - b
            nz = d[d != 0]
            pval = wilcoxon(nz).pvalue if nz.size else 1.0
            parts.append(f'{c} {int(np.sum(d < 0))}/{int(np.sum(d == 0))}/'
                         f'{int(np.sum(d > 0))} p={pval:.2g}')
        lines.append(f'{problem:14s} ' + ';  '.join(parts))
    return '\n'.join(lines)


def _bound(text, n_dims, name):
    values = np.array([float(v) for v in text.split(',')])
    if values.size == 1:
        values = np.full(n_dims, values[0])
    if values.shape != (n_dims,):
        raise SystemExit(f'--{name}: expected 1 or {n_dims} values, got {values.size}')
    return values


def parse_args(argv=None):
    """Parse the command line."""
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--seeds', type=int, default=100, help='runs per cell (>= 20)')
    p.add_argument('--seed0', type=int, default=10_000, help='first seed (tuning used others)')
    p.add_argument('--max-iter', type=int, default=500)
    p.add_argument('--objective', help='module:callable, vectorised (m, d) -> (m,)')
    p.add_argument('--lower', help='lower bound(s) of --objective')
    p.add_argument('--upper', help='upper bound(s) of --objective')
    p.add_argument('--dims', type=int, help='dimensions of --objective')
    p.add_argument('--threshold', type=float, help='success threshold of --objective')
    p.add_argument('--no-standard', action='store_true', help='skip the three test functions')
    args = p.parse_args(argv)
    if args.seeds < 20:
        p.error('--seeds must be >= 20')
    if args.objective and None in (args.lower, args.upper, args.dims, args.threshold):
        p.error('--objective needs --lower, --upper, --dims and --threshold')
    return args


def main(argv=None):
    """Run the bench and print the table."""
    args = parse_args(argv)
    problems = {}
    if not args.no_standard:
        for name, (f, lo, hi, d, thr) in STANDARD.items():
            problems[f'{name}-{d}d'] = (f, np.full(d, lo), np.full(d, hi), thr)
    if args.objective:
        module, _, attr = args.objective.partition(':')
        f = getattr(importlib.import_module(module), attr)
        problems[attr] = (f, _bound(args.lower, args.dims, 'lower'),
                          _bound(args.upper, args.dims, 'upper'), args.threshold)
    seeds = range(args.seed0, args.seed0 + args.seeds)
    t0 = time.perf_counter()
    rows = bench(problems, configurations(args.max_iter), seeds)
    print(format_table(rows, args.seeds))
    print()
    print(format_paired(rows))
    print('\nthe table of docs/tuning.md (make docs-tables):\n')
    print(format_markdown(rows))
    print()
    print(f'({time.perf_counter() - t0:.1f} s; seeds {seeds.start}..{seeds.stop - 1}, '
          f'Table 4: n = 10, c1 = c2 = 2, {args.max_iter} iterations)')


if __name__ == '__main__':
    main()
