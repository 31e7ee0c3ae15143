"""How far a short burst of high blocks moves the window estimate: the robust window's limit.

The truck's 50 mm pothole reaches the cabin mounts as 5-6 blocks of 0.25 s raised 0.6-1
class (x 2.3-4 in Gq) over the same seed's road (docs/road_adaptive.md). This bench asks
what any such burst does to the estimator as shipped, apart from the plant: block
estimates are i.i.d. gamma variables of the block scatter cv2 (0.35: the quarter car's
closed loop; 0.55: the truck's model at constant damping), a window of clean blocks is
filled, then ``c`` more blocks enter, once as drawn and once multiplied by ``f`` (the
burst), and the two window estimates are compared: ``log4(with / without)`` in classes,
paired as the goal pairs the run with the pothole with the run without it. Each row gives
the mean excess, its 90 % quantile, and the share of trials above 0.25 class (the goal's
threshold) for the plain mean (``block_clip`` 0), the window as shipped
(:class:`~damper_control.core.road_estimate.RoadEstimator` with config/controller.yaml's
``road_schedule``: clip, lasting rise, event detection) and the shipped window with the
trial long window (``long_window_s`` 8).

Usage: ``python bench/bench_window_contamination.py [--trials 2000] [--save FILE]``.
Randomness: one ``numpy.random.Generator`` per row from ``--seed``.
"""

import argparse
import dataclasses
import math
import os
import time

import numpy as np

from damper_control.core import road_estimate as re
from damper_control.core import road_schedule
from damper_control.core.fileio import atomic_write_text

from bench_road_goals import check_save  # noqa: I100 (bench/, next to this script)


def table_of(cv2):
    """Return a response table of unit response and block scatter cv2 (0.25 s blocks)."""
    c, u = np.array([300.0, 3000.0]), np.array([2.0, 40.0])
    return re.ResponseTable(c, u, np.ones((2, 2, 1)), np.ones((2, 2, 1)), block_s=0.25,
                            cv2=np.full((2, 2), cv2))


def excess(params, cv2, c, f, trials, rng):
    """Paired excess ``log4(with burst / without)`` of the window estimate: ``-> (trials,)``.

    The (long) window is filled with clean blocks; then c blocks enter, times f in the burst
    run.
    """
    table = table_of(cv2)
    k = 1.0 / cv2
    out = np.empty(trials)
    n = int(round(max(params.window_s, params.long_window_s) / params.block_s))
    for i in range(trials):
        x = rng.gamma(k, cv2, size=n + c)
        est = []
        for scale in (1.0, f):
            e = re.RoadEstimator(table, 1, 1e-3, params)
            e.block_ratio(1000.0, 1.0, 10.0)
            for j, g in enumerate(x):
                e.push_block(g * (scale if j >= n else 1.0))
            est.append(e.gq)
        out[i] = math.log(est[1] / est[0]) / math.log(4.0)
    return out


def main(argv=None):
    """Print the excess per (cv2, window, c, f) for the plain and the shipped window."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--trials', type=int, default=2000)
    ap.add_argument('--seed', type=int, default=24)
    ap.add_argument('--save', default=None, help='also write what it prints to FILE')
    args = ap.parse_args(argv)
    if args.trials < 2:
        ap.error('--trials: at least 2')
    check_save(ap, args.save)
    shipped = road_schedule.schedule_params()
    variants = (('plain', dataclasses.replace(shipped, block_clip=0.0, long_window_s=0.0)),
                ('shipped', shipped),
                ('long window 8 s', dataclasses.replace(shipped, long_window_s=8.0)))
    lines = [f'window contamination: i.i.d. gamma blocks, {args.trials} paired trials per '
             f'row, seed {args.seed}, window {shipped.window_s:g} s, clip '
             f'{shipped.block_clip:g}, long band {shipped.long_band:g} class; load '
             f'{os.getloadavg()[0]:.1f}', '',
             '| cv2 | burst blocks | x | ' + ' | '.join(
                 f'{name}: mean / p90 / > 0.25' for name, _ in variants) + ' |',
             '|---|---|---|' + '---|' * len(variants)]
    print('\n'.join(lines), flush=True)
    t0 = time.monotonic()
    row = 0
    for cv2 in (0.35, 0.55):
        for c in (4, 6):
            for f in (2.0, 3.0):
                cells = []
                for _, p in variants:
                    d = excess(p, cv2, c, f, args.trials, np.random.default_rng([args.seed, row]))
                    cells.append(f'{d.mean():.3f} / {np.quantile(d, 0.9):.3f} / '
                                 f'{100 * np.mean(d > 0.25):.0f} %')
                row += 1
                lines.append(f'| {cv2:g} | {c} | {f:g} | ' + ' | '.join(cells) + ' |')
                print(lines[-1], flush=True)
    lines.append(f'({time.monotonic() - t0:.0f} s)')
    print(lines[-1])
    if args.save:
        atomic_write_text(args.save, '\n'.join(lines) + '\n')


if __name__ == '__main__':
    main()
