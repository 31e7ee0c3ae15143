"""The shipped truck curves against the passive dampers and the best constant one.

Prints docs/models.md's two tables (``make docs-tables``): each shipped class curve
(config/curves/truck_{B,C,D,E}.yaml) on its training road (seed 1, 50 km/h, 50 s) beside
c_min, c_max and the best constant damper of the class D scan (``best_constant_c`` of
truck_D.yaml's provenance), and the class D curve on the fresh class D roads 101..110
(means over the roads). Comfort: the cabin's overall VTV (m/s^2, the first 6 s left out),
the figure of every tool; the runs are bench_reality.py's (the compiled kernel).

    python bench/bench_truck_curves.py
"""

import os
import sys
import time

from bench_reality import figures  # bench/, this script's directory
import numpy as np

from damper_control.core.curves import load_curve
from damper_control.core.paths import config_path
from sim_plant.scenario import Scenario

GRADES = ('B', 'C', 'D', 'E')
FRESH = tuple(range(101, 111))


def comforts(grade, seeds, best_c):
    """Return the mean comfort ``(curve, c_min, c_max, best constant)`` over ``seeds``."""
    curve = str(config_path('curves', f'truck_{grade}.yaml'))
    runs = [dict(strategy='curve', curve=curve), dict(strategy='passive_min'),
            dict(strategy='passive_max'), dict(strategy='passive', passive_c=best_c)]
    return [float(np.mean([figures(Scenario(model='truck', road_grade=grade, seed=s, **r))[0]
                           for s in seeds])) for r in runs]


def main():
    """Print the tables; returns 0."""
    t0 = time.perf_counter()
    _, prov = load_curve(str(config_path('curves', 'truck_D.yaml')))
    best_c = float(prov['best_constant_c'])
    print(f'training table: the shipped truck curves on their training roads (seed 1, 50 km/h, '
          f'50 s), cabin VTV (m/s^2); the best constant c = {best_c:.1f} N s/m\n')
    print(f'| class | curve | c_min | c_max | best constant (c = {best_c:.0f}) | curve vs it |')
    print('|---|---|---|---|---|---|')
    for grade in GRADES:
        c, lo, hi, best = comforts(grade, (1,), best_c)
        print(f'| {grade} | {c:.5f} | {lo:.5f} | {hi:.5f} | {best:.5f} | '
              f'{100 * (c / best - 1):+.2f} % |', flush=True)
    c, lo, hi, best = comforts('D', FRESH, best_c)
    print(f'\nfresh table: the class D curve on the fresh class D roads {FRESH[0]}..{FRESH[-1]} '
          '(means), cabin VTV (m/s^2)\n')
    print('| | curve | c_min | c_max | best constant |')
    print('|---|---|---|---|---|')
    print(f'| comfort | {c:.5f} | {lo:.5f} | {hi:.5f} | {best:.5f} |')
    print(f'| curve vs it | | {100 * (c / lo - 1):+.2f} % | {100 * (c / hi - 1):+.2f} % | '
          f'{100 * (c / best - 1):+.2f} % |')
    print(f'\n({time.perf_counter() - t0:.0f} s, load average '
          f'{"/".join(f"{x:.2f}" for x in os.getloadavg())}, {os.cpu_count()} cores)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
