"""Bench the guard's per-sample path: SampleGuard.ride_fixed with the stuck check on and off.

The node's fast path (four dampers, the fixed-layout decoder's tuple of positions then
velocities, every sample valid and moving, curve mode) timed in this process: the best of
9 rounds of ``--repeat`` timings of ``--samples`` calls each, per sample, with
``stuck_samples`` as config/controller.yaml ships it and with 0 (the check off) in the same
run, the rounds interleaved, so that the difference is the stuck check's cost. The load
average is printed beside.

    python bench/bench_guard.py [--samples 20000] [--repeat 5]
"""

import argparse
import os
import sys
import timeit

import numpy as np

from damper_control.core import control_params as cp, guard as gd

ROUNDS = 9
DAMPERS = ['fl', 'fr', 'rl', 'rr']


def make_guard(stuck_samples):
    """Return a curve-mode guard of four dampers with ``stuck_samples`` (else the defaults)."""
    vals = dict(cp.default_values(), dampers=DAMPERS, stuck_samples=stuck_samples, c_min=500.0,
                c_max=2000.0)
    vals.update({'curve.form': 'multipoint',
                 'curve.velocities': [-0.4, -0.2, -0.1, -0.05, 0.05, 0.1, 0.2, 0.4],
                 'curve.coefficients': [800.0, 1000.0, 1300.0, 1600.0, 1700.0, 1400.0,
                                        1100.0, 900.0]})
    return gd.SampleGuard(cp.build_law(vals), cp.GuardConfig.from_values(vals),
                          lambda stamp, out: None)


def per_sample(guard, data, repeat, state):
    """Best time of one ride_fixed call over ``data`` (s); ``state['k']``: the last stamp's."""
    n = len(data)

    def run():
        for values in data:
            state['k'] += 1
            t = state['k'] * 1_000_000
            guard.ride_fixed(t, None, None, t, values=values)
    return min(timeit.repeat(run, number=1, repeat=repeat)) / n


def main(argv=None):
    """Print the per-sample time with the stuck check and without; returns 0."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('--samples', type=int, default=20000)
    p.add_argument('--repeat', type=int, default=5)
    args = p.parse_args(argv)
    rng = np.random.default_rng(0)
    data = [tuple(x) for x in rng.uniform(-0.05, 0.05, (args.samples, 8)).tolist()]
    shipped = int(cp.default_values()['stuck_samples'])
    on, off = make_guard(shipped), make_guard(0)
    t_on, t_off = [], []
    k_on, k_off = {'k': 0}, {'k': 0}  # each guard's stamps keep increasing
    for _ in range(ROUNDS):  # interleaved: both see the same load
        t_on.append(per_sample(on, data, args.repeat, k_on))
        t_off.append(per_sample(off, data, args.repeat, k_off))
    assert on.failsafe_entries == off.failsafe_entries == 0  # moving: never stuck
    a, b = min(t_on) * 1e6, min(t_off) * 1e6
    print(f'SampleGuard.ride_fixed, 4 dampers, curve mode, {args.samples} moving samples, best '
          f'of {args.repeat} x {ROUNDS}:')
    print(f'  stuck_samples {shipped:>4d} (shipped)  {a:6.2f} us per sample')
    print(f'  stuck_samples    0 (off)      {b:6.2f} us per sample')
    print(f'  the stuck check               {a - b:+6.2f} us ({100 * (a / b - 1):+.0f} %)')
    print(f'(load average {"/".join(f"{x:.2f}" for x in os.getloadavg())}, '
          f'{os.cpu_count()} cores)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
