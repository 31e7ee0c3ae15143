"""What the jolt rule costs the estimator per sample, beside the estimator without it.

``RoadEstimator.update`` runs once per damper sample in the controller node (1 kHz). The
jolt rule (``road_schedule.event_jolt``) adds the energy of the v_d increments to the
per-sample sums and a sort of the window's energies per block. This prints the time per
``update`` call as shipped and with ``event_jolt: 0`` (the baseline, the same samples and
run), for the quarter car (1 damper) and the truck's cabin mounts (4 dampers), the best of
``--repeat`` runs of 20 s of samples at 1 kHz each.

    python bench/bench_estimator_update.py
"""

import argparse
import dataclasses
import os
import time

import numpy as np

from damper_control.core import road_estimate as re
from damper_control.core import road_schedule
from damper_control.tools import drive


def per_call(params, table, n_dampers, samples, repeat):
    """Return the best time per update call (s) over repeat runs of the samples."""
    defl, v_d, c, speed = samples
    best = float('inf')
    for _ in range(repeat):
        est = re.RoadEstimator(table, n_dampers, 1e-3, params)
        t0 = time.perf_counter()
        for k in range(defl.shape[0]):
            est.update(defl[k], v_d[k], c[k], speed)
        best = min(best, (time.perf_counter() - t0) / defl.shape[0])
    return best


def main(argv=None):
    """Print the table; returns 0."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--repeat', type=int, default=5)
    args = ap.parse_args(argv)
    if args.repeat < 1:
        ap.error('--repeat: at least 1')
    shipped = drive.schedule_params()
    base = dataclasses.replace(shipped, event_jolt=0.0)
    print(f'RoadEstimator.update, 20 s at 1 kHz, best of {args.repeat}; event_jolt '
          f'{shipped.event_jolt:g}; load {os.getloadavg()[0]:.1f}')
    print('| model | dampers | event_jolt 0 (us/call) | as shipped (us/call) | change |')
    print('|---|---|---|---|---|')
    for model, n in (('quarter_car', 1), ('truck', 4)):
        table = road_schedule.load_response_table(model)
        rng = np.random.default_rng(1)
        shape = (20000, n)
        samples = (rng.normal(0.0, 0.01, shape), rng.normal(0.0, 0.1, shape),
                   np.full(shape, 1200.0), 50.0 / 3.6)
        t0 = per_call(base, table, n, samples, args.repeat)
        t1 = per_call(shipped, table, n, samples, args.repeat)
        print(f'| {model} | {n} | {1e6 * t0:.2f} | {1e6 * t1:.2f} | '
              f'{100 * (t1 / t0 - 1):+.0f} % |')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
