"""A 60 s run in the production split beside the inproc curve run (the same curve).

The quarter-car vehicle configuration at its 1 kHz: the damper ECU runs the curve law on its
own sensors (``tools/canrun.run_split``, python-can's virtual bus carrying mode, road class
and the curve every 10 ms), booting with the curve flashed; the package sends the same
curve. Prints whether the commands, currents and ride heights equal the inproc run's (they
must, bit for bit), the frames on the bus, the refusals, and the time each run takes.

    python bench/bench_can_split.py --duration 60
"""

import argparse
import os
import time

import numpy as np

from damper_control.core.paths import config_dir
from damper_control.tools.canrun import run_split
from damper_control.tools.inproc import run_inproc
from sim_plant.scenario import Scenario

SPLIT_MAP = os.path.join(config_dir(), 'can', 'damper_split.yaml')


def main(argv=None):
    """Run both, print the comparison."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('--duration', type=float, default=60.0)
    args = p.parse_args(argv)
    scn = Scenario(plant_config=os.path.join(config_dir(), 'quarter_car_vehicle.yaml'),
                   strategy='curve', duration=args.duration)
    t0 = time.perf_counter()
    ref = run_inproc(scn)
    t1 = time.perf_counter()
    r = run_split(scn, SPLIT_MAP)
    t2 = time.perf_counter()
    same = {k: bool(np.array_equal(a, b)) for k, a, b in (
        ('command', r.run.result.command, ref.result.command),
        ('current', r.run.currents, ref.currents),
        ('position', r.run.measured['position'], ref.measured['position']))}
    n = r.run.n_steps
    print(f'{args.duration:g} s at 1 kHz ({n} samples): equal to the inproc run: {same}')
    print(f'bus: {len(r.frames)} frames ({len(r.frames) / args.duration:.0f}/s), curve '
          f'segments sent {r.segments_sent}, offers {r.offers}, refused {r.refused or "none"}')
    print(f'time: inproc {t1 - t0:.1f} s, split over the virtual bus {t2 - t1:.1f} s')
    return 0 if all(same.values()) else 1


if __name__ == '__main__':
    raise SystemExit(main())
