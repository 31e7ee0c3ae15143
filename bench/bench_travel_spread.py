"""Seed-to-seed spread of the travel RMS: what margin a working-space limit needs on fresh roads.

A cell optimized to meet ``travel RMS <= L`` on its training roads sits on the limit there;
on a fresh road of the same class and speed its travel RMS is a random variable (the road is
one realization of the eq. 4 process), so about half the fresh roads exceed L. This bench
runs every cell of a curve set on ``--seeds`` fresh roads (seeds from 6000, never used for
training or for the mixed drive) of ``--window`` seconds after the start-up transient, and
prints per cell the mean travel RMS, its coefficient of variation cv (sd / mean) and the
design limit ``L / (1 + z cv)`` that keeps a window's travel within L with probability
``Phi(z)`` (a normal approximation; the travel RMS of a window is a mean-square of a
stationary Gaussian process, close to normal for windows of many body periods).

    python bench/bench_travel_spread.py --model quarter_car --window 20 --seeds 40
"""

import argparse
import sys
import time

import numpy as np
from scipy import stats

from damper_control.core.curve_set import load_curve_set
from damper_control.core.paths import config_path
from damper_control.optim import objective as obj_mod

SEED0 = 6000


def travel_per_road(cell, model, grade, speed_kmh, window, seeds):
    """Travel RMS (m, largest over the dampers) of one curve on each road: ``-> (K,)``."""
    discard = obj_mod.DISCARD_S_BY_MODEL.get(model, obj_mod.DEFAULT_DISCARD_S)
    out = []
    for seed in seeds:
        problem = obj_mod.CurveProblem(model=model, form='multipoint', road_grade=grade,
                                       speed_kmh=float(speed_kmh), duration=window + discard,
                                       road_seeds=(int(seed),))
        ev = obj_mod.build_evaluator(problem)
        out.append(float(ev.evaluate_packed(np.asarray(cell.packed)[None, :]).travel_rms[0]))
    return np.array(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--model', default='quarter_car')
    ap.add_argument('--set', default=None, help='curve set (default config/curves/'
                    '<model>_set.yaml)')
    ap.add_argument('--window', type=float, default=20.0, help='s of road after the transient')
    ap.add_argument('--seeds', type=int, default=40)
    ap.add_argument('--z', type=float, default=2.0, help='one-sided normal quantile')
    ap.add_argument('--grades', default=None, help='only these classes, e.g. D,E')
    args = ap.parse_args(argv)
    path = args.set or str(config_path('curves', f'{args.model}_set.yaml'))
    cset = load_curve_set(path)
    limit = cset.constraint.get('max_travel_rms')
    grades = cset.grades if args.grades is None else tuple(args.grades.upper().split(','))
    seeds = range(SEED0, SEED0 + args.seeds)
    t0 = time.monotonic()
    print(f'## Travel RMS spread, {args.model}: {path}, {args.seeds} fresh roads '
          f'({SEED0}..{SEED0 + args.seeds - 1}) of {args.window:g} s, limit {limit} m, '
          f'z = {args.z:g} (P = {100 * stats.norm.cdf(args.z):.1f} %)\n')
    print('| cell | mean (mm) | cv | share > limit | max (mm) | L / (1 + z cv) (mm) |')
    print('|---|---|---|---|---|---|')
    cvs = []
    for g in grades:
        for s in cset.speeds_kmh:
            tr = travel_per_road(cset.curve(g, s), args.model, g, s, args.window, seeds)
            cv = tr.std(ddof=1) / tr.mean()
            cvs.append(cv)
            over = (tr > limit).mean() if limit else float('nan')
            design = limit / (1.0 + args.z * cv) if limit else float('nan')
            print(f'| {g} {s:g} | {1000 * tr.mean():.1f} | {cv:.3f} | {100 * over:.0f} % | '
                  f'{1000 * tr.max():.1f} | {1000 * design:.1f} |')
    print(f'\ncv: median {np.median(cvs):.3f}, max {np.max(cvs):.3f} '
          f'({time.monotonic() - t0:.0f} s)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
