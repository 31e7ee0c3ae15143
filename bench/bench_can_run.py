"""A 60 s vehicle run over CAN FD at the default rate beside the inproc run (same rate, delay).

The quarter-car vehicle configuration at 500 Hz with ``command_delay`` 1 (the FD schedule's,
docs/can.md) runs twice over python-can's virtual bus (``tools/canrun.run_can``): with a DBC
whose currents are doubles (the bus loses nothing: its bag must equal the inproc run's byte
for byte) and with the shipped DBC (currents in 0.1 mA steps: the difference is printed).
Also the time each run takes beside the inproc run's, and the bus's frame count.

    python bench/bench_can_run.py --duration 60
"""

import argparse
import filecmp
import os
import re
import sys
import tempfile
import time

import numpy as np
import yaml

from damper_control.core.paths import config_dir
from damper_control.tools.analysis import bag_metrics
from damper_control.tools.canrun import run_can
from damper_control.tools.inproc import run_inproc
from damper_control.tools.run_bag import write_run_bag
from sim_plant.scenario import Scenario

FD_MAP = os.path.join(config_dir(), 'can', 'damper_fd.yaml')


def exact_map(tmp):
    """Write the shipped FD map with currents as doubles into ``tmp``; return its path."""
    src = open(os.path.join(config_dir(), 'can', 'damper_fd.dbc')).read()
    src = src.replace('BO_ 240 Setpoints: 24 CTRL', 'BO_ 240 Setpoints: 48 CTRL')
    for i, c in enumerate(['FL', 'FR', 'RL', 'RR']):
        src = re.sub(rf' SG_ Current_{c} : \d+\|16@1\+ \(0.0001,0\)',
                     f' SG_ Current_{c} : {64 + 64 * i}|64@1- (1,0)', src)
        src = re.sub(rf' SG_ Coef_{c} : \d+\|16@1\+', f' SG_ Coef_{c} : {320 + 16 * i}|16@1+',
                     src)
    src += '\n' + '\n'.join(f'SIG_VALTYPE_ 240 Current_{c} : 2;' for c in
                            ['FL', 'FR', 'RL', 'RR']) + '\n'
    with open(os.path.join(tmp, 'damper_fd.dbc'), 'w') as fh:
        fh.write(src)
    doc = yaml.safe_load(open(FD_MAP))
    path = os.path.join(tmp, 'exact.yaml')
    with open(path, 'w') as fh:
        yaml.safe_dump(doc, fh)
    return path


def bag(run, parent):
    os.makedirs(parent)
    return write_run_bag(os.path.join(parent, 'run'), run)


def same_bag(a, b):
    names = sorted(os.listdir(a))
    return names == sorted(os.listdir(b)) and all(
        filecmp.cmp(os.path.join(a, f), os.path.join(b, f), shallow=False) for f in names)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('--duration', type=float, default=60.0)
    args = p.parse_args(argv)
    scn = Scenario(plant_config=os.path.join(config_dir(), 'quarter_car_vehicle.yaml'),
                   duration=args.duration, dt=0.002,
                   plant_overrides=(('damper.command_delay', 1),))
    print(f'load: {os.getloadavg()[0]:.2f} (1 min); {args.duration:g} s at 500 Hz')
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        ref = run_inproc(scn)
        t_ref = time.perf_counter() - t0
        a = bag(ref, os.path.join(tmp, 'inproc'))
        t0 = time.perf_counter()
        exact = run_can(scn, exact_map(tmp))
        t_exact = time.perf_counter() - t0
        b = bag(exact.run, os.path.join(tmp, 'exact'))
        t0 = time.perf_counter()
        shipped = run_can(scn, FD_MAP)
        t_ship = time.perf_counter() - t0
        c = bag(shipped.run, os.path.join(tmp, 'shipped'))
        print(f'inproc run {t_ref:.1f} s; over CAN {t_exact:.1f} s (exact DBC), '
              f'{t_ship:.1f} s (shipped DBC), {len(shipped.frames)} frames')
        print(f'exact DBC: bag equal to the inproc bag byte for byte: {same_bag(a, b)}')
        _, m0 = bag_metrics(a)
        _, m1 = bag_metrics(c)
        dpos = np.abs(shipped.run.measured['position'] - ref.measured['position'])
        codes = np.round(dpos / (0.2 / 4096)).astype(int)
        print(f'shipped DBC (0.1 mA currents): ride heights differ in '
              f'{100 * np.mean(codes > 0):.3f} % of the samples (at most {codes.max()} ADC '
              f'codes); Wk RMS {m1["weighted_rms"]:.6f} vs {m0["weighted_rms"]:.6f} m/s^2 '
              f'({100 * (m1["weighted_rms"] / m0["weighted_rms"] - 1):+.4f} %); current mean '
              f'{m1["current_mean"]["qc"]:.6f} vs {m0["current_mean"]["qc"]:.6f} A')
    return 0


if __name__ == '__main__':
    sys.exit(main())
