"""How a paired comparison's interval narrows with the number of fresh road seeds.

Prints docs/own_vehicle.md's table (``make docs-tables``): the shipped class D curve
against c_min on the ideal quarter car (class D, 50 km/h, 50 s), on the fresh seeds 101 to
100 + n for each n of ``--counts``: the mean paired change with its 95 % Student-t interval
(``tools.analysis.paired_change``, what ``analyze_bag --compare`` prints for the bags of
``run_scenario --seeds 101-1NN``) and its half-width, and the spread of the per-seed
change over all the seeds run. The runs are bench_reality.py's (the compiled kernel, the
comfort convention of every tool).

    python bench/bench_seeds.py [--counts 2,3,5,10,20,30]
"""

import argparse
import os
import sys
import time

from bench_reality import curves_of, law_figures  # bench/, this script's directory
import numpy as np

from damper_control.tools.analysis import format_change, paired_change


def main(argv=None):
    """Print the table; returns 0."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('--counts', default='2,3,5,10,20,30',
                   help='numbers of seeds n, each from seed 101 (default 2,3,5,10,20,30)')
    args = p.parse_args(argv)
    counts = sorted({int(x) for x in args.counts.split(',')})
    if counts[0] < 2:
        p.error('--counts: every n must be 2 or more (one seed has no interval)')
    t0 = time.perf_counter()
    seeds = list(range(101, 101 + counts[-1]))
    ref = law_figures('quarter_car', 'passive_min', seeds, 50.0, None, None)[:, 0]
    curve = law_figures('quarter_car', 'curve', seeds, 50.0, None,
                        curves_of('quarter_car')['ideal'])[:, 0]
    d = 100.0 * (curve - ref) / ref
    print(f'seeds table: the class D curve vs c_min, ideal quarter car, class D, 50 km/h, '
          f'50 s, seeds 101..{100 + counts[-1]}; per-seed change: standard deviation '
          f'{np.std(d, ddof=1):.2f} points\n')
    print('| seeds n | change vs c_min [95 % interval] | half-width (points) |')
    print('|---|---|---|')
    for n in counts:
        mean, lo, hi, _ = paired_change(curve[:n], ref[:n])
        print(f'| {n} | {format_change(mean, lo, hi)} | {(hi - lo) / 2:.2f} |')
    print(f'\n({time.perf_counter() - t0:.0f} s, load average '
          f'{"/".join(f"{x:.2f}" for x in os.getloadavg())}, {os.cpu_count()} cores)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
